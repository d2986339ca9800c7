// The voxelizer against independent computations on every shipped file: 3D ray parity along
// non-vertical directions (city_test_support.h) for LoD2 solids, point in polygon of the roofs
// for Delft's LoD1 footprints; hand-checked points inside and outside known buildings; LoD1.2
// and LoD2.2 of the same building differing where their roofs differ; terrain; tie robustness.
#include "corridor/city/voxelize.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <set>
#include <vector>

#include "city_test_support.h"

namespace corridor::city {
namespace {

using test::load_local;
using test::voxel_label_at;

// Translates (the files' transform.translate), so that local coordinates are the file's scaled
// integers.
const Vec3 kRotterdam(90409.32, 435440.44, 0.0);
const Vec3 kDelft(84616.468, 447422.999, -0.452);
const Vec3 kSmall(85088.390625, 446394.25, 45.64800262451172);
const Vec3 kMultiLod(153200.847921, 414118.20999, 2.701);

struct Agreement {
  std::size_t checked = 0;
  std::size_t inside = 0;
  std::size_t mismatched = 0;
  std::size_t extra = 0;         // labelled building, outside by the independent test
  std::size_t open_columns = 0;  // the voxelizer's report
  int layers = 0;
};

using InsideTest = std::function<bool(const CityObject&, const Vec3&)>;

// Voxelizes `model` at resolution `res` (origin off the data's millimetre grid, so that exact
// ties are as rare as they are in use) and compares, over the boxes of every `stride`-th
// building not in `skip`, each node's label with `inside` over all buildings.
Agreement compare(const CityModel& model, const Vec3& res, std::size_t stride,
                  const InsideTest& inside, const std::set<std::string>& skip = {}) {
  LatticeGeometry g;
  g.resolution = res;
  g.origin = model.box.min - Vec3(3.0, 3.0, 1.0) + Vec3(0.1234, 0.0567, 0.0891);
  const Vec3 extent = model.box.max - g.origin + Vec3(3.0, 3.0, 2.0);
  g.size = {int(extent.x() / res.x()) + 1, int(extent.y() / res.y()) + 1,
            int(extent.z() / res.z()) + 1};
  OccupancyMap map(g);
  VoxelizeOptions options;
  options.mark_terrain = false;
  options.rule = VoxelRule::kCentre;  // compared with centre-in-solid tests
  const Result<VoxelizeReport> r = voxelize(model, map, options);
  EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().message);
  std::vector<const CityObject*> buildings;
  std::vector<CityBox> boxes;
  for (const CityObject& o : model.objects) {
    if (o.label != Label::kBuilding || o.solids.empty()) continue;
    buildings.push_back(&o);
    boxes.push_back(object_box(o));
  }
  // Buildings by 25 m cells of their boxes, so that a node meets only its neighbours.
  constexpr double kCell = 25.0;
  const int cells_x = int((model.box.max.x() - model.box.min.x()) / kCell) + 1;
  const int cells_y = int((model.box.max.y() - model.box.min.y()) / kCell) + 1;
  auto cell = [&](double v, double lo, int n) {
    return std::clamp(int((v - lo) / kCell), 0, n - 1);
  };
  std::vector<std::vector<std::size_t>> cells(std::size_t(cells_x) * std::size_t(cells_y));
  for (std::size_t c = 0; c < buildings.size(); ++c) {
    for (int cy = cell(boxes[c].min.y(), model.box.min.y(), cells_y);
         cy <= cell(boxes[c].max.y(), model.box.min.y(), cells_y); ++cy) {
      for (int cx = cell(boxes[c].min.x(), model.box.min.x(), cells_x);
           cx <= cell(boxes[c].max.x(), model.box.min.x(), cells_x); ++cx) {
        cells[std::size_t(cy) * std::size_t(cells_x) + std::size_t(cx)].push_back(c);
      }
    }
  }
  Agreement a;
  a.open_columns = r.ok() ? r->open_columns : 0;
  a.layers = g.size.k;
  std::set<NodeId> seen;
  for (std::size_t b = 0; b < buildings.size(); b += stride) {
    if (skip.count(buildings[b]->id) != 0) continue;
    const CityBox& box = boxes[b];
    const NodeIndex lo = g.nearest_unclamped(box.min);
    const NodeIndex hi = g.nearest_unclamped(box.max);
    for (int k = std::max(lo.k, 0); k <= std::min(hi.k, g.size.k - 1); ++k) {
      for (int j = std::max(lo.j, 0); j <= std::min(hi.j, g.size.j - 1); ++j) {
        for (int i = std::max(lo.i, 0); i <= std::min(hi.i, g.size.i - 1); ++i) {
          const NodeId id = g.id({i, j, k});
          if (!seen.insert(id).second) continue;
          const Vec3 p = g.position(id);
          bool expected = false;
          const std::vector<std::size_t>& near =
              cells[std::size_t(cell(p.y(), model.box.min.y(), cells_y)) * std::size_t(cells_x) +
                    std::size_t(cell(p.x(), model.box.min.x(), cells_x))];
          for (const std::size_t c : near) {
            if (expected) break;
            const CityBox& other = boxes[c];
            if ((p.array() < other.min.array()).any() || (p.array() > other.max.array()).any()) {
              continue;
            }
            expected = inside(*buildings[c], p);
          }
          ++a.checked;
          a.inside += expected ? 1 : 0;
          a.mismatched += (map.label(id) == Label::kBuilding) != expected ? 1 : 0;
          a.extra += (map.label(id) == Label::kBuilding) && !expected ? 1 : 0;
        }
      }
    }
  }
  return a;
}

LatticeGeometry lattice(const Vec3& origin, const Vec3& resolution, const NodeIndex& size) {
  LatticeGeometry g;
  g.origin = origin;
  g.resolution = resolution;
  g.size = size;
  return g;
}

bool by_rays(const CityObject& o, const Vec3& p) { return test::inside_object(o, p); }

// Delft LoD1: inside the xy footprint (the union of the roof polygons, point in polygon) and
// between the lowest vertex and the flat roof.
bool by_footprint(const CityObject& o, const Vec3& p) {
  const CityBox box = object_box(o);
  if (p.z() < box.min.z() || p.z() > box.max.z()) return false;
  for (const CitySolid& s : o.solids) {
    for (const CitySurface& f : s.surfaces) {
      bool roof = true;
      for (const Vec3& q : f.outer) roof = roof && std::abs(q.z() - box.max.z()) < 1e-6;
      if (!roof) continue;
      std::vector<std::vector<Vec2>> rings(1);
      for (const Vec3& q : f.outer) rings[0].push_back(q.head<2>());
      for (const std::vector<Vec3>& h : f.inner) {
        rings.emplace_back();
        for (const Vec3& q : h) rings.back().push_back(q.head<2>());
      }
      if (test::inside_rings(p.x(), p.y(), rings)) return true;
    }
  }
  return false;
}

TEST(Voxelize, MultiLodMatchesRayParityExactly) {
  for (const char* lod : {"1.2", "1.3", "2.2"}) {
    CityReadOptions options;
    options.lod = lod;
    const CityModel m = load_local("multi_lod.json", kMultiLod, options);
    const Agreement a = compare(m, Vec3(0.6, 0.6, 0.6), 1, by_rays);
    EXPECT_GT(a.inside, 1000u) << lod;
    EXPECT_EQ(a.mismatched, 0u) << lod << ": " << a.mismatched << " of " << a.checked;
  }
}

TEST(Voxelize, SequenceMatchesRayParityExactly) {
  const CityModel m = load_local("small.city.jsonl", kSmall);
  const Agreement a = compare(m, Vec3(0.5, 0.5, 0.5), 1, by_rays);
  EXPECT_GT(a.inside, 500u);
  EXPECT_EQ(a.mismatched, 0u) << a.mismatched << " of " << a.checked;
}

// Real LoD2 data: the labels the rays refuse are the open columns the voxelizer fills over the
// solid's full height (conservative, voxelize.h), at most one column of nodes each, and a few
// nodes next to wall strips missing from the data, which fool two of the three rays; so are
// the labels it misses. Each well under 0.1 % of the inside nodes.
void expect_agreement_on_real_data(const Agreement& a) {
  EXPECT_GT(a.inside, 10000u);
  EXPECT_LE(double(a.extra),
            double(a.open_columns * std::size_t(a.layers)) + 0.001 * double(a.inside))
      << a.extra << " extra, " << a.open_columns << " open columns";
  EXPECT_LT(double(a.mismatched - a.extra), 0.001 * double(a.inside))
      << a.mismatched - a.extra << " missed of " << a.inside;
}

TEST(Voxelize, DelfshavenAgreesWithRayParity) {
  const CityModel m = load_local("delfshaven.city.json", kRotterdam);
  const std::set<std::string> open(m.open_solid_objects.begin(), m.open_solid_objects.end());
  expect_agreement_on_real_data(compare(m, Vec3(1.0, 1.0, 1.0), 25, by_rays, open));
}

TEST(Voxelize, RotterdamSubsetAgreesWithRayParity) {
  const CityModel m = load_local("rotterdam_subset.json", kRotterdam);
  const Agreement a = compare(m, Vec3(1.0, 1.0, 1.0), 1, by_rays);
  expect_agreement_on_real_data(a);
  EXPECT_EQ(a.open_columns, 0u);
}

TEST(Voxelize, DelftMatchesFootprintsExactly) {
  const CityModel m = load_local("delft.json", kDelft);
  const Agreement a = compare(m, Vec3(1.0, 1.0, 0.5), 1, by_footprint);
  EXPECT_GT(a.inside, 10000u);
  EXPECT_EQ(a.mismatched, 0u) << a.mismatched << " of " << a.checked;
}

// Points read off the files by hand (local = scaled integers; the heights are the roof and
// floor crossings at the footprint centroid).
TEST(Voxelize, HandCheckedPoints) {
  {
    const CityModel m = load_local("delfshaven.city.json", kRotterdam);
    // {00138BE2-...}: floor 0, roof 15.6 at its centroid (259.985, 376.887).
    EXPECT_EQ(voxel_label_at(m, {259.985, 376.887, 7.8}), Label::kBuilding);
    EXPECT_EQ(voxel_label_at(m, {259.985, 376.887, 17.6}), Label::kFree);
    EXPECT_EQ(voxel_label_at(m, {270.985, 376.887, 5.0}), Label::kFree);  // the street east
    // {7AF44121-...}: roof 15.288 at (354.979, 399.615).
    EXPECT_EQ(voxel_label_at(m, {354.979, 399.615, 7.0}), Label::kBuilding);
    EXPECT_EQ(voxel_label_at(m, {354.979, 399.615, 15.8}), Label::kFree);
  }
  {
    const CityModel m = load_local("rotterdam_subset.json", kRotterdam);
    EXPECT_EQ(voxel_label_at(m, {534.761, 212.087, 7.7}), Label::kBuilding);  // roof 15.421
    EXPECT_EQ(voxel_label_at(m, {534.761, 212.087, 16.5}), Label::kFree);
    EXPECT_EQ(voxel_label_at(m, {548.761, 212.087, 5.0}), Label::kFree);
    EXPECT_EQ(voxel_label_at(m, {524.660, 196.774, 7.6}), Label::kBuilding);  // roof 15.211
    EXPECT_EQ(voxel_label_at(m, {524.660, 196.774, 16.2}), Label::kFree);
  }
  {
    const CityModel m = load_local("delft.json", kDelft);
    EXPECT_EQ(voxel_label_at(m, {396.359, 54.834, 3.4}), Label::kBuilding);  // 0.352 .. 6.452
    EXPECT_EQ(voxel_label_at(m, {396.359, 54.834, 7.5}), Label::kFree);
    EXPECT_EQ(voxel_label_at(m, {407.359, 54.834, 2.0}), Label::kFree);
    EXPECT_EQ(voxel_label_at(m, {273.273, 165.006, 2.0}), Label::kBuilding);  // 0.732 .. 3.312
    EXPECT_EQ(voxel_label_at(m, {273.273, 165.006, 4.3}), Label::kFree);
  }
  {
    const CityModel m = load_local("small.city.jsonl", kSmall);
    // NL.IMBAG.Pand.0503100000005156-0: -44.957 .. -36.242 (NAP 0.691 .. 9.406).
    EXPECT_EQ(voxel_label_at(m, {-347.160, 248.387, -40.0}), Label::kBuilding);
    EXPECT_EQ(voxel_label_at(m, {-347.160, 248.387, -35.0}), Label::kFree);
    EXPECT_EQ(voxel_label_at(m, {-341.160, 248.387, -40.0}), Label::kFree);
    EXPECT_EQ(voxel_label_at(m, {-493.013, 66.939, -44.0}), Label::kBuilding);
    EXPECT_EQ(voxel_label_at(m, {-493.013, 66.939, -42.0}), Label::kFree);
  }
  {
    const CityModel m = load_local("multi_lod.json", kMultiLod);
    EXPECT_EQ(voxel_label_at(m, {535.042, 158.278, 6.0}), Label::kBuilding);  // 2.005 .. 9.526
    EXPECT_EQ(voxel_label_at(m, {535.042, 158.278, 10.5}), Label::kFree);
    EXPECT_EQ(voxel_label_at(m, {541.042, 158.278, 6.0}), Label::kFree);
    EXPECT_EQ(voxel_label_at(m, {103.865, 206.118, 4.4}), Label::kBuilding);  // 2.99 .. 5.779
    EXPECT_EQ(voxel_label_at(m, {103.865, 206.118, 6.5}), Label::kFree);
  }
}

// Building 2128302 of multi_lod.json: LoD1.2 is a flat roof at 9.188, LoD2.2 a slanted roof
// from 7.467 at its north eaves to 9.978 near the ridge.
TEST(Voxelize, Lod1AndLod2DifferWhereTheirRoofsDiffer) {
  CityReadOptions lod12;
  lod12.lod = "1.2";
  CityReadOptions lod22;
  lod22.lod = "2.2";
  const CityModel flat = load_local("multi_lod.json", kMultiLod, lod12);
  const CityModel slanted = load_local("multi_lod.json", kMultiLod, lod22);
  const Vec3 eaves(535.862575, 162.92375, 8.3);  // under the flat roof, over the slanted one
  const Vec3 ridge(534.410125, 156.8175, 9.6);   // over the flat roof, under the slanted one
  EXPECT_EQ(voxel_label_at(flat, eaves), Label::kBuilding);
  EXPECT_EQ(voxel_label_at(slanted, eaves), Label::kFree);
  EXPECT_EQ(voxel_label_at(flat, ridge), Label::kFree);
  EXPECT_EQ(voxel_label_at(slanted, ridge), Label::kBuilding);
  // Both LoDs agree below the eaves.
  EXPECT_EQ(voxel_label_at(flat, {535.042, 158.278, 5.0}), Label::kBuilding);
  EXPECT_EQ(voxel_label_at(slanted, {535.042, 158.278, 5.0}), Label::kBuilding);
}

TEST(Voxelize, TerrainFromTheData) {
  // Delfshaven: every GroundSurface is at NAP 0, so is every column, and the nodes at z = 0
  // outside buildings are ground.
  const CityModel m = load_local("delfshaven.city.json", kRotterdam);
  OccupancyMap map(lattice(Vec3(0.0, 0.0, 0.0), Vec3(2.0, 2.0, 3.0), {523, 326, 16}));
  const LatticeGeometry& g = map.geometry();
  VoxelizeOptions centre;
  centre.rule = VoxelRule::kCentre;  // node ground when its centre is at or below the terrain
  const Result<VoxelizeReport> r = voxelize(m, map, centre);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->columns_ground_surface, 0u);
  EXPECT_GT(r->columns_ground_building, 20000u);
  EXPECT_EQ(r->columns_ground_building + r->columns_ground_nearest, g.column_count());
  // Buildings whose footprint holds no column centre (a 2 m grid) leave no node.
  EXPECT_GE(r->objects_in_lattice, 845u);
  for (int j = 0; j < g.size.j; j += 17) {
    for (int i = 0; i < g.size.i; i += 13) {
      EXPECT_EQ(map.terrain_elevation(i, j), 0.0);
      const Label bottom = map.label(g.id({i, j, 0}));
      EXPECT_TRUE(bottom == Label::kGround || bottom == Label::kBuilding);
      EXPECT_NE(map.label(g.id({i, j, 1})), Label::kGround);
    }
  }
  // Delft: roads and land use give the ground where they are; bridges are sheets (other).
  const CityModel d = load_local("delft.json", kDelft);
  OccupancyMap dm(lattice(Vec3(0.0, 0.0, -1.5), Vec3(2.0, 2.0, 1.0), {263, 165, 20}));
  const LatticeGeometry& gd = dm.geometry();
  const Result<VoxelizeReport> rd = voxelize(d, dm, centre);
  ASSERT_TRUE(rd.ok()) << rd.error().message;
  EXPECT_GT(rd->columns_ground_surface, 5000u);
  EXPECT_GT(rd->other_nodes, 0u);
  // No Delft LoD1 solid has a floor: every column under a building is open (filled full height).
  EXPECT_GT(rd->open_columns, 2000u);
  // Under building b1105d28c (lowest vertex 0.352) the terrain is its ground.
  const NodeIndex under = gd.nearest_unclamped(Vec3(396.359, 54.834, 0.0));
  EXPECT_DOUBLE_EQ(dm.terrain_elevation(under.i, under.j), 0.352);
}

