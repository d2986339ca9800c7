#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <vector>

#include "corridor/availability/availability_maps.h"
#include "lattice_test_support.h"

namespace corridor {
namespace {

constexpr double kPi = std::numbers::pi;
double deg(double d) { return d * kPi / 180.0; }

// --- Independent references ------------------------------------------------------------------

// Sky view straight from docs/model.md: every occupied non-ground node, elevation and bearing by
// atan2.
double brute_force_sky_view(const OccupancyMap& map, const Vec3& p) {
  const LatticeGeometry& g = map.geometry();
  std::array<double, 72> theta{};
  for (NodeId id = 0; id < g.node_count(); ++id) {
    const Label label = map.label(id);
    if (label != Label::kBuilding && label != Label::kOther) continue;
    const Vec3 r = g.position(id) - p;
    const double horizontal = std::hypot(r.x(), r.y());
    if (horizontal < 1e-12) {
      if (r.z() > 0.0) return 0.0;
      continue;
    }
    double bearing = std::atan2(r.y(), r.x()) * 180.0 / kPi;
    if (bearing < 0.0) bearing += 360.0;
    const int s = int(std::floor(bearing / 5.0 + 1e-9)) % 72;
    theta[std::size_t(s)] = std::max(theta[std::size_t(s)], std::atan2(r.z(), horizontal));
  }
  double sky = kPi;
  for (std::size_t s = 0; s < 36; ++s) sky = std::min(sky, kPi - theta[s] - theta[s + 36]);
  return sky;
}

// Optical flow by a geometric footprint test over every column; threshold 0 only (all tops equal).
bool brute_force_flat_ground_in_view(const OccupancyMap& map, const NodeIndex& n, double fov_deg) {
  const LatticeGeometry& g = map.geometry();
  if (map.occupied(n)) return false;
  const Vec3 p = g.position(n);
  const double h = p.z() - map.terrain_elevation(n.i, n.j);
  if (!(h > 0.0) || !std::isfinite(h)) return false;
  const double half = h * std::tan(deg(fov_deg / 2.0));
  std::vector<double> tops;
  for (int j = 0; j < g.size.j; ++j) {
    for (int i = 0; i < g.size.i; ++i) {
      const Vec3 c = g.position(NodeIndex{i, j, 0});
      if (std::abs(c.x() - p.x()) > half + 1e-9 || std::abs(c.y() - p.y()) > half + 1e-9) continue;
      double top = -1e300;
      for (int k = 0; k < g.size.k; ++k) {
        if (map.occupied(NodeIndex{i, j, k})) top = g.position(NodeIndex{i, j, k}).z();
      }
      if (top == -1e300) return false;
      tops.push_back(top);
    }
  }
  return std::all_of(tops.begin(), tops.end(), [&](double t) { return t == tops.front(); });
}

struct ReferenceFace {
  Vec3 normal;
  Vec3 centre;
  int order;  // +x, -x, +y, -y
};

// Every wall face of the map by definition (building node, free horizontal neighbour or edge).
std::vector<ReferenceFace> all_faces(const OccupancyMap& map) {
  const LatticeGeometry& g = map.geometry();
  const std::array<Vec3, 4> normals = {Vec3::UnitX(), -Vec3::UnitX(), Vec3::UnitY(),
                                       -Vec3::UnitY()};
  const std::array<std::array<int, 2>, 4> steps = {{{1, 0}, {-1, 0}, {0, 1}, {0, -1}}};
  std::vector<ReferenceFace> faces;
  for (NodeId id = 0; id < g.node_count(); ++id) {
    if (map.label(id) != Label::kBuilding) continue;
    const NodeIndex n = g.index(id);
    for (int q = 0; q < 4; ++q) {
      const NodeIndex m{n.i + steps[std::size_t(q)][0], n.j + steps[std::size_t(q)][1], n.k};
      if (g.contains(m) && map.label(g.id(m)) != Label::kFree) continue;
      faces.push_back({normals[std::size_t(q)],
                       g.position(n) + 0.5 * g.resolution.cwiseProduct(normals[std::size_t(q)]),
                       q});
    }
  }
  return faces;
}

std::optional<Wall> brute_force_wall(const std::vector<ReferenceFace>& faces, const Vec3& x,
                                     const Vec3& u, const AvailabilityParams& params) {
  const ReferenceFace* best = nullptr;
  double best_range = 0.0, best_d = 0.0;
  for (const ReferenceFace& f : faces) {
    if (std::abs(f.centre.z() - x.z()) > 1e-9) continue;
    const double d = (x - f.centre).dot(f.normal);
    Vec3 lateral = x - f.centre - d * f.normal;
    lateral.z() = 0.0;
    if (!(d > 0.0 && d < params.wall_range) || lateral.norm() > params.wall_range + 1e-9) continue;
    if (std::abs(u.dot(f.normal)) > std::sin(deg(params.wall_angle_deg)) + 1e-12) continue;
    const double range = (x - f.centre).norm();
    bool better = best == nullptr;
    if (!better) {
      if (std::abs(range - best_range) > 1e-9) {
        better = range < best_range;
      } else if (std::abs(d - best_d) > 1e-9) {
        better = d < best_d;
      } else if (f.order != best->order) {
        better = f.order < best->order;
      } else {  // mirror faces: smaller coordinate along the wall
        better = (f.order < 2 ? f.centre.y() : f.centre.x()) <
                 (best->order < 2 ? best->centre.y() : best->centre.x());
      }
    }
    if (better) {
      best = &f;
      best_range = range;
      best_d = d;
    }
  }
  if (best == nullptr) return std::nullopt;
  return Wall{best->normal, best_d, best->centre};
}

// A random city: terrain at varying heights, building columns of random heights, floating
// `other` runs (non-contiguous occupancy), a few ground nodes high up.
OccupancyMap random_city(std::uint32_t seed, const LatticeGeometry& g) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  OccupancyMap map(g);
  for (int j = 0; j < g.size.j; ++j) {
    for (int i = 0; i < g.size.i; ++i) {
      const int terrain_k = uni(rng) < 0.8 ? 0 : 1;
      map.set_terrain_elevation(i, j, g.position(NodeIndex{i, j, terrain_k}).z());
      for (int k = 0; k <= terrain_k; ++k) set(map, i, j, k, Label::kGround);
      const double r = uni(rng);
      if (r < 0.2) {
        const int top = int(uni(rng) * g.size.k);
        for (int k = 0; k <= std::min(top, g.size.k - 1); ++k) set(map, i, j, k, Label::kBuilding);
      } else if (r < 0.27) {
        const int k0 = 1 + int(uni(rng) * (g.size.k - 1));
        set(map, i, j, k0, Label::kOther);
        if (k0 + 2 < g.size.k) set(map, i, j, k0 + 2, Label::kOther);
      } else if (r < 0.3) {
        set(map, i, j, g.size.k - 1, Label::kGround);
      }
    }
  }
  return map;
}

// --- GPS sky view ---------------------------------------------------------------------------

TEST(SkyView, CanyonMatchesTwoAtanWOverTwoH) {
  // Two walls along y at x = 8 and x = 32 (node positions), rising to z = 18; the node column at
  // x = 20 sees W = 24 and H = 18 - z.
  const LatticeGeometry g = make_geometry(Vec3::Zero(), Vec3(2, 2, 3), {21, 11, 8});
  OccupancyMap map(g);
  for (int j = 0; j < 11; ++j) {
    for (int k = 0; k <= 6; ++k) {
      set(map, 4, j, k, Label::kBuilding);
      set(map, 16, j, k, Label::kBuilding);
    }
  }
  const std::vector<double> sky = sky_view_angles(map);
  const double w = 24.0;
  for (int k = 0; k <= 5; ++k) {
    const double h = 18.0 - 3.0 * k;
    const NodeId id = g.id({10, 5, k});
    EXPECT_NEAR(sky[id], 2.0 * std::atan(w / (2.0 * h)), 1e-12) << "k=" << k;
    EXPECT_NEAR(sky_view_angle(map, g.position(id)), 2.0 * std::atan(w / (2.0 * h)), 1e-12);
  }
  EXPECT_NEAR(sky[g.id({10, 5, 2})], kPi / 2.0, 1e-12);  // W = 2H: 90 deg
  // Level with the wall tops and above: nothing above the horizon.
  EXPECT_DOUBLE_EQ(sky[g.id({10, 5, 6})], kPi);
  EXPECT_DOUBLE_EQ(sky[g.id({10, 5, 7})], kPi);
  EXPECT_EQ(sky[g.id({4, 5, 3})], 0.0);  // occupied
}

TEST(SkyView, GpsSwitchesStrictlyAtTheThreshold) {
  const LatticeGeometry g = make_geometry(Vec3::Zero(), Vec3(2, 2, 3), {21, 11, 8});
  OccupancyMap map(g);
  for (int j = 0; j < 11; ++j) {
    for (int k = 0; k <= 6; ++k) {
      set(map, 4, j, k, Label::kBuilding);
      set(map, 16, j, k, Label::kBuilding);
    }
  }
  const NodeId id = g.id({10, 5, 1});  // H = 15: sky view 2 atan(12/15) = 77.32 deg
  const double sky_deg = 2.0 * std::atan(12.0 / 15.0) * 180.0 / kPi;
  AvailabilityParams params;
  params.gps_sky_view_deg = sky_deg - 0.01;
  EXPECT_TRUE(AvailabilityMaps::compute(map, {}, params).available(id, NavigationMode::kGps));
  params.gps_sky_view_deg = sky_deg + 0.01;
  EXPECT_FALSE(AvailabilityMaps::compute(map, {}, params).available(id, NavigationMode::kGps));
  // Benchmark threshold 90 deg: W = 2H gives exactly 90, which is not greater.
  params.gps_sky_view_deg = 90.0;
  const AvailabilityMaps maps = AvailabilityMaps::compute(map, {}, params);
  EXPECT_FALSE(maps.available(g.id({10, 5, 2}), NavigationMode::kGps));
  EXPECT_TRUE(maps.available(g.id({10, 5, 3}), NavigationMode::kGps));  // H = 9: 106 deg
}

TEST(SkyView, OpenFieldIs180AndGroundNeverCounts) {
  const LatticeGeometry g = make_geometry(Vec3(-10, -10, 0), Vec3(2, 2, 3), {11, 11, 6});
  OccupancyMap map(g);
  apply_flat_terrain(map, 0.0);
  // A ground "hill" rising to the top and a ground node floating above: still ground.
  for (int k = 0; k < 6; ++k) set(map, 7, 5, k, Label::kGround);
  set(map, 2, 2, 5, Label::kGround);
  const AvailabilityMaps maps = AvailabilityMaps::compute(map, {}, AvailabilityParams{});
  const std::vector<double> sky = sky_view_angles(map);
  for (NodeId id = 0; id < g.node_count(); ++id) {
    if (map.occupied(id)) continue;
    EXPECT_DOUBLE_EQ(sky[id], kPi);
    EXPECT_TRUE(maps.available(id, NavigationMode::kGps));
  }
  // The same column as `other` does hide sky.
  for (int k = 1; k < 6; ++k) set(map, 7, 5, k, Label::kOther);
  const std::vector<double> hidden = sky_view_angles(map);
  // From (5, 5, 1): the column is 4 m away and rises 12 m above: theta = atan(3) in sector 0.
  EXPECT_NEAR(hidden[g.id({5, 5, 1})], kPi - std::atan(3.0), 1e-12);
}

TEST(SkyView, ObstacleOverheadLeavesNoSky) {
  const LatticeGeometry g = make_geometry(Vec3::Zero(), Vec3(2, 2, 3), {5, 5, 5});
  OccupancyMap map(g);
  apply_flat_terrain(map, 0.0);
  set(map, 2, 2, 3, Label::kOther);  // a canopy over the node column (2, 2)
  const std::vector<double> sky = sky_view_angles(map);
  EXPECT_EQ(sky[g.id({2, 2, 1})], 0.0);
  EXPECT_EQ(sky[g.id({2, 2, 2})], 0.0);
  // Above it, the own-column obstacle is below the horizon and does not count.
  EXPECT_DOUBLE_EQ(sky[g.id({2, 2, 4})], kPi);
}

TEST(SkyView, FastEqualsBruteForceOnRandomMaps) {
  for (std::uint32_t seed : {1u, 2u, 3u}) {
    const LatticeGeometry g = make_geometry(Vec3(-5, 3, 1), Vec3(2, 3, 2.5), {17, 13, 6});
    const OccupancyMap map = random_city(seed, g);
    const std::vector<double> sky = sky_view_angles(map);
    int checked = 0, partial = 0;
    for (NodeId id = 0; id < g.node_count(); ++id) {
      if (map.occupied(id)) continue;
      const double expected = brute_force_sky_view(map, g.position(id));
      ASSERT_NEAR(sky[id], expected, 1e-12) << "seed " << seed << " node " << id;
      ASSERT_NEAR(sky_view_angle(map, g.position(id)), expected, 1e-12);
      ++checked;
      if (expected > 0.0 && expected < kPi) ++partial;
    }
    EXPECT_GT(partial, checked / 4);  // the map exercises the interesting cases
  }
}

// The field skips tiles of the column pyramid that cannot raise a tangent; on maps large and
// sparse enough for whole tiles to be skipped (several pyramid levels, open gaps, a few tall
// columns far away) it must still agree with the brute force at every node, including the
// upper layers that only the far tall columns shadow and the sectors that stay clear.
TEST(SkyView, PrunedFieldEqualsBruteForceOnLargeSparseMaps) {
  for (std::uint32_t seed : {7u, 8u}) {
    const LatticeGeometry g = make_geometry(Vec3(0, 0, 0), Vec3(2, 3, 3), {70, 45, 9});
    OccupancyMap map(g);
    apply_flat_terrain(map, 0.0);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> uni(0.0, 1.0);
    for (int j = 0; j < g.size.j; ++j) {
      for (int i = 0; i < g.size.i; ++i) {
        const double r = uni(rng);
        // Dense low blocks in one corner, sparse tall columns elsewhere.
        const int top = (i < 20 && j < 15 && r < 0.5) ? 1 + int(uni(rng) * 3)
                        : r < 0.03                    ? 3 + int(uni(rng) * (g.size.k - 3))
                                                      : 0;
        for (int k = 1; k <= std::min(top, g.size.k - 1); ++k) set(map, i, j, k, Label::kBuilding);
      }
    }
    const std::vector<double> sky = sky_view_angles(map, 2);
    int partial = 0;
    for (NodeId id = 0; id < g.node_count(); id += 3) {
      if (map.occupied(id)) continue;
      const double expected = brute_force_sky_view(map, g.position(id));
      ASSERT_NEAR(sky[id], expected, 1e-12) << "seed " << seed << " node " << id;
      if (expected > 0.0 && expected < kPi) ++partial;
    }
    EXPECT_GT(partial, 1000);
  }
}

// --- Optical flow ---------------------------------------------------------------------------

OccupancyMap flat_ground(const LatticeGeometry& g) {
  OccupancyMap map(g);
  apply_flat_terrain(map, 0.0);
  return map;
}

TEST(OpticalFlow, FlatGroundIsAvailableEverywhereAboveIt) {
  const LatticeGeometry g = make_geometry(Vec3::Zero(), Vec3(2, 2, 3), {21, 21, 10});
  const OccupancyMap map = flat_ground(g);
  const AvailabilityMaps maps = AvailabilityMaps::compute(map, {}, AvailabilityParams{});
  for (NodeId id = 0; id < g.node_count(); ++id) {
    EXPECT_EQ(maps.available(id, NavigationMode::kOpticalFlow), !map.occupied(id));
  }
}

TEST(OpticalFlow, BoxMakesItUnavailableWhenItEntersTheFootprint) {
  const LatticeGeometry g = make_geometry(Vec3::Zero(), Vec3(2, 2, 3), {21, 21, 10});
  OccupancyMap map = flat_ground(g);
  set(map, 13, 10, 1, Label::kBuilding);  // 6 m east of column (10, 10), top at z = 3
  const AvailabilityMaps maps = AvailabilityMaps::compute(map, {}, AvailabilityParams{});
  // Footprint half-width 3k tan 30 deg: 5.196 m at k = 3 (box outside), 6.928 m at k = 4.
  for (int k = 1; k <= 3; ++k) {
    EXPECT_TRUE(maps.available(g.id({10, 10, k}), NavigationMode::kOpticalFlow)) << k;
  }
  for (int k = 4; k < 10; ++k) {
    EXPECT_FALSE(maps.available(g.id({10, 10, k}), NavigationMode::kOpticalFlow)) << k;
  }
  // Directly above the box: its own column's top differs from the others in view.
  EXPECT_FALSE(maps.available(g.id({13, 10, 2}), NavigationMode::kOpticalFlow));
  EXPECT_TRUE(maps.available(g.id({13, 10, 2}), NavigationMode::kIns));
}

TEST(OpticalFlow, FootprintBoundaryIsInclusivePerAxis) {
  const LatticeGeometry g = make_geometry(Vec3::Zero(), Vec3(2, 2, 3), {21, 21, 10});
  OccupancyMap map = flat_ground(g);
  set(map, 10, 13, 1, Label::kBuilding);  // 6 m north of column (10, 10)
  AvailabilityParams params;
  params.camera_fov_deg = {60.0, 90.0};  // y half-width = h exactly
  const AvailabilityMaps maps = AvailabilityMaps::compute(map, {}, params);
  EXPECT_TRUE(maps.available(g.id({10, 10, 1}), NavigationMode::kOpticalFlow));   // 3 m < 6 m
  EXPECT_FALSE(maps.available(g.id({10, 10, 2}), NavigationMode::kOpticalFlow));  // 6 m: on it
  // The x axis keeps 30 deg: the same box 6 m east is outside at k = 2 and 3.
  OccupancyMap east = flat_ground(g);
  set(east, 13, 10, 1, Label::kBuilding);
  const AvailabilityMaps east_maps = AvailabilityMaps::compute(east, {}, params);
  EXPECT_TRUE(east_maps.available(g.id({10, 10, 3}), NavigationMode::kOpticalFlow));
  EXPECT_FALSE(east_maps.available(g.id({10, 10, 4}), NavigationMode::kOpticalFlow));
}

TEST(OpticalFlow, VarianceThresholdIsThePopulationVariance) {
  const LatticeGeometry g = make_geometry(Vec3::Zero(), Vec3(2, 2, 3), {21, 21, 10});
  OccupancyMap map = flat_ground(g);
  set(map, 11, 10, 1, Label::kBuilding);
  // Node (10, 10, 2): h = 6, half-width 3.46 m: a 3 x 3 footprint, tops {3, 0 x 8}:
  // variance = 9/9 - (3/9)^2 = 8/9 m^2.
  const NodeIndex n{10, 10, 2};
  AvailabilityParams params;
  params.optical_flow_max_elevation_variance = 8.0 / 9.0 - 1e-9;
  EXPECT_FALSE(
      AvailabilityMaps::compute(map, {}, params).available(g.id(n), NavigationMode::kOpticalFlow));
  EXPECT_FALSE(optical_flow_available(map, n, params));
  params.optical_flow_max_elevation_variance = 8.0 / 9.0 + 1e-9;
  EXPECT_TRUE(
      AvailabilityMaps::compute(map, {}, params).available(g.id(n), NavigationMode::kOpticalFlow));
  EXPECT_TRUE(optical_flow_available(map, n, params));
}

TEST(OpticalFlow, MissingGroundOrTerrainMakesItUnavailable) {
  const LatticeGeometry g = make_geometry(Vec3::Zero(), Vec3(2, 2, 3), {11, 11, 6});
  OccupancyMap map = flat_ground(g);
  set(map, 5, 5, 0, Label::kFree);  // a column without any occupied node (a hole in the map)
  const AvailabilityParams params;
  const AvailabilityMaps maps = AvailabilityMaps::compute(map, {}, params);
  EXPECT_FALSE(maps.available(g.id({5, 5, 1}), NavigationMode::kOpticalFlow));
  EXPECT_FALSE(maps.available(g.id({6, 5, 4}), NavigationMode::kOpticalFlow));  // hole in view
  EXPECT_TRUE(maps.available(g.id({6, 5, 1}), NavigationMode::kOpticalFlow));   // out of view
  EXPECT_FALSE(optical_flow_available(map, {5, 5, 1}, params));
  EXPECT_FALSE(optical_flow_available(map, {6, 5, 4}, params));
  EXPECT_TRUE(optical_flow_available(map, {6, 5, 1}, params));
  const OccupancyMap no_terrain(g);
  const AvailabilityMaps none = AvailabilityMaps::compute(no_terrain, {}, params);
  for (NodeId id = 0; id < g.node_count(); ++id) {
    EXPECT_FALSE(none.available(id, NavigationMode::kOpticalFlow));
  }
}

TEST(OpticalFlow, PrefixSumsEqualGeometricBruteForceOnRandomMaps) {
  for (std::uint32_t seed : {4u, 5u}) {
    const LatticeGeometry g = make_geometry(Vec3(1, -2, 0), Vec3(2, 1.5, 3), {19, 23, 7});
    const OccupancyMap map = random_city(seed, g);
    const AvailabilityParams params;
    const AvailabilityMaps maps = AvailabilityMaps::compute(map, {}, params);
    int available = 0;
    for (NodeId id = 0; id < g.node_count(); ++id) {
      const NodeIndex n = g.index(id);
      const bool expected = brute_force_flat_ground_in_view(map, n, 60.0);
      ASSERT_EQ(maps.available(id, NavigationMode::kOpticalFlow), expected) << id;
      ASSERT_EQ(optical_flow_available(map, n, params), expected) << id;
      available += expected ? 1 : 0;
    }
    EXPECT_GT(available, 10);
  }
}

// --- Landmarks ------------------------------------------------------------------------------

TEST(Landmark, FieldOfViewAndOcclusion) {
  const LatticeGeometry g = make_geometry(Vec3::Zero(), Vec3(2, 2, 3), {21, 21, 10});
  OccupancyMap map = flat_ground(g);
  const AvailabilityParams params;
  const Vec3 x = g.position(NodeIndex{10, 10, 4});                 // (20, 20, 12), h = 12
  const double edge = 12.0 * std::tan(deg(30.0));                  // 6.928 m on the ground
  EXPECT_TRUE(landmark_visible(map, x, Vec3(20, 20, 0), params));  // straight below
  EXPECT_TRUE(landmark_visible(map, x, Vec3(20 + edge * (1 - 1e-9), 20, 0), params));
  EXPECT_TRUE(landmark_visible(map, x, Vec3(20, 20 - edge * (1 - 1e-9), 0), params));
  EXPECT_TRUE(landmark_visible(map, x, Vec3(26.9, 13.1, 0), params));  // image corner: square
  EXPECT_FALSE(landmark_visible(map, x, Vec3(27.0, 20, 0), params));   // 30.26 deg off nadir
  EXPECT_FALSE(landmark_visible(map, x, Vec3(20, 13.0, 0), params));
  EXPECT_FALSE(landmark_visible(map, x, Vec3(20, 20, 15), params));  // above the camera
  EXPECT_FALSE(landmark_visible(map, x, Vec3(20, 20, 12), params));  // level with it
  // A box on the line of sight, halfway down.
  set(map, 10, 10, 2, Label::kBuilding);
  EXPECT_FALSE(landmark_visible(map, x, Vec3(20, 20, 0), params));
  EXPECT_TRUE(landmark_visible(map, x, Vec3(26, 20, 0), params));  // line passes beside it
}

TEST(Landmark, GroundNodesWithinOneResolutionOfTheLandmarkDoNotHideIt) {
  // A wide camera low over the ground looks at a landmark 5 m away: the line of sight crosses the
  // ground node beside the landmark's own (sample at 1.67 m, 1 m up, rounds to (24, 20, 0)).
  const LatticeGeometry g = make_geometry(Vec3::Zero(), Vec3(2, 2, 3), {21, 21, 4});
  OccupancyMap map = flat_ground(g);
  AvailabilityParams params;
  params.camera_fov_deg = {120.0, 120.0};
  const Vec3 x = g.position(NodeIndex{10, 10, 1});  // (20, 20, 3)
  EXPECT_TRUE(landmark_visible(map, x, Vec3(25, 20, 0), params));
  // Ground occludes like anything else: a bump at (22, 20, 3) on the line (sample (21.7, 2)).
  set(map, 11, 10, 1, Label::kGround);
  EXPECT_FALSE(landmark_visible(map, x, Vec3(25, 20, 0), params));
}

TEST(Landmark, RooftopLandmarkIsVisibleTheOneUnderTheRoofIsNot) {
  const LatticeGeometry g = make_geometry(Vec3::Zero(), Vec3(2, 2, 3), {21, 21, 10});
  OccupancyMap map = flat_ground(g);
  for (int k = 0; k <= 2; ++k) set(map, 5, 10, k, Label::kBuilding);  // roof top node z = 6
  const AvailabilityParams params;
  const Vec3 x = g.position(NodeIndex{5, 10, 5});  // (10, 20, 15)
  EXPECT_TRUE(landmark_visible(map, x, Vec3(10, 20, 6), params));
  EXPECT_FALSE(landmark_visible(map, x, Vec3(10, 20, 0), params));
}

TEST(Landmark, MapListsTheVisibleLandmarksOfEveryNode) {
  const LatticeGeometry g = make_geometry(Vec3::Zero(), Vec3(2, 2, 3), {21, 21, 10});
  OccupancyMap map = flat_ground(g);
  apply_box(map, {Vec3(14, 14, 0), Vec3(18, 18, 12), Label::kBuilding});
  const std::vector<Vec3> landmarks = {Vec3(10, 10, 0), Vec3(30, 12, 0), Vec3(16, 16, 12),
                                       Vec3(20, 20, 0)};
  const AvailabilityParams params;
  const AvailabilityMaps maps = AvailabilityMaps::compute(map, landmarks, params);
  int with_landmark = 0;
  for (NodeId id = 0; id < g.node_count(); ++id) {
    std::vector<std::uint32_t> expected;
    if (!map.occupied(id)) {
      for (std::uint32_t l = 0; l < landmarks.size(); ++l) {
        if (landmark_visible(map, g.position(id), landmarks[l], params)) expected.push_back(l);
      }
    }
    const std::span<const std::uint32_t> got = maps.visible_landmarks(id);
    ASSERT_EQ(std::vector<std::uint32_t>(got.begin(), got.end()), expected) << id;
    EXPECT_EQ(maps.available(id, NavigationMode::kLandmark), !expected.empty());
    with_landmark += expected.empty() ? 0 : 1;
  }
  EXPECT_GT(with_landmark, 100);
  // Node above (10, 10) at h = 9 sees the first landmark straight below; the fourth is 10 m off
  // per axis, beyond the 5.2 m half-width.
  const std::span<const std::uint32_t> seen = maps.visible_landmarks(g.id({5, 5, 3}));
  EXPECT_EQ(std::vector<std::uint32_t>(seen.begin(), seen.end()), std::vector<std::uint32_t>{0});
}

// --- Walls ----------------------------------------------------------------------------------

// One building block x in [20, 24], y in [20, 24] (nodes i, j = 10..12), full height.
OccupancyMap single_block(const LatticeGeometry& g) {
  OccupancyMap map = flat_ground(g);
  apply_box(map, {Vec3(20, 20, 0), Vec3(24, 24, 9), Label::kBuilding});
  return map;
}

Vec3 at_angle_to_x_wall(double angle_deg) {  // horizontal, `angle` away from the +x face plane
  return Vec3(std::sin(deg(angle_deg)), std::cos(deg(angle_deg)), 0.0);
}

TEST(Walls, NodeInFrontOfAFace) {
  const LatticeGeometry g = make_geometry(Vec3::Zero(), Vec3(2, 2, 3), {31, 25, 4});
  const OccupancyMap map = single_block(g);
  const AvailabilityMaps maps = AvailabilityMaps::compute(map, {}, AvailabilityParams{});
  const NodeId x = g.id({15, 11, 2});  // (30, 22, 6): 5 m east of the face x = 25
  const std::optional<Wall> wall = maps.wall_for_edge(x, Vec3::UnitY());
  ASSERT_TRUE(wall.has_value());
  EXPECT_EQ(wall->normal, Vec3::UnitX());
  EXPECT_DOUBLE_EQ(wall->distance, 5.0);
  EXPECT_TRUE(wall->face_centre.isApprox(Vec3(25, 22, 6)));
  EXPECT_TRUE(maps.wall_in_range(x));
  // Angle to the wall: 29 deg passes, 31 deg fails (|u.n| = sin of it); vertical passes.
  EXPECT_TRUE(maps.wall_for_edge(x, at_angle_to_x_wall(29.0)).has_value());
  EXPECT_TRUE(maps.wall_for_edge(x, -at_angle_to_x_wall(29.0)).has_value());
  EXPECT_FALSE(maps.wall_for_edge(x, at_angle_to_x_wall(31.0)).has_value());
  EXPECT_FALSE(maps.wall_for_edge(x, Vec3::UnitX()).has_value());
  EXPECT_TRUE(maps.wall_for_edge(x, Vec3::UnitZ()).has_value());
  // Occupied nodes follow nothing.
  EXPECT_FALSE(maps.wall_for_edge(g.id({12, 11, 2}), Vec3::UnitY()).has_value());
  // Guidance availability through the registry: wall following's per-edge reference is that face;
  // waypoint tracking needs none and has an empty one.
  const std::optional<GuidanceReference> reference =
      maps.edge_reference(GuidanceMode::kWallFollowing, x, Vec3::UnitY());
  ASSERT_TRUE(reference.has_value());
  EXPECT_EQ(*reference, to_reference(*wall));
  EXPECT_FALSE(maps.edge_reference(GuidanceMode::kWallFollowing, x, Vec3::UnitX()).has_value());
  const std::optional<GuidanceReference> none =
      maps.edge_reference(GuidanceMode::kWaypoint, x, Vec3::UnitX());
  ASSERT_TRUE(none.has_value());
  EXPECT_TRUE(none->values().empty());
}

TEST(Walls, RangeLimitsPerpendicularAndLateral) {
  const LatticeGeometry g = make_geometry(Vec3::Zero(), Vec3(2, 2, 3), {31, 25, 4});
  const OccupancyMap map = single_block(g);
  const AvailabilityMaps maps = AvailabilityMaps::compute(map, {}, AvailabilityParams{});
  const std::optional<Wall> at13 = maps.wall_for_edge(g.id({19, 11, 1}), Vec3::UnitY());
  ASSERT_TRUE(at13.has_value());
  EXPECT_DOUBLE_EQ(at13->distance, 13.0);
  EXPECT_FALSE(maps.wall_for_edge(g.id({20, 11, 1}), Vec3::UnitY()).has_value());  // d = 15
  EXPECT_FALSE(maps.wall_in_range(g.id({20, 11, 1})));
  // Lateral offset 14 m from the face centre at y = 24: followable along y.
  const std::optional<Wall> lateral = maps.wall_for_edge(g.id({15, 19, 1}), Vec3::UnitY());
  ASSERT_TRUE(lateral.has_value());
  EXPECT_EQ(lateral->normal, Vec3::UnitX());
  EXPECT_DOUBLE_EQ(lateral->distance, 5.0);
  EXPECT_TRUE(lateral->face_centre.isApprox(Vec3(25, 24, 3)));
  // A vertical edge may use any face; the +y face is nearer: d = 13, lateral 6 (range^2 205
  // against 221).
  const std::optional<Wall> vertical = maps.wall_for_edge(g.id({15, 19, 1}), Vec3::UnitZ());
  ASSERT_TRUE(vertical.has_value());
  EXPECT_EQ(vertical->normal, Vec3::UnitY());
  EXPECT_DOUBLE_EQ(vertical->distance, 13.0);
  EXPECT_TRUE(vertical->face_centre.isApprox(Vec3(24, 25, 3)));
  // Lateral 16 m and the +y face at d = 15: nothing.
  EXPECT_FALSE(maps.wall_for_edge(g.id({15, 20, 1}), Vec3::UnitZ()).has_value());
}

TEST(Walls, CornerTieGoesToTheNormalOrder) {
  const LatticeGeometry g = make_geometry(Vec3::Zero(), Vec3(2, 2, 3), {31, 25, 4});
  const OccupancyMap map = single_block(g);
  const AvailabilityMaps maps = AvailabilityMaps::compute(map, {}, AvailabilityParams{});
  const NodeId x = g.id({13, 13, 1});  // (26, 26): +x face (25, 24) and +y face (24, 25) alike
  const std::optional<Wall> vertical = maps.wall_for_edge(x, Vec3::UnitZ());
  ASSERT_TRUE(vertical.has_value());
  EXPECT_EQ(vertical->normal, Vec3::UnitX());
  EXPECT_TRUE(vertical->face_centre.isApprox(Vec3(25, 24, 3)));
  const std::optional<Wall> along_x = maps.wall_for_edge(x, Vec3::UnitX());
  ASSERT_TRUE(along_x.has_value());
  EXPECT_EQ(along_x->normal, Vec3::UnitY());
  EXPECT_TRUE(along_x->face_centre.isApprox(Vec3(24, 25, 3)));
  EXPECT_FALSE(maps.wall_for_edge(x, Vec3(1, 1, 0).normalized()).has_value());
}

TEST(Walls, EqualRangeTieGoesToTheSmallerDistance) {
  // Resolution 1: from X = (10, 10) the +x faces of (9, 14) and (6, 12) are both sqrt(16.25)
  // away, at d = 0.5 and d = 3.5.
  const LatticeGeometry g = make_geometry(Vec3::Zero(), Vec3(1, 1, 1), {20, 20, 1});
  OccupancyMap map(g);
  set(map, 9, 14, 0, Label::kBuilding);
  set(map, 6, 12, 0, Label::kBuilding);
  const AvailabilityMaps maps = AvailabilityMaps::compute(map, {}, AvailabilityParams{});
  const NodeId x = g.id({10, 10, 0});
  const std::optional<Wall> along_y = maps.wall_for_edge(x, Vec3::UnitY());
  ASSERT_TRUE(along_y.has_value());
  EXPECT_EQ(along_y->normal, Vec3::UnitX());
  EXPECT_DOUBLE_EQ(along_y->distance, 0.5);
  EXPECT_TRUE(along_y->face_centre.isApprox(Vec3(9.5, 14, 0)));
  // Along x only the y faces: -y face of (9, 14) at (9, 13.5), d = 3.5, range^2 13.25.
  const std::optional<Wall> along_x = maps.wall_for_edge(x, Vec3::UnitX());
  ASSERT_TRUE(along_x.has_value());
  EXPECT_EQ(along_x->normal, -Vec3::UnitY());
  EXPECT_DOUBLE_EQ(along_x->distance, 3.5);
  EXPECT_TRUE(along_x->face_centre.isApprox(Vec3(9, 13.5, 0)));
}

TEST(Walls, MirrorFacesGoToTheSmallerCoordinateAlongTheWall) {
  const LatticeGeometry g = make_geometry(Vec3::Zero(), Vec3(2, 2, 3), {31, 25, 1});
  OccupancyMap map(g);
  set(map, 12, 10, 0, Label::kBuilding);  // (24, 20)
  set(map, 12, 12, 0, Label::kBuilding);  // (24, 24)
  const AvailabilityMaps maps = AvailabilityMaps::compute(map, {}, AvailabilityParams{});
  const std::optional<Wall> wall = maps.wall_for_edge(g.id({15, 11, 0}), Vec3::UnitY());
  ASSERT_TRUE(wall.has_value());
  EXPECT_DOUBLE_EQ(wall->distance, 5.0);
  EXPECT_TRUE(wall->face_centre.isApprox(Vec3(25, 20, 0)));
}

TEST(Walls, OtherObstaclesGiveNoWallsAndHideFaces) {
  const LatticeGeometry g = make_geometry(Vec3::Zero(), Vec3(1, 1, 1), {12, 12, 1});
  OccupancyMap trees(g);
  apply_box(trees, {Vec3(4, 4, 0), Vec3(6, 6, 0), Label::kOther});
  const AvailabilityMaps none = AvailabilityMaps::compute(trees, {}, AvailabilityParams{});
  for (NodeId id = 0; id < g.node_count(); ++id) EXPECT_FALSE(none.wall_in_range(id));

  OccupancyMap map(g);
  set(map, 5, 5, 0, Label::kBuilding);
  const NodeId x = g.id({8, 5, 0});
  const std::optional<Wall> open =
      AvailabilityMaps::compute(map, {}, AvailabilityParams{}).wall_for_edge(x, Vec3::UnitY());
  ASSERT_TRUE(open.has_value());
  EXPECT_DOUBLE_EQ(open->distance, 2.5);
  set(map, 6, 5, 0, Label::kOther);  // covers the +x face: no wall left toward x
  EXPECT_FALSE(
      AvailabilityMaps::compute(map, {}, AvailabilityParams{}).wall_for_edge(x, Vec3::UnitY()));
  set(map, 6, 5, 0, Label::kBuilding);  // now the covering node's own face is the wall
  const std::optional<Wall> covered =
      AvailabilityMaps::compute(map, {}, AvailabilityParams{}).wall_for_edge(x, Vec3::UnitY());
  ASSERT_TRUE(covered.has_value());
  EXPECT_DOUBLE_EQ(covered->distance, 1.5);
}

TEST(Walls, EqualBruteForceOverAllFacesOnRandomMaps) {
  const LatticeGeometry g = make_geometry(Vec3(-3, 2, 0), Vec3(2, 1.5, 3), {24, 20, 3});
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  OccupancyMap map(g);
  for (NodeId id = 0; id < g.node_count(); ++id) {
    const double r = uni(rng);
    map.set_label(id, r < 0.08 ? Label::kBuilding : r < 0.11 ? Label::kOther : Label::kFree);
  }
  apply_box(map, {Vec3(5, 8, 0), Vec3(11, 14, 6), Label::kBuilding});
  AvailabilityParams params;
  params.wall_range = 6.0;
  const AvailabilityMaps maps = AvailabilityMaps::compute(map, {}, params);
  const std::vector<ReferenceFace> faces = all_faces(map);
  std::vector<Vec3> directions = {Vec3::UnitX(),
                                  Vec3::UnitY(),
                                  -Vec3::UnitY(),
                                  Vec3::UnitZ(),
                                  Vec3(1, 1, 1).normalized(),
                                  at_angle_to_x_wall(29.0),
                                  at_angle_to_x_wall(31.0),
                                  Vec3(0.3, -0.2, 0.9).normalized()};
  int found = 0;
  for (NodeId id = 0; id < g.node_count(); ++id) {
    if (map.occupied(id)) continue;
    for (const Vec3& u : directions) {
      const std::optional<Wall> expected = brute_force_wall(faces, g.position(id), u, params);
      const std::optional<Wall> got = maps.wall_for_edge(id, u);
      ASSERT_EQ(got.has_value(), expected.has_value()) << id;
      if (!expected) continue;
      ++found;
      ASSERT_EQ(got->normal, expected->normal) << id;
      ASSERT_NEAR(got->distance, expected->distance, 1e-12) << id;
      ASSERT_TRUE(got->face_centre.isApprox(expected->face_centre, 1e-12)) << id;
    }
  }
  EXPECT_GT(found, 1000);
}

// --- Whole maps -----------------------------------------------------------------------------

void expect_identical(const AvailabilityMaps& a, const AvailabilityMaps& b,
                      const OccupancyMap& map) {
  const LatticeGeometry& g = map.geometry();
  const std::vector<Vec3> directions = {Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ(),
                                        Vec3(0.6, 0.8, 0.0)};
  for (NodeId id = 0; id < g.node_count(); ++id) {
    ASSERT_EQ(a.navigation_mask(id), b.navigation_mask(id)) << id;
    const auto la = a.visible_landmarks(id);
    const auto lb = b.visible_landmarks(id);
    ASSERT_TRUE(std::equal(la.begin(), la.end(), lb.begin(), lb.end())) << id;
    for (const Vec3& u : directions) {
      const std::optional<Wall> wa = a.wall_for_edge(id, u);
      const std::optional<Wall> wb = b.wall_for_edge(id, u);
      ASSERT_EQ(wa.has_value(), wb.has_value());
      if (wa) {
        ASSERT_EQ(wa->distance, wb->distance);
        ASSERT_EQ(wa->face_centre, wb->face_centre);
      }
    }
  }
}

TEST(AvailabilityMaps, ResultDoesNotDependOnTheThreadCount) {
  const LatticeGeometry g = make_geometry(Vec3(-5, 3, 0), Vec3(2, 2, 3), {23, 19, 9});
  const OccupancyMap map = random_city(11, g);
  const std::vector<Vec3> landmarks = {Vec3(5, 15, 0), Vec3(20, 30, 3), Vec3(0, 20, 0)};
  const AvailabilityParams params;
  const AvailabilityMaps one = AvailabilityMaps::compute(map, landmarks, params, 1);
  const std::vector<double> sky = sky_view_angles(map, 1);
  for (int threads : {2, 3, 5, 64}) {
    expect_identical(one, AvailabilityMaps::compute(map, landmarks, params, threads), map);
    ASSERT_EQ(sky, sky_view_angles(map, threads));
  }
}

// The maps do not hold the sky view (issue 16): the GPS rule reads each row's angles while
// compute() has them. Its mask must be the field sky_view_angles() gives, above the threshold,
// at every free node, for any thread count.
TEST(AvailabilityMaps, GpsMaskIsTheSkyViewFieldAboveTheThreshold) {
  const LatticeGeometry g = make_geometry(Vec3(-5, 3, 0), Vec3(2, 2, 3), {23, 19, 9});
  const OccupancyMap map = random_city(12, g);
  AvailabilityParams params;
  params.gps_sky_view_deg = 70.0;
  const std::vector<double> sky = sky_view_angles(map);
  int gps = 0, denied = 0;
  for (int threads : {1, 3}) {
    const AvailabilityMaps maps = AvailabilityMaps::compute(map, {}, params, threads);
    for (NodeId id = 0; id < g.node_count(); ++id) {
      if (map.occupied(id)) continue;
      const bool expected = sky[id] > 70.0 * kPi / 180.0;
      ASSERT_EQ(maps.available(id, NavigationMode::kGps), expected) << id;
      (expected ? gps : denied) += 1;
    }
  }
  EXPECT_GT(gps, 100);
  EXPECT_GT(denied, 100);
}

TEST(AvailabilityMaps, MasksAndLayerShares) {
  const LatticeGeometry g = make_geometry(Vec3::Zero(), Vec3(2, 2, 3), {21, 21, 6});
  OccupancyMap map = flat_ground(g);
  apply_box(map, {Vec3(10, 10, 0), Vec3(14, 14, 9), Label::kBuilding});
  const AvailabilityMaps maps = AvailabilityMaps::compute(map, {}, AvailabilityParams{});
  const std::vector<double> sky = sky_view_angles(map);
  for (NodeId id = 0; id < g.node_count(); ++id) {
    if (map.occupied(id)) {
      EXPECT_EQ(maps.navigation_mask(id), 0);
    } else {
      EXPECT_TRUE(maps.available(id, NavigationMode::kIns));
      EXPECT_FALSE(maps.available(id, NavigationMode::kLandmark));
    }
  }
  EXPECT_EQ(maps.layer_share(0, NavigationMode::kIns, map), 0.0);  // no free node
  EXPECT_EQ(maps.layer_share(1, NavigationMode::kIns, map), 1.0);
  EXPECT_EQ(maps.layer_share(5, NavigationMode::kGps, map), 1.0);  // above the box
  for (int k = 1; k < 6; ++k) {
    int free_nodes = 0, gps = 0, wall = 0;
    for (int j = 0; j < 21; ++j) {
      for (int i = 0; i < 21; ++i) {
        const NodeId id = g.id({i, j, k});
        if (map.occupied(id)) continue;
        ++free_nodes;
        gps += sky[id] > kPi / 2 ? 1 : 0;
        // Any face within 15 m of X in its layer: the block's faces for k <= 3.
        const Vec3 p = g.position(id);
        const bool beside = k <= 3 && ((p.x() > 14 && p.x() < 29 && p.y() >= -5 && p.y() <= 29) ||
                                       (p.x() < 10 && p.x() > -5 && p.y() >= -5 && p.y() <= 29) ||
                                       (p.y() > 14 && p.y() < 29 && p.x() >= -5 && p.x() <= 29) ||
                                       (p.y() < 10 && p.y() > -5 && p.x() >= -5 && p.x() <= 29));
        wall += beside ? 1 : 0;
      }
    }
    EXPECT_DOUBLE_EQ(maps.layer_share(k, NavigationMode::kGps, map), double(gps) / free_nodes);
    EXPECT_DOUBLE_EQ(maps.layer_share_wall(k, map), double(wall) / free_nodes) << k;
  }
  EXPECT_GT(maps.layer_share_wall(1, map), 0.0);
  EXPECT_EQ(maps.layer_share_wall(4, map), 0.0);
}

TEST(AvailabilityMaps, BenchmarkSizedMapTimings) {
  const LatticeGeometry g = make_geometry(Vec3(-100, -50, 0), Vec3(2, 2, 3), {101, 101, 14});
  OccupancyMap map(g);
  apply_flat_terrain(map, 0.0);
  // 20 blocks of 10 x 10 columns (about 20 % of the columns), 9 to 36 m tall.
  int b = 0;
  for (int bj = 0; bj < 4; ++bj) {
    for (int bi = 0; bi < 5; ++bi, ++b) {
      const Vec3 lo(-96 + 40 * bi, -44 + 48 * bj, 0);
      apply_box(map, {lo, lo + Vec3(18, 18, 9 + 9 * (b % 4)), Label::kBuilding});
    }
  }
  const std::vector<Vec3> landmarks = {Vec3(0, 40, 0), Vec3(0, 60, 0), Vec3(-50, 0, 0),
                                       Vec3(50, 100, 0)};
  const AvailabilityParams params;
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  const AvailabilityMaps one = AvailabilityMaps::compute(map, landmarks, params, 1);
  const auto t1 = Clock::now();
  const AvailabilityMaps two = AvailabilityMaps::compute(map, landmarks, params, 2);
  const auto t2 = Clock::now();
  const double ms1 = std::chrono::duration<double, std::milli>(t1 - t0).count();
  const double ms2 = std::chrono::duration<double, std::milli>(t2 - t1).count();
  std::printf(
      "availability 101x101x14, 20 blocks, 4 landmarks: 1 thread %.1f ms, 2 threads %.1f ms\n", ms1,
      ms2);
  for (int k : {1, 3, 6, 13}) {
    std::printf("  layer %2d: gps %.3f of %.3f lm %.3f wall %.3f\n", k,
                one.layer_share(k, NavigationMode::kGps, map),
                one.layer_share(k, NavigationMode::kOpticalFlow, map),
                one.layer_share(k, NavigationMode::kLandmark, map), one.layer_share_wall(k, map));
  }
  expect_identical(one, two, map);
  EXPECT_LT(ms1, 20000.0);  // generous: the machine is shared; the point is the printed number
}

}  // namespace
}  // namespace corridor
