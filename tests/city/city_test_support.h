// Shared by the city tests: the shipped files, and an independent point-in-solid computation
// (3D ray parity along non-vertical directions, ray against each polygon's plane, then point in
// polygon in that plane) that shares no code with the voxelizer's vertical scanline.
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <string>
#include <vector>

#include "corridor/city/city_model.h"
#include "corridor/city/cityjson.h"
#include "corridor/city/voxelize.h"

namespace corridor::city::test {

inline std::string city_file(const std::string& name) {
  return std::string(CORRIDOR_SOURCE_DIR) + "/data/cities/" + name;
}

// Reads a shipped file and moves it by -translate (its CityJSON transform's translate), so that
// local coordinates are the file's scaled integers: the numbers the tests quote.
inline CityModel load_local(const std::string& name, const Vec3& translate,
                            const CityReadOptions& options = {}) {
  Result<CityModel> model = read_cityjson(city_file(name), options);
  EXPECT_TRUE(model.ok()) << (model.ok() ? "" : model.error().message);
  if (!model.ok()) return {};
  city::translate(*model, -translate);
  return std::move(*model);
}

// Even-odd point in polygon in 2D (u, v) coordinates of a ring list.
inline bool inside_rings(double u, double v, const std::vector<std::vector<Vec2>>& rings) {
  bool inside = false;
  for (const std::vector<Vec2>& ring : rings) {
    for (std::size_t a = 0, b = ring.size() - 1; a < ring.size(); b = a++) {
      const Vec2& p = ring[a];
      const Vec2& q = ring[b];
      if ((p.y() > v) != (q.y() > v) &&
          u < p.x() + (v - p.y()) * (q.x() - p.x()) / (q.y() - p.y())) {
        inside = !inside;
      }
    }
  }
  return inside;
}

// Number of polygons of `solid` the ray p + t d (t > 0) crosses.
inline int ray_crossings(const CitySolid& solid, const Vec3& p, const Vec3& d) {
  int hits = 0;
  for (const CitySurface& s : solid.surfaces) {
    // Plane: best-fit normal by cross products around the centroid.
    Vec3 c = Vec3::Zero();
    for (const Vec3& q : s.outer) c += q;
    c /= double(s.outer.size());
    Vec3 n = Vec3::Zero();
    for (std::size_t a = 0; a < s.outer.size(); ++a) {
      n += (s.outer[a] - c).cross(s.outer[(a + 1) % s.outer.size()] - c);
    }
    const double nd = n.dot(d);
    if (n.norm() == 0.0 || std::abs(nd) < 1e-12 * n.norm()) continue;
    const double t = n.dot(c - p) / nd;
    if (t <= 0.0) continue;
    const Vec3 hit = p + t * d;
    // Project onto the plane's two axes other than its dominant normal axis.
    int drop = 0;
    n.cwiseAbs().maxCoeff(&drop);
    const int u = (drop + 1) % 3;
    const int v = (drop + 2) % 3;
    std::vector<std::vector<Vec2>> rings;
    auto add = [&](const std::vector<Vec3>& r) {
      std::vector<Vec2> ring;
      for (const Vec3& q : r) ring.emplace_back(q[u], q[v]);
      rings.push_back(std::move(ring));
    };
    add(s.outer);
    for (const std::vector<Vec3>& h : s.inner) add(h);
    if (inside_rings(hit[u], hit[v], rings)) ++hits;
  }
  return hits;
}

// Inside by majority over three steep (about 3 degrees off vertical), non-vertical rays of
// different azimuths, up and down: real LoD2 data lacks wall strips, which a steep ray crosses
// only within a few decimetres of the wall.
inline bool inside_by_rays(const CitySolid& solid, const Vec3& p) {
  static const Vec3 kDirections[3] = {Vec3(0.051, 0.027, 1.0).normalized(),
                                      Vec3(-0.043, 0.049, -1.0).normalized(),
                                      Vec3(0.031, -0.061, 1.0).normalized()};
  int votes = 0;
  for (const Vec3& d : kDirections) votes += ray_crossings(solid, p, d) % 2;
  return votes >= 2;
}

inline bool inside_object(const CityObject& o, const Vec3& p) {
  for (const CitySolid& s : o.solids) {
    if (inside_by_rays(s, p)) return true;
  }
  return false;
}

// The label the voxelizer gives a node placed exactly at `p` (a small lattice centred there).
inline Label voxel_label_at(const CityModel& model, const Vec3& p) {
  LatticeGeometry g;
  g.resolution = Vec3(0.5, 0.5, 0.5);
  g.size = {41, 41, 1};
  g.origin = p - Vec3(20 * 0.5, 20 * 0.5, 0.0);
  OccupancyMap map(g);
  VoxelizeOptions options;
  options.mark_terrain = false;
  options.rule = VoxelRule::kCentre;  // compared with centre-in-solid tests
  const Result<VoxelizeReport> r = voxelize(model, map, options);
  EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().message);
  return map.label(NodeIndex{20, 20, 0});
}

}  // namespace corridor::city::test