TEST(Voxelize, RefusesAModelOutsideTheLattice) {
  Result<CityModel> m = read_cityjson(test::city_file("multi_lod.json"));
  ASSERT_TRUE(m.ok());
  LatticeGeometry g;
  g.size = {10, 10, 10};
  OccupancyMap map(g);
  const Result<VoxelizeReport> r = voxelize(*m, map);  // still in RD New: x ~ 153000
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("no object overlaps the lattice"), std::string::npos)
      << r.error().message;
}

// Ties: a 4 m box whose roof is two triangles with their diagonal through node columns, and
// whose sides lie on node columns; every column on an edge or vertex is counted exactly once.
TEST(Voxelize, EdgesAndVerticesThroughNodeCentresCountOnce) {
  const std::string text = R"({"type": "CityJSON", "version": "2.0",
    "transform": {"scale": [1, 1, 1], "translate": [0, 0, 0]},
    "CityObjects": {"b": {"type": "Building", "geometry": [{"type": "Solid", "lod": "2",
      "boundaries": [[[[0,3,2,1]], [[4,5,6]], [[4,6,7]], [[0,1,5,4]], [[1,2,6,5]], [[2,3,7,6]],
                      [[3,0,4,7]]]]}]}},
    "vertices": [[0,0,0],[4,0,0],[4,4,0],[0,4,0],[0,0,4],[4,0,4],[4,4,4],[0,4,4]]})";
  const Result<CityModel> m = parse_cityjson(text, "box.json");
  ASSERT_TRUE(m.ok()) << m.error().message;
  LatticeGeometry g;
  g.origin = Vec3(-2.0, -2.0, -1.0);
  g.resolution = Vec3(1.0, 1.0, 1.0);
  g.size = {9, 9, 7};
  OccupancyMap map(g);
  VoxelizeOptions options;
  options.mark_terrain = false;
  options.rule = VoxelRule::kCentre;
  const Result<VoxelizeReport> r = voxelize(*m, map, options);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->open_columns, 0u);
  // Columns x in [0, 4), y in [0, 4) (the half-open rule), z 0..4 inclusive: 4 x 4 x 5 nodes.
  EXPECT_EQ(r->building_nodes, 80u);
  for (int x = 0; x < 4; ++x) {
    for (int y = 0; y < 4; ++y) {
      for (int z = 0; z <= 4; ++z) {
        EXPECT_EQ(map.label(NodeIndex{x + 2, y + 2, z + 1}), Label::kBuilding) << x << y << z;
      }
    }
  }
}

}  // namespace
}  // namespace corridor::city

