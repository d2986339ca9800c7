#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "corridor/availability/availability_maps.h"
#include "corridor/core/mode_descriptor.h"
#include "corridor/io/scenario.h"
#include "corridor/navigation/navigation_model.h"
#include "corridor/pipeline/planning_session.h"
#include "support/scenarios.h"

// VIO/INS (docs/model.md section 4, docs/extending.md): its measurement model against the
// formula, its drift against an independent integration, its availability rule against a brute
// count and hand-counted nodes, its scenario keys, and what it changes in the canyon.

namespace corridor {
namespace {

constexpr auto kVio = NavigationMode::kVio;

TEST(Vio, IsRegisteredAsAnExtension) {
  EXPECT_EQ(to_string(kVio), "vio");
  EXPECT_EQ(parse_navigation_mode("vio"), kVio);
  EXPECT_GE(int(kVio), kPaperNavigationModeCount);
  EXPECT_FALSE(ModeSet::paper().has(kVio));
  EXPECT_FALSE(parse_mode_set("TEST4")->has(kVio));
  EXPECT_TRUE(parse_mode_set("TEST5")->has(kVio));
  EXPECT_TRUE(parse_mode_set("nav=ins,gps,vio;guid=waypoint")->has(kVio));
}

// 1 % at 100 m: q = 0.01^2 * 100 = 0.01 m^2/m; at 5 m/s over 0.1 s, s^2 = 0.01 * 5 / 0.1 = 0.5.
TEST(Vio, MeasuresTheVelocityWithTheDriftVariance) {
  NavigationParams params;
  params.mode_parameters.set(kVio, 1, 2.0);  // vertical: 2 % -> q_z = 0.04
  const auto model = make_measurement_model(kVio, params);
  SubStep s;
  s.h = 0.1;
  s.velocity = Vec3(3.0, 4.0, 0.0);
  std::vector<ScalarMeasurement> out;
  model->append_measurements(s, out);
  ASSERT_EQ(out.size(), 3u);
  for (int k = 0; k < 3; ++k) {
    RowVec6 expected = RowVec6::Zero();
    expected(3 + k) = 1.0;
    EXPECT_EQ(out[std::size_t(k)].h, expected);
  }
  EXPECT_DOUBLE_EQ(out[0].variance, 0.5);
  EXPECT_DOUBLE_EQ(out[1].variance, 0.5);
  EXPECT_DOUBLE_EQ(out[2].variance, 2.0);
  // Hovering: the 0.5 m/s floor keeps R > 0.
  s.velocity = Vec3::Zero();
  out.clear();
  model->append_measurements(s, out);
  EXPECT_DOUBLE_EQ(out[0].variance, 0.01 * 0.5 / 0.1);
}

// With an INS too noisy to help (accel_std 1000), the fused position is the integral of the VIO
// readings, whose variance is q d: 1 % of 100 m at d = 100 m, 2 m at 400 m. With the benchmark's
// INS the filter does better than the VIO alone.
TEST(Vio, PositionDriftGrowsWithTheDistanceFlown) {
  for (const double accel_std : {1000.0, 1.0}) {
    NavigationParams params;
    params.accel_std = accel_std;
    const NavigationFilter<6> filter(params);
    NavMatrix<6> P = NavMatrix<6>::Zero();
    std::vector<ScalarMeasurement> scratch;
    SubStep s;
    s.h = 0.1;
    s.velocity = Vec3(5.0, 0.0, 0.0);
    double distance = 0.0;
    for (int i = 1; i <= 800; ++i) {  // 80 s at 5 m/s: 400 m
      s.index = i;
      filter.step(kVio, s, P, scratch);
      distance += 5.0 * s.h;
      if (i == 200 || i == 800) {
        const double bound = 0.01 * distance;  // q d
        if (accel_std > 10.0) {
          EXPECT_NEAR(P(0, 0), bound, 0.02 * bound) << distance;
          EXPECT_NEAR(P(1, 1), bound, 0.02 * bound) << distance;
        } else {
          EXPECT_LT(P(0, 0), bound) << distance;
          EXPECT_GT(P(0, 0), 0.3 * bound) << distance;
        }
      }
    }
    EXPECT_NEAR(std::sqrt(0.01 * 400.0), 2.0, 1e-12);
  }
}

// A 21 x 21 x 11 lattice at 2 m over flat ground, one building; texture range 10 m (5 nodes),
// 200 m^2 of surface at 4 m^2 a node: 50 surface nodes.
Scenario texture_scenario() {
  Scenario s = testing::empty_scenario({21, 21, 11}, Vec3(2, 2, 2));
  s.boxes.push_back({Vec3(28, 16, 0), Vec3(34, 24, 16), Label::kBuilding});
  s.modes = ModeSet::all();
  s.availability.mode_parameters.set(kVio, 0, 10.0);
  s.start = Vec3(4, 4, 4);
  s.goal = Vec3(10, 10, 4);
  return s;
}

bool brute_force_available(const OccupancyMap& map, const NodeIndex& n) {
  const LatticeGeometry& g = map.geometry();
  const auto surface = [&](const NodeIndex& m) {
    if (!map.occupied(m)) return false;
    const NodeIndex around[6] = {{m.i + 1, m.j, m.k}, {m.i - 1, m.j, m.k}, {m.i, m.j + 1, m.k},
                                 {m.i, m.j - 1, m.k}, {m.i, m.j, m.k + 1}, {m.i, m.j, m.k - 1}};
    return std::any_of(std::begin(around), std::end(around),
                       [&](const NodeIndex& a) { return g.contains(a) && !map.occupied(a); });
  };
  int count = 0;
  for (int k = n.k - 5; k <= n.k + 5; ++k) {
    for (int j = n.j - 5; j <= n.j + 5; ++j) {
      for (int i = n.i - 5; i <= n.i + 5; ++i) {
        if (g.contains(NodeIndex{i, j, k}) && surface(NodeIndex{i, j, k})) ++count;
      }
    }
  }
  return count >= 50;
}

TEST(Vio, AvailableWhereEnoughSurfaceIsInRange) {
  const PlanningSession session(texture_scenario());
  const OccupancyMap& map = session.map();
  const LatticeGeometry& g = map.geometry();
  const AvailabilityMaps& maps = session.availability();
  int available = 0, unavailable = 0;
  for (int k = 0; k < g.size.k; ++k) {
    for (int j = 0; j < g.size.j; ++j) {
      for (int i = 0; i < g.size.i; ++i) {
        const NodeIndex n{i, j, k};
        if (map.occupied(n)) continue;
        const bool got = maps.available(g.id(n), kVio);
        ASSERT_EQ(got, brute_force_available(map, n)) << i << ", " << j << ", " << k;
        (got ? available : unavailable) += 1;
      }
    }
  }
  EXPECT_GT(available, 100);
  EXPECT_GT(unavailable, 100);
  // By hand: at k = 5 in the open the ground layer in range is 11 x 11 = 121 nodes; at k = 6 it
  // is out of range (and the building is 9 nodes away); in a corner at k = 5 only 6 x 6 = 36.
  EXPECT_TRUE(maps.available(g.id({5, 5, 5}), kVio));
  EXPECT_FALSE(maps.available(g.id({5, 5, 6}), kVio));
  EXPECT_FALSE(maps.available(g.id({0, 0, 5}), kVio));
  // Next to the building's face (x = 28 m, i = 14) high up: the facade is in range.
  EXPECT_TRUE(maps.available(g.id({12, 10, 8}), kVio));
  // A vehicle without the camera: not computed, unavailable everywhere.
  Scenario without = texture_scenario();
  without.modes = ModeSet::paper();
  const PlanningSession paper(std::move(without));
  EXPECT_FALSE(paper.availability().available(g.id({5, 5, 5}), kVio));
}

TEST(Vio, ScenarioKeysAndTheirRanges) {
  const std::string base =
      "name: vio\n"
      "map: {origin: [0, 0, 0], resolution: [2, 2, 2], size: [10, 10, 5]}\n"
      "start: [2, 2, 4]\ngoal: [12, 12, 4]\n";
  const auto read = parse_scenario(base +
                                       "modes: {navigation: [ins, vio]}\n"
                                       "noise: {vio_drift_percent: 0.5, vio_drift_distance: 50}\n"
                                       "availability: {vio_texture_range: 20}\n",
                                   "vio.yaml");
  ASSERT_TRUE(read.ok()) << read.error().message;
  EXPECT_TRUE(read->modes.has(kVio));
  EXPECT_EQ(read->modes.name, "nav=ins,vio;guid=waypoint,wall_following");
  EXPECT_DOUBLE_EQ(read->navigation.mode_parameters.value(kVio, 0), 0.5);
  EXPECT_DOUBLE_EQ(read->navigation.mode_parameters.value(kVio, 1), 1.0);  // default
  EXPECT_DOUBLE_EQ(read->navigation.mode_parameters.value(kVio, 2), 50.0);
  EXPECT_DOUBLE_EQ(read->availability.mode_parameters.value(kVio, 0), 20.0);
  // No list: the paper's modes only.
  const auto plain = parse_scenario(base, "plain.yaml");
  ASSERT_TRUE(plain.ok());
  EXPECT_FALSE(plain->modes.has(kVio));
  const auto bad = parse_scenario(base + "noise: {vio_drift_percent: 0}\n", "bad.yaml");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("noise.vio_drift_percent"), std::string::npos)
      << bad.error().message;
  EXPECT_NE(bad.error().message.find("(0, 100]"), std::string::npos) << bad.error().message;
  const auto misplaced = parse_scenario(base + "noise: {vio_texture_range: 5}\n", "bad.yaml");
  EXPECT_FALSE(misplaced.ok());
}

// The canyon with a VIO camera on board (scenarios/canyon_vio.yaml): TEST4 follows a wall through
// the GPS-denied passage; TEST5 flies it on VIO, with a smaller corridor. The paper's sets plan
// exactly what they plan on canyon.yaml.
TEST(Vio, FliesTheCanyonWhereTest4FollowsAWall) {
  auto scenario = load_scenario(std::string(CORRIDOR_SOURCE_DIR) + "/scenarios/canyon_vio.yaml");
  ASSERT_TRUE(scenario.ok()) << scenario.error().message;
  ASSERT_TRUE(scenario->modes.has(kVio));
  const PlanningSession session(std::move(*scenario));
  PlannerOptions options;
  options.modes = *parse_mode_set("TEST5");
  const Plan with = session.plan(options);
  options.modes = *parse_mode_set("TEST4");
  const Plan without = session.plan(options);
  ASSERT_EQ(with.status, PlanStatus::kFound);
  ASSERT_EQ(without.status, PlanStatus::kFound);
  const auto vio_edges = std::count_if(with.raw.nodes.begin(), with.raw.nodes.end(),
                                       [](const PlanNode& n) { return n.navigation == kVio; });
  EXPECT_GT(vio_edges, 0);
  EXPECT_LT(with.raw.cost_m3, without.raw.cost_m3);
  for (const PlanNode& n : without.raw.nodes) EXPECT_NE(n.navigation, kVio);
  std::printf("canyon_vio: TEST4 %.0f m3 over %.0f m, TEST5 %.0f m3 over %.0f m, %d VIO edges\n",
              without.raw.cost_m3, without.raw.length_m, with.raw.cost_m3, with.raw.length_m,
              int(vio_edges));
}

}  // namespace
}  // namespace corridor
