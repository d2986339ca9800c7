// The GPS decision of the availability maps (issue 16): compute() walks each column only until
// the threshold is decided (sky_view_bounds), so its mask must equal the exact field of
// sky_view_angles() above the threshold at every free node, and the bounds must hold the exact
// angle, on maps built to stress the walk's bound on what it has not visited.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "corridor/availability/availability_maps.h"
#include "lattice_test_support.h"

namespace corridor {
namespace {

constexpr double kPi = std::numbers::pi;

void column(OccupancyMap& map, int i, int j, int top) {
  for (int k = 1; k <= std::min(top, map.geometry().size.k - 1); ++k)
    set(map, i, j, k, Label::kBuilding);
}

// Flat ground at layer 0; dense low blocks in one corner, sparse tall columns elsewhere (the
// tallest of the map among them, far from most nodes, so that the upper layers are shadowed only
// by them), overhangs (`other` runs with free nodes below), obstacles on the map's edges.
OccupancyMap stress_city(std::uint32_t seed, const LatticeGeometry& g) {
  OccupancyMap map(g);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  for (int j = 0; j < g.size.j; ++j) {
    for (int i = 0; i < g.size.i; ++i) {
      map.set_terrain_elevation(i, j, g.position(NodeIndex{i, j, 0}).z());
      set(map, i, j, 0, Label::kGround);
      const double r = uni(rng);
      const bool edge = i == 0 || j == 0 || i == g.size.i - 1 || j == g.size.j - 1;
      if (i < g.size.i / 3 && j < g.size.j / 3 && r < 0.55) {
        column(map, i, j, 1 + int(uni(rng) * 3));
      } else if (r < 0.012) {
        column(map, i, j, 4 + int(uni(rng) * double(g.size.k - 4)));
      } else if (r < 0.02) {
        const int k0 = 2 + int(uni(rng) * double(g.size.k - 3));
        set(map, i, j, k0, Label::kOther);  // an overhang: free below it
      } else if (edge && r < 0.1) {
        column(map, i, j, 1 + int(uni(rng) * double(g.size.k - 2)));
      }
    }
  }
  return map;
}

struct Tally {
  int available = 0, denied = 0, decided_early = 0, exact = 0;
};

// At every free node: the bounds hold the exact angle, and they (and the probe's value) decide
// the threshold as the exact angle does; the GPS mask of compute() is that decision.
Tally expect_decision_is_exact(const OccupancyMap& map, const std::vector<double>& exact,
                               double threshold_deg, const std::string& what) {
  const LatticeGeometry& g = map.geometry();
  const double t = threshold_deg * kPi / 180.0;  // the GPS rule's own expression
  const std::vector<SkyViewBounds> bounds = sky_view_bounds(map, t, 2);
  AvailabilityParams params;
  params.gps_sky_view_deg = threshold_deg;
  const AvailabilityMaps maps = AvailabilityMaps::compute(map, {}, params, 3);
  Tally tally;
  for (NodeId id = 0; id < g.node_count(); ++id) {
    if (map.occupied(id)) continue;
    const SkyViewBounds& b = bounds[id];
    const bool expected = exact[id] > t;
    EXPECT_LE(b.lower_rad, exact[id]) << what << " node " << id;
    EXPECT_GE(b.upper_rad, exact[id]) << what << " node " << id;
    EXPECT_TRUE(b.lower_rad > t || b.upper_rad <= t) << what << " node " << id;
    EXPECT_EQ(b.lower_rad > t, expected) << what << " node " << id << " exact " << exact[id];
    if (b.exact()) {
      EXPECT_EQ(b.lower_rad, exact[id]) << what << " node " << id;  // the same bits
      ++tally.exact;
    } else {
      ++tally.decided_early;
    }
    EXPECT_EQ(maps.available(id, NavigationMode::kGps), expected)
        << what << " node " << id << " exact " << exact[id];
    (expected ? tally.available : tally.denied) += 1;
    if (::testing::Test::HasFailure()) return tally;
  }
  return tally;
}

TEST(SkyViewDecision, EqualsTheExactFieldAboveTheThreshold) {
  const LatticeGeometry g = make_geometry(Vec3(3, -2, 0), Vec3(2, 3, 3), {64, 44, 10});
  for (const std::uint32_t seed : {21u, 22u}) {
    const OccupancyMap map = stress_city(seed, g);
    const std::vector<double> exact = sky_view_angles(map, 2);
    const std::vector<double> thresholds_deg =
        seed == 21u ? std::vector<double>{0.0, 45.0, 90.0, 120.0, 150.0, 175.0}
                    : std::vector<double>{45.0, 120.0, 175.0};
    for (const double threshold_deg : thresholds_deg) {
      const std::string what =
          "seed " + std::to_string(seed) + " threshold " + std::to_string(threshold_deg);
      const Tally tally = expect_decision_is_exact(map, exact, threshold_deg, what);
      ASSERT_FALSE(HasFailure()) << what;
      // The map exercises both sides and the early decisions (else nothing was tested).
      EXPECT_GT(tally.decided_early, 1000) << what;
      if (threshold_deg > 0.0) {
        EXPECT_GT(tally.denied, 50) << what;
      }
      if (threshold_deg < 175.0) {
        EXPECT_GT(tally.available, 1000) << what;
      }
    }
  }
}

// A canyon of width W between walls rising H over the node has the sky view 2 atan(W / 2H):
// at W = 2H it is 90 deg up to rounding, so a 90 deg threshold cannot be decided by bounds and
// the walk must finish there with the exact angle, whichever side its rounding falls on.
TEST(SkyViewDecision, ThresholdOnTheAngleItselfTakesTheExactAngle) {
  const LatticeGeometry g = make_geometry(Vec3::Zero(), Vec3(1, 1, 1), {31, 9, 8});
  OccupancyMap map(g);
  for (int j = 0; j < g.size.j; ++j) {
    for (int i = 0; i < g.size.i; ++i) {
      set(map, i, j, 0, Label::kGround);
      if (i == 5 || i == 9) column(map, i, j, 7);  // walls 4 m apart, 7 m tall over the ground
    }
  }
  const double t = 90.0 * kPi / 180.0;
  const std::vector<double> exact = sky_view_angles(map);
  const std::vector<SkyViewBounds> bounds = sky_view_bounds(map, t);
  // Node (7, 4, 5): 2 m from each wall, the walls' tops 2 m above it (k = 7 vs 5).
  const NodeId id = g.id({7, 4, 5});
  ASSERT_NEAR(exact[id], kPi / 2, 1e-12);
  EXPECT_TRUE(bounds[id].exact());
  EXPECT_EQ(bounds[id].lower_rad, exact[id]);
  const Tally tally = expect_decision_is_exact(map, exact, 90.0, "canyon");
  EXPECT_GT(tally.decided_early, 100);
}

// An occupied node straight above is 90 deg in every bearing: no sky at any threshold, 0 too;
// an open field is 180 deg: available at every threshold below it.
TEST(SkyViewDecision, OverhangAndOpenFieldAtTheExtremeThresholds) {
  const LatticeGeometry g = make_geometry(Vec3::Zero(), Vec3(2, 2, 3), {20, 20, 6});
  OccupancyMap map(g);
  for (int j = 0; j < g.size.j; ++j) {
    for (int i = 0; i < g.size.i; ++i) set(map, i, j, 0, Label::kGround);
  }
  set(map, 10, 10, 4, Label::kOther);
  for (const double threshold_deg : {0.0, 90.0, 179.0, 180.0}) {
    const double t = threshold_deg * kPi / 180.0;
    const std::vector<SkyViewBounds> bounds = sky_view_bounds(map, t);
    const SkyViewBounds under = bounds[g.id({10, 10, 2})];
    EXPECT_EQ(under.upper_rad, 0.0);
    EXPECT_FALSE(under.lower_rad > t);
    const SkyViewBounds open = bounds[g.id({0, 19, 5})];      // above the overhang's layer
    EXPECT_EQ(open.lower_rad > t, kPi > t) << threshold_deg;  // 180 deg: pi up to rounding
    expect_decision_is_exact(map, sky_view_angles(map), threshold_deg,
                             "overhang " + std::to_string(threshold_deg));
  }
}

}  // namespace
}  // namespace corridor