namespace corridor::city {
namespace {

// fuzz_cityjson found int overflows on far-away coordinates and on the terrain's infinite lower
// bound; an object 1e7 m off a millimetre lattice must simply be outside it.
TEST(Voxelize, FarAwayObjectsAtFineResolution) {
  const std::string text = R"({"type": "CityJSON", "version": "2.0",
    "transform": {"scale": [0.001, 0.001, 0.001], "translate": [0, 0, 0]},
    "CityObjects": {
      "near": {"type": "Building", "geometry": [{"type": "Solid", "lod": "1", "boundaries":
        [[[[0,3,2,1]], [[4,5,6,7]], [[0,1,5,4]], [[1,2,6,5]], [[2,3,7,6]], [[3,0,4,7]]]]}]},
      "far": {"type": "Building", "geometry": [{"type": "Solid", "lod": "1", "boundaries":
        [[[[8,11,10,9]], [[12,13,14,15]], [[8,9,13,12]], [[9,10,14,13]], [[10,11,15,14]],
          [[11,8,12,15]]]]}]}},
    "vertices": [[0,0,0],[10,0,0],[10,10,0],[0,10,0],[0,0,10],[10,0,10],[10,10,10],[0,10,10],
      [-9000000000,-9000000000,0],[9000000000,-9000000000,0],[9000000000,9000000000,0],
      [-9000000000,9000000000,0],[-9000000000,-9000000000,9000000000],
      [9000000000,-9000000000,9000000000],[9000000000,9000000000,9000000000],
      [-9000000000,9000000000,9000000000]]})";
  const Result<CityModel> m = parse_cityjson(text, "far.json");
  ASSERT_TRUE(m.ok()) << m.error().message;
  LatticeGeometry g;
  g.origin = Vec3(0.0005, 0.0005, 0.0005);
  g.resolution = Vec3(0.001, 0.001, 0.001);
  g.size = {12, 12, 12};
  OccupancyMap map(g);
  const Result<VoxelizeReport> r = voxelize(*m, map);
  ASSERT_TRUE(r.ok()) << r.error().message;
  // The far box (9e6 m wide, all around) covers every column from z 0 to 9e6: all building.
  EXPECT_EQ(r->building_nodes, g.node_count());
  EXPECT_EQ(r->objects_in_lattice, 2u);
}

