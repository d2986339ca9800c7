// An oblique facade of a real building becomes a staircase of axis-aligned wall faces
// (docs/model.md, "From a city model to wall faces"): checked on Delfshaven building
// {953BC999-...}, whose 19 m street facade from (555.59, 235.18) to (570.32, 247.38) (local
// RD New metres) runs at 39.6 degrees to the x axis, roof at 15.6 m behind it.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "city_test_support.h"
#include "corridor/availability/availability_maps.h"

namespace corridor::city {
namespace {

TEST(CityWalls, ObliqueFacadeBecomesAStaircaseOfFacesFacingFreeSpace) {
  CityModel m = test::load_local("delfshaven.city.json", Vec3(90409.32, 435440.44, 0.0));
  const auto it = std::find_if(m.objects.begin(), m.objects.end(), [](const CityObject& o) {
    return o.id == "{953BC999-2F92-4B38-95CF-218F7E05AFA9}";
  });
  ASSERT_NE(it, m.objects.end());
  const CityObject building = *it;
  m.objects = {building};
  update_box(m);

  const double res = 1.0;
  LatticeGeometry g;
  g.resolution = Vec3(res, res, res);
  g.origin = Vec3(std::floor(m.box.min.x()) - 12.0, std::floor(m.box.min.y()) - 12.0, 0.5);
  g.size = {int(m.box.max.x() - g.origin.x()) + 13, int(m.box.max.y() - g.origin.y()) + 13, 22};
  OccupancyMap map(g);
  VoxelizeOptions options;
  options.mark_terrain = false;
  options.rule = VoxelRule::kCentre;  // compared with centre-in-solid tests
  ASSERT_TRUE(voxelize(m, map, options).ok());
  AvailabilityParams params;
  params.wall_range = 15.0;
  params.wall_angle_deg = 60.0;
  const AvailabilityMaps maps = AvailabilityMaps::compute(map, {}, params);

  const Vec2 p0(555.59, 235.18);
  const Vec2 p1(570.32, 247.38);
  const Vec2 along = (p1 - p0).normalized();
  Vec2 out(along.y(), -along.x());
  // The outward side: the independent inside test says the building is on the other one.
  const Vec2 mid = 0.5 * (p0 + p1);
  if (test::inside_object(building, Vec3(mid.x() + 2.0 * out.x(), mid.y() + 2.0 * out.y(), 8.0))) {
    out = -out;
  }
  ASSERT_TRUE(
      test::inside_object(building, Vec3(mid.x() - 2.0 * out.x(), mid.y() - 2.0 * out.y(), 8.0)));

  std::set<std::pair<int, int>> normals_seen;
  int checked = 0;
  for (double s = 0.15; s <= 0.85 + 1e-9; s += 0.05) {
    const Vec2 q = p0 + s * (p1 - p0) + 4.0 * out;
    const NodeIndex x = g.nearest_unclamped(Vec3(q.x(), q.y(), 8.0));
    ASSERT_TRUE(g.contains(x));
    const NodeId xid = g.id(x);
    ASSERT_EQ(map.label(xid), Label::kFree);
    const std::optional<Wall> wall = maps.wall_for_edge(xid, Vec3(along.x(), along.y(), 0.0));
    ASSERT_TRUE(wall.has_value()) << "s = " << s;
    const Vec3& n = wall->normal;
    // Axis-aligned, horizontal, unit: a lattice face.
    EXPECT_DOUBLE_EQ(n.z(), 0.0);
    EXPECT_DOUBLE_EQ(std::abs(n.x()) + std::abs(n.y()), 1.0);
    // Toward the free side of the real facade.
    EXPECT_GT(n.head<2>().dot(out), 0.0) << "s = " << s;
    // On the voxelized boundary: a building node behind the face, a free one in front.
    const Vec3 behind = wall->face_centre - 0.5 * res * n;
    const Vec3 front = wall->face_centre + 0.5 * res * n;
    EXPECT_EQ(map.label(g.id(*g.nearest(behind))), Label::kBuilding) << "s = " << s;
    EXPECT_EQ(map.label(g.id(*g.nearest(front))), Label::kFree) << "s = " << s;
    // Distance: (a - 1/2) resolutions from the node, along the normal.
    const double d = (g.position(xid) - wall->face_centre).dot(n);
    EXPECT_NEAR(wall->distance, d, 1e-9);
    EXPECT_NEAR(std::fmod(d / res + 0.5, 1.0), 0.0, 1e-9);
    // The staircase stays within one resolution of the real facade.
    EXPECT_LE(std::abs((wall->face_centre.head<2>() - p0).dot(out)), res) << "s = " << s;
    normals_seen.insert({int(std::lround(n.x())), int(std::lround(n.y()))});
    ++checked;
  }
  EXPECT_EQ(checked, 15);
  // A 39.6 degree facade shows both of its axis-aligned normals.
  EXPECT_EQ(normals_seen.size(), 2u);
}

}  // namespace
}  // namespace corridor::city
