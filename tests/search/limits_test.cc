// Budgets on a mid-size city (issue 16): --time-limit and --memory-limit end the search cleanly
// on a map far larger than the suite's, with status budget_exceeded, a message naming the
// limit, and a partial raw path from the start towards the goal that is a chain of lattice
// moves. The city is the block grid of scripts/synthetic_city.py (50 m blocks on an 80 m
// pitch) at 2 x 2 x 3 m, 181 x 181 x 14 = 458 654 nodes, crossed corner to corner.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <sstream>
#include <string>

#include "corridor/io/scenario.h"
#include "corridor/pipeline/planning_session.h"
#include "support/session_options.h"

namespace corridor {
namespace {

using testing::session_options;

std::string block_city_yaml() {
  std::ostringstream y;
  y << "name: limits-city\n"
       "map:\n  origin: [-20, -20, 0]\n  resolution: [2, 2, 3]\n  size: [181, 181, 14]\n"
       "terrain: {elevation: 0}\nobstacles:\n";
  const int heights[] = {18, 36, 24, 39, 21, 30, 27, 33, 18};
  int b = 0;
  for (int y0 = 10; y0 + 50 <= 330; y0 += 80) {
    for (int x0 = 10; x0 + 50 <= 330; x0 += 80) {
      y << "  - {box: {min: [" << x0 << ", " << y0 << ", 0], max: [" << x0 + 50 << ", " << y0 + 50
        << ", " << heights[b++ % 9] << "]}, label: building}\n";
    }
  }
  y << "start: [0, 0, 12]\ngoal: [310, 310, 12]\n";
  return y.str();
}

const PlanningSession& session() {
  static const PlanningSession s = [] {
    Result<Scenario> scenario = parse_scenario(block_city_yaml(), "limits-city");
    if (!scenario.ok()) {
      ADD_FAILURE() << scenario.error().message;
      std::abort();
    }
    return PlanningSession(std::move(*scenario), session_options(2));
  }();
  return s;
}

PlannerOptions test4() {
  PlannerOptions o;
  o.modes = *parse_mode_set("TEST4");
  o.smooth = false;
  return o;
}

// The partial path starts at the start and every step is one of the 26 lattice moves.
void expect_partial_chain(const Plan& plan) {
  ASSERT_FALSE(plan.raw.nodes.empty()) << plan.message;
  const LatticeGeometry& g = session().map().geometry();
  const NodeIndex start = *g.nearest(session().scenario().start);
  EXPECT_EQ(plan.raw.nodes.front().index.i, start.i);
  EXPECT_EQ(plan.raw.nodes.front().index.j, start.j);
  EXPECT_EQ(plan.raw.nodes.front().index.k, start.k);
  for (std::size_t n = 1; n < plan.raw.nodes.size(); ++n) {
    const NodeIndex a = plan.raw.nodes[n - 1].index, b = plan.raw.nodes[n].index;
    const int di = std::abs(a.i - b.i), dj = std::abs(a.j - b.j), dk = std::abs(a.k - b.k);
    EXPECT_TRUE(di <= 1 && dj <= 1 && dk <= 1 && di + dj + dk > 0) << "step " << n;
  }
  EXPECT_GT(plan.stats.expanded, 0u);
}

TEST(SearchLimits, TimeLimitEndsWithAPartialPathOnAMidSizeCity) {
  PlannerOptions o = test4();
  o.time_limit_s = 0.5;
  const auto t0 = std::chrono::steady_clock::now();
  const Plan plan = session().plan(o);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_EQ(plan.status, PlanStatus::kBudgetExceeded) << plan.message;
  EXPECT_NE(plan.message.find("time limit of 0.500 s reached"), std::string::npos) << plan.message;
  expect_partial_chain(plan);
  // The search stops at its next check (every 64 expansions), not long after the limit; the
  // bound is loose for the sanitizer build's slowdown.
  EXPECT_GE(plan.stats.time_ms, 500.0);
  EXPECT_LT(seconds, 60.0);
}

TEST(SearchLimits, MemoryLimitEndsWithAPartialPathOnAMidSizeCity) {
  PlannerOptions o = test4();
  o.memory_limit_bytes = std::uint64_t(24) << 20;
  const Plan plan = session().plan(o);
  ASSERT_EQ(plan.status, PlanStatus::kBudgetExceeded) << plan.message;
  EXPECT_NE(plan.message.find("memory limit of 24 MiB reached"), std::string::npos) << plan.message;
  expect_partial_chain(plan);
  // Checked every 64 expansions: the search stops within a few pages of the limit.
  EXPECT_GT(plan.stats.peak_bytes, o.memory_limit_bytes);
  EXPECT_LT(plan.stats.peak_bytes, o.memory_limit_bytes + (std::uint64_t(8) << 20));
}

}  // namespace
}  // namespace corridor