// The cell rule: a building rotated by 30 degrees about z (a 10 x 6 m footprint, 7.3 m high),
// against an exact, independent test of each node's cell: two convex polygons (the cell's square
// and the footprint) meet unless one of their edge normals separates them (separating axes),
// and the heights [z - dz/2, z + dz/2] and [0, 7.3] overlap.
bool cell_meets_footprint(const std::vector<Vec2>& footprint, const Vec2& centre, double hx,
                          double hy) {
  const std::vector<Vec2> square = {centre + Vec2(-hx, -hy), centre + Vec2(hx, -hy),
                                    centre + Vec2(hx, hy), centre + Vec2(-hx, hy)};
  for (const std::vector<Vec2>* poly : {&footprint, &square}) {
    for (std::size_t a = 0; a < poly->size(); ++a) {
      const Vec2 e = (*poly)[(a + 1) % poly->size()] - (*poly)[a];
      const Vec2 n(-e.y(), e.x());
      double lo1 = 1e300, hi1 = -1e300, lo2 = 1e300, hi2 = -1e300;
      for (const Vec2& p : footprint) {
        lo1 = std::min(lo1, n.dot(p));
        hi1 = std::max(hi1, n.dot(p));
      }
      for (const Vec2& p : square) {
        lo2 = std::min(lo2, n.dot(p));
        hi2 = std::max(hi2, n.dot(p));
      }
      if (hi1 < lo2 || hi2 < lo1) return false;
    }
  }
  return true;
}

