// The multi-label (Pareto) search of issue 17 (docs/model.md section 8a): the mode sets nest
// (TEST1 >= TEST2 and TEST3 >= TEST4 in raw-path cost) on every suite scenario and on seeded
// random maps, the Pareto search never costs more than the single-label search with the same
// modes, smoothing never raises its cost, and the plan file states the search only when it is
// the Pareto one.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "../support/scenarios.h"
#include "corridor/io/plan_io.h"
#include "corridor/io/scenario.h"
#include "corridor/pipeline/planning_session.h"

namespace corridor {
namespace {

std::string scenario_file(const std::string& name) {
  return std::string(CORRIDOR_SOURCE_DIR) + "/scenarios/" + name + ".yaml";
}

PlannerOptions options_for(const char* modes, SearchKind search, bool smooth = false) {
  PlannerOptions o;
  o.modes = *parse_mode_set(modes);
  o.smooth = smooth;
  o.search = search;
  return o;
}

// Relative slack for re-evaluation rounding: the costs are sums of the same edge costs.
constexpr double kRounding = 1e-9;

struct Costs {
  double test[5] = {0, 0, 0, 0, 0};  // raw cost per mode set, index 1..4
};

// The Pareto costs of the four mode sets nest; the Pareto search is not above the single-label
// search for the largest and the smallest set.
void expect_nesting(const PlanningSession& session, const std::string& where,
                    std::uint32_t cap = PlannerOptions{}.pareto_max_labels) {
  Costs pareto;
  for (int t = 1; t <= 4; ++t) {
    const std::string modes = "TEST" + std::to_string(t);
    PlannerOptions options = options_for(modes.c_str(), SearchKind::kPareto);
    options.pareto_max_labels = cap;
    const Plan p = session.plan(options);
    // Every mode set has a path on these maps (TEST1 included): the nesting is not vacuous.
    ASSERT_EQ(p.status, PlanStatus::kFound) << where << " " << modes << ": " << p.message;
    pareto.test[t] = p.raw.cost_m3;
    EXPECT_EQ(p.stats.search, "pareto");
    EXPECT_GE(p.stats.max_labels_per_state, 1u);
    if (cap > 0) {
      EXPECT_LE(p.stats.max_labels_per_state, cap);
    }
    if (t == 1 || t == 4) {
      const Plan s = session.plan(options_for(modes.c_str(), SearchKind::kSingle));
      ASSERT_EQ(s.status, PlanStatus::kFound) << where << " " << modes << ": " << s.message;
      EXPECT_LE(p.raw.cost_m3, s.raw.cost_m3 * (1 + kRounding)) << where << " " << modes;
      ::testing::Test::RecordProperty(where + "_" + modes,
                                      std::to_string(s.raw.cost_m3) + " single, " +
                                          std::to_string(p.raw.cost_m3) + " pareto, " +
                                          std::to_string(p.stats.max_labels_per_state) +
                                          " labels per state at most");
    }
  }
  EXPECT_LE(pareto.test[2], pareto.test[1] * (1 + kRounding)) << where;
  EXPECT_LE(pareto.test[3], pareto.test[1] * (1 + kRounding)) << where;
  EXPECT_LE(pareto.test[4], pareto.test[2] * (1 + kRounding)) << where;
  EXPECT_LE(pareto.test[4], pareto.test[3] * (1 + kRounding)) << where;
}

class ParetoSuite : public ::testing::TestWithParam<std::string> {};

// Four Pareto and two single-label plans per scenario: 18 to 51 s at K = 3 in Release at a load
// of about 10 (K = 2 fails on canyon: TEST2 29 337 m^3 above TEST1's 29 151, docs/risk.md). In
// the Release run only (tests/sanitize-exclude.txt); the random maps below run sanitized.
TEST_P(ParetoSuite, ModeSetsNest) {
  auto scenario = load_scenario(scenario_file(GetParam()));
  ASSERT_TRUE(scenario.ok()) << scenario.error().message;
  const PlanningSession session(std::move(*scenario));
  expect_nesting(session, GetParam());
}

INSTANTIATE_TEST_SUITE_P(Suite, ParetoSuite, ::testing::Values("wall", "gap", "canyon", "field"));

// Random city blocks (buildings: walls to follow, GPS shadows) between a start and a goal.
Scenario random_blocks(unsigned seed) {
  Scenario s = testing::empty_scenario({16, 21, 7}, Vec3(4, 4, 4));
  s.name = "random-" + std::to_string(seed);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> x(8.0, 52.0), y(16.0, 64.0), w(6.0, 14.0), h(9.0, 17.0);
  for (int b = 0; b < 4; ++b) {
    const double cx = x(rng), cy = y(rng), hx = 0.5 * w(rng), hy = 0.5 * w(rng);
    s.boxes.push_back(
        {Vec3(cx - hx, cy - hy, 0.0), Vec3(cx + hx, cy + hy, h(rng)), Label::kBuilding});
  }
  s.start = Vec3(32, 4, 12);
  s.goal = Vec3(32, 76, 12);
  return s;
}

class ParetoRandom : public ::testing::TestWithParam<unsigned> {};

TEST_P(ParetoRandom, ModeSetsNestOnSeededRandomMaps) {
  const PlanningSession session(random_blocks(GetParam()));
  expect_nesting(session, "random-" + std::to_string(GetParam()));
}

INSTANTIATE_TEST_SUITE_P(Seeds, ParetoRandom, ::testing::Range(1u, 7u));

// The cap K = 1 is the single-label search: the same path, expansions and propagations. With the
// default cap the single-label search runs inside the Pareto search (its labels are never
// refused), so the Pareto plan never costs more, and here it costs less.
TEST(Pareto, CapOneIsTheSingleLabelSearchAndTheDefaultNeverCostsMore) {
  const PlanningSession session(random_blocks(3));
  const Plan single = session.plan(options_for("TEST4", SearchKind::kSingle));
  PlannerOptions one = options_for("TEST4", SearchKind::kPareto);
  one.pareto_max_labels = 1;
  const Plan capped = session.plan(one);
  ASSERT_EQ(single.status, PlanStatus::kFound) << single.message;
  ASSERT_EQ(capped.status, PlanStatus::kFound) << capped.message;
  ASSERT_EQ(capped.raw.nodes.size(), single.raw.nodes.size());
  for (std::size_t i = 0; i < single.raw.nodes.size(); ++i) {
    EXPECT_TRUE(capped.raw.nodes[i].position == single.raw.nodes[i].position) << i;
    EXPECT_EQ(capped.raw.nodes[i].navigation, single.raw.nodes[i].navigation) << i;
    EXPECT_EQ(capped.raw.nodes[i].guidance, single.raw.nodes[i].guidance) << i;
  }
  EXPECT_EQ(capped.raw.cost_m3, single.raw.cost_m3);
  EXPECT_EQ(capped.stats.expanded, single.stats.expanded);
  EXPECT_EQ(capped.stats.edges_evaluated, single.stats.edges_evaluated);
  EXPECT_EQ(capped.stats.max_labels_per_state, 1u);
  const Plan pareto = session.plan(options_for("TEST4", SearchKind::kPareto));
  ASSERT_EQ(pareto.status, PlanStatus::kFound) << pareto.message;
  EXPECT_LT(pareto.raw.cost_m3, single.raw.cost_m3);
  EXPECT_GT(pareto.stats.expanded, single.stats.expanded);
}

TEST(Pareto, SmoothingNeverRaisesTheCostAndTheFileStatesTheSearch) {
  const PlanningSession session(random_blocks(2));
  const Plan p = session.plan(options_for("TEST4", SearchKind::kPareto, /*smooth=*/true));
  ASSERT_EQ(p.status, PlanStatus::kFound) << p.message;
  EXPECT_LE(p.smoothed.cost_m3, p.raw.cost_m3);
  const std::string text = plan_to_json(p);
  EXPECT_NE(text.find("\"search\": \"pareto\""), std::string::npos);
  const auto read = parse_plan(text, "pareto.json");
  ASSERT_TRUE(read.ok()) << read.error().message;
  EXPECT_EQ(read->stats.search, "pareto");
  EXPECT_EQ(read->stats.max_labels_per_state, p.stats.max_labels_per_state);
  const Plan s = session.plan(options_for("TEST4", SearchKind::kSingle, /*smooth=*/true));
  EXPECT_EQ(plan_to_json(s).find("\"search\""), std::string::npos);
}

// Epsilon-dominance keeps no more labels than the exact search and stays within its bound.
TEST(Pareto, EpsilonDominanceBoundsTheLabels) {
  const PlanningSession session(random_blocks(5));
  const Plan exact = session.plan(options_for("TEST4", SearchKind::kPareto));
  PlannerOptions loose = options_for("TEST4", SearchKind::kPareto);
  loose.pareto_epsilon = 0.01;
  const Plan approx = session.plan(loose);
  ASSERT_EQ(exact.status, PlanStatus::kFound);
  ASSERT_EQ(approx.status, PlanStatus::kFound);
  EXPECT_LE(approx.stats.labels, exact.stats.labels);
  EXPECT_GE(approx.raw.cost_m3, exact.raw.cost_m3 * (1 - kRounding));
  const double k = double(approx.raw.nodes.size());
  EXPECT_LE(approx.raw.cost_m3, std::pow(1.01, k) * exact.raw.cost_m3);
}

}  // namespace
}  // namespace corridor