CityModel rotated_building(std::vector<Vec2>& footprint) {
  const double c = std::cos(std::acos(-1.0) / 6.0), s = std::sin(std::acos(-1.0) / 6.0);
  const Vec2 centre(20.17, 13.41);
  footprint.clear();
  for (const Vec2& q : {Vec2(-5, -3), Vec2(5, -3), Vec2(5, 3), Vec2(-5, 3)}) {
    footprint.push_back(centre + Vec2(c * q.x() - s * q.y(), s * q.x() + c * q.y()));
  }
  const double top = 7.3;
  CitySolid solid;
  CitySurface floor, roof;
  for (int a = 3; a >= 0; --a) floor.outer.emplace_back(footprint[a].x(), footprint[a].y(), 0.0);
  for (int a = 0; a < 4; ++a) roof.outer.emplace_back(footprint[a].x(), footprint[a].y(), top);
  solid.surfaces = {floor, roof};
  for (int a = 0; a < 4; ++a) {
    const Vec2& p = footprint[a];
    const Vec2& q = footprint[(a + 1) % 4];
    CitySurface wall;
    wall.outer = {Vec3(p.x(), p.y(), 0.0), Vec3(q.x(), q.y(), 0.0), Vec3(q.x(), q.y(), top),
                  Vec3(p.x(), p.y(), top)};
    solid.surfaces.push_back(wall);
  }
  CityModel model;
  CityObject o;
  o.id = "rotated";
  o.type = "Building";
  o.solids = {solid};
  model.objects = {o};
  update_box(model);
  return model;
}

TEST(Voxelize, CellRuleMatchesAnExactCellTestOnARotatedBuilding) {
  std::vector<Vec2> footprint;
  const CityModel model = rotated_building(footprint);
  for (const Vec3& res : {Vec3(2.0, 2.0, 1.5), Vec3(8.0, 8.0, 3.0), Vec3(3.0, 1.0, 2.0)}) {
    OccupancyMap cells(lattice(Vec3(0.0, 0.0, -1.0), res,
                               {int(45 / res.x()), int(30 / res.y()), int(14 / res.z())}));
    OccupancyMap centres(cells.geometry());
    VoxelizeOptions options;
    options.mark_terrain = false;
    ASSERT_TRUE(voxelize(model, cells, options).ok());
    options.rule = VoxelRule::kCentre;
    ASSERT_TRUE(voxelize(model, centres, options).ok());
    const LatticeGeometry& g = cells.geometry();
    EXPECT_EQ(cells.occupied_cell_half_extent(), 0.5 * res);
    EXPECT_EQ(centres.occupied_cell_half_extent(), Vec3::Zero());
    std::size_t expected_nodes = 0, centre_nodes = 0;
    for (NodeId id = 0; id < NodeId(g.node_count()); ++id) {
      const Vec3 p = g.position(id);
      const bool z_meets = p.z() - 0.5 * res.z() <= 7.3 && p.z() + 0.5 * res.z() >= 0.0;
      const bool expected =
          z_meets && cell_meets_footprint(footprint, p.head<2>(), 0.5 * res.x(), 0.5 * res.y());
      expected_nodes += expected ? 1 : 0;
      EXPECT_EQ(cells.label(id) == Label::kBuilding, expected)
          << "node at " << p.transpose() << ", resolution " << res.transpose();
      // The centre rule's nodes are a subset.
      if (centres.label(id) == Label::kBuilding) {
        ++centre_nodes;
        EXPECT_EQ(cells.label(id), Label::kBuilding);
      }
    }
    EXPECT_GT(expected_nodes, centre_nodes) << res.transpose();
  }
}

// On a real LoD2 district: every node whose cell holds a point inside a building (a 3 x 3 x 3
// grid of points over the closed cell: corners, edge and face centres, centre; ray parity) is
// building under the cell rule. Buildings whose shells are open (a roof face missing: no inside
// to speak of, filled by the centre rule's repair) are left out of the check. is building under the
// cell rule, and every building node's cell meets a building's box (the rule adds nothing far from
// the data).
TEST(Voxelize, CellRuleCoversEveryPointOfTheSolidsOfDelfshaven) {
  CityModel m = load_local("delfshaven.city.json", kRotterdam);
  // A corner of the district (the first 25 closed buildings) at a coarse resolution.
  const std::set<std::string> open(m.open_solid_objects.begin(), m.open_solid_objects.end());
  std::erase_if(m.objects, [&](const CityObject& o) { return open.count(o.id) != 0; });
  m.objects.resize(25);
  update_box(m);
  const Vec3 res(6.0, 6.0, 3.0);
  LatticeGeometry g;
  g.resolution = res;
  g.origin = m.box.min - Vec3(6.0, 6.0, 3.0) + Vec3(0.1234, 0.0567, 0.0891);
  const Vec3 extent = m.box.max - g.origin + Vec3(6.0, 6.0, 3.0);
  g.size = {int(extent.x() / res.x()) + 1, int(extent.y() / res.y()) + 1,
            int(extent.z() / res.z()) + 1};
  OccupancyMap map(g);
  VoxelizeOptions options;
  options.mark_terrain = false;
  const Result<VoxelizeReport> r = voxelize(m, map, options);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_GT(r->cell_only_nodes, 0u);
  std::size_t checked = 0, hit = 0;
  for (NodeId id = 0; id < NodeId(g.node_count()); ++id) {
    const Vec3 p = g.position(id);
    bool inside = false;
    bool near_box = false;
    for (const CityObject& o : m.objects) {
      const CityBox b = object_box(o);
      const Vec3 lo = p - 0.5 * res, hi = p + 0.5 * res;
      if ((hi.array() < b.min.array()).any() || (lo.array() > b.max.array()).any()) continue;
      near_box = true;
      for (int a = 0; a < 3 && !inside; ++a) {
        for (int b2 = 0; b2 < 3 && !inside; ++b2) {
          for (int c = 0; c < 3 && !inside; ++c) {
            const Vec3 q = lo + Vec3(a * res.x(), b2 * res.y(), c * res.z()) / 2.0;
            inside = test::inside_object(o, q);
          }
        }
      }
      if (inside) break;
    }
    if (map.label(id) == Label::kBuilding) {
      EXPECT_TRUE(near_box) << p.transpose();
    }
    if (!near_box) continue;
    ++checked;
    hit += inside ? 1 : 0;
    if (inside) {
      EXPECT_EQ(map.label(id), Label::kBuilding) << "node at " << p.transpose();
    }
  }
  EXPECT_GT(checked, 300u);
  EXPECT_GT(hit, 100u);
}

}  // namespace
}  // namespace corridor::city
