// The replan with a deadline (issue 18, docs/replanning.md "A replan with a deadline"): with an
// expansion budget the anytime passes return a plan whose raw cost is within the factor they
// report of the exact replan's (computed here), a budget too small returns the fallback descent
// or the prepared path with a clear status, and the same input gives the same bytes.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <memory>

#include "corridor/io/plan_io.h"
#include "corridor/io/scenario.h"
#include "corridor/pipeline/replan.h"

namespace corridor {
namespace {

struct Flown {
  std::unique_ptr<PlanningSession> session;
  Plan plan;
};

const Flown& flown(const std::string& name) {
  static std::map<std::string, Flown> cache;
  Flown& f = cache[name];
  if (!f.session) {
    f.session = std::make_unique<PlanningSession>(
        *load_scenario(std::string(CORRIDOR_SOURCE_DIR) + "/scenarios/" + name + ".yaml"));
    PlannerOptions options;
    options.modes = *parse_mode_set("TEST4");
    f.plan = f.session->plan(options);
  }
  return f;
}

ReplanRequest gps_lost_at(std::size_t k, const std::string& events = "gps-lost") {
  ReplanRequest request;
  request.at_node = k;
  request.observations = *parse_observations(events);
  return request;
}

ReplanResult replan(const Flown& f, const ReplanRequest& request) {
  Result<ReplanResult> r = ReplanSession(*f.session).replan(f.plan, request);
  EXPECT_TRUE(r) << r.error().message;
  return r ? std::move(*r) : ReplanResult{};
}

// The passes with an expansion budget: each plan returned costs at most its factor times the
// exact replan's (raw paths: the searches' costs), and the factor never claims less than 1.
void expect_within_factor(const std::string& scenario, std::size_t k) {
  const Flown& f = flown(scenario);
  ASSERT_EQ(f.plan.status, PlanStatus::kFound);
  const ReplanResult exact = replan(f, gps_lost_at(k));
  ASSERT_EQ(exact.plan.status, PlanStatus::kFound) << exact.plan.message;
  const double c_exact = exact.plan.raw.cost_m3;
  const std::uint64_t exact_expanded = exact.plan.stats.expanded;

  // Budgets from a tenth of the exact search to three times it: every pass schedule point.
  bool saw_bounded = false, saw_exact = false;
  for (const double share : {0.1, 0.3, 0.6, 1.0, 3.0}) {
    ReplanRequest request = gps_lost_at(k);
    request.deadline = ReplanDeadline{};
    request.deadline->expansions =
        std::max<std::uint64_t>(1, std::uint64_t(share * double(exact_expanded)));
    const ReplanResult r = replan(f, request);
    ASSERT_TRUE(r.plan.replan && r.plan.replan->deadline);
    const DeadlineSummary& d = *r.plan.replan->deadline;
    SCOPED_TRACE(scenario + " budget " + std::to_string(request.deadline->expansions) + ": " +
                 d.outcome + ", " + r.plan.message);
    EXPECT_LE(d.expanded, request.deadline->expansions);
    EXPECT_EQ(d.passes, r.passes.size());
    if (r.plan.status != PlanStatus::kFound) {
      EXPECT_EQ(r.plan.status, PlanStatus::kBudgetExceeded);
      EXPECT_TRUE(d.outcome == "descent" || d.outcome == "none");
      EXPECT_FALSE(d.factor);
      continue;
    }
    ASSERT_TRUE(d.factor);
    EXPECT_EQ(r.plan.stats.suboptimality, *d.factor);
    EXPECT_GE(*d.factor, 1.0);
    EXPECT_LE(r.plan.raw.cost_m3, *d.factor * c_exact * (1.0 + 1e-9));
    // No pass may do worse than the exact replan by more than its weight, and the proof of
    // optimality (the exact pass ran out) gives exactly the exact replan's cost.
    if (*d.factor == 1.0) {
      saw_exact = true;
      EXPECT_NEAR(r.plan.raw.cost_m3, c_exact, 1e-9 * c_exact);
    } else {
      saw_bounded = true;
      EXPECT_LE(*d.factor, request.deadline->weights.front());
    }
    // The plan starts at K with the belief there and reads back with its deadline block.
    EXPECT_EQ(r.plan.smoothed.nodes.front().index, f.plan.smoothed.nodes[k].index);
    const std::string json = plan_to_json(r.plan);
    Result<Plan> back = parse_plan(json, "deadline.json");
    ASSERT_TRUE(back) << back.error().message;
    ASSERT_TRUE(back->replan && back->replan->deadline);
    EXPECT_EQ(back->replan->deadline->outcome, d.outcome);
    EXPECT_EQ(back->replan->deadline->factor, d.factor);
    EXPECT_EQ(back->replan->deadline->expanded, d.expanded);
  }
  EXPECT_TRUE(saw_exact) << "three times the exact search's expansions must prove factor 1";
  EXPECT_TRUE(saw_bounded) << "some budget should stop before the exact pass ends";
}

TEST(ReplanDeadline, PlanWithinItsFactorOfTheExactReplanOnTheCanyon) {
  const Flown& f = flown("canyon");
  expect_within_factor("canyon", f.plan.smoothed.nodes.size() / 3);
}

TEST(ReplanDeadline, PlanWithinItsFactorOfTheExactReplanOnTheWall) {
  // Near the goal: the exact GPS-lost replan from a third of the way takes seconds (the
  // benchmark's row), from the last legs a few hundred expansions.
  const Flown& f = flown("wall");
  expect_within_factor("wall", f.plan.smoothed.nodes.size() - 3);
}

TEST(ReplanDeadline, TooSmallBudgetReturnsTheDescentOrSaysSo) {
  const Flown& f = flown("canyon");
  const std::size_t n = f.plan.smoothed.nodes.size();
  for (const std::size_t k : {std::size_t(1), n / 3, n - 2}) {
    for (const std::uint64_t budget : {std::uint64_t(1), std::uint64_t(3)}) {
      ReplanRequest request = gps_lost_at(k, "gps-lost,mode-failed:optical_flow");
      request.deadline = ReplanDeadline{};
      request.deadline->expansions = budget;
      const ReplanResult r = replan(f, request);
      ASSERT_TRUE(r.plan.replan && r.plan.replan->deadline);
      const DeadlineSummary& d = *r.plan.replan->deadline;
      SCOPED_TRACE("k = " + std::to_string(k) + ": " + r.plan.message);
      if (d.outcome == "plan" || d.outcome == "no_path") continue;  // answered within 3
      EXPECT_EQ(r.plan.status, PlanStatus::kBudgetExceeded);
      EXPECT_EQ(r.plan.reason, PlanReason::kExpansionLimit);
      EXPECT_NE(r.plan.message.find("within the deadline"), std::string::npos);
      if (d.outcome == "none") {
        EXPECT_TRUE(r.plan.smoothed.empty());
        continue;
      }
      ASSERT_EQ(d.outcome, "descent");
      // Straight down K's column, INS-only waypoints, every edge re-evaluated clear from K's
      // belief, times continuing the mission clock.
      const PlanPath& down = r.plan.smoothed;
      ASSERT_GE(down.nodes.size(), 2u);
      const NodeIndex top = f.plan.smoothed.nodes[k].index;
      EXPECT_EQ(down.nodes.front().index, top);
      EXPECT_NEAR(down.nodes.front().t_s, f.plan.smoothed.nodes[k].t_s, 1e-9);
      for (std::size_t i = 1; i < down.nodes.size(); ++i) {
        EXPECT_EQ(down.nodes[i].index.i, top.i);
        EXPECT_EQ(down.nodes[i].index.j, top.j);
        EXPECT_EQ(down.nodes[i].index.k, top.k - int(i));
        EXPECT_EQ(down.nodes[i].navigation, NavigationMode::kIns);
        EXPECT_EQ(down.nodes[i].guidance, GuidanceMode::kWaypoint);
      }
      const Result<StartState> belief = ReplanSession(*f.session).belief_at(f.plan, k);
      ASSERT_TRUE(belief);
      AvailabilityMaps maps = f.session->availability();
      for (const Observation& o : request.observations) {
        apply_observation(o, f.session->scenario(), f.plan.smoothed.nodes[k].position, maps);
      }
      const PlanningContext& base = f.session->context();
      const PlanningContext at{base.scenario, base.map,        maps,    base.safety,
                               base.cost,     base.cost_to_go, &*belief};
      const PathEvaluation again = evaluate_path(at, steps_of(down), ExecutionModelKind::kJoint);
      EXPECT_TRUE(again.valid) << again.problem;
    }
  }
}

TEST(ReplanDeadline, PreparedPathIsTheFallbackWhenItStillFlies) {
  // A replan prepared for GPS lost, handed in when the vehicle also lost a landmark its path does
  // not need: not the same request (so not returned as is), but its path still flies, so a budget
  // of one expansion returns it, with the factor its cost over h at K proves.
  const Flown& f = flown("canyon");
  const std::size_t k = f.plan.smoothed.nodes.size() / 3;
  const ReplanResult ahead = replan(f, gps_lost_at(k));
  ASSERT_EQ(ahead.plan.status, PlanStatus::kFound);
  const std::size_t landmarks = f.session->scenario().landmarks.size();
  bool tried = false;
  for (std::size_t id = 0; id < landmarks && !tried; ++id) {
    ReplanRequest request = gps_lost_at(k, "gps-lost,landmark-missing:" + std::to_string(id));
    request.prepared = &ahead.plan;
    request.deadline = ReplanDeadline{};
    request.deadline->expansions = 1;
    const ReplanResult r = replan(f, request);
    const DeadlineSummary& d = *r.plan.replan->deadline;
    if (d.outcome != "prepared") continue;  // its path used that landmark
    tried = true;
    EXPECT_FALSE(r.prepared);  // not the same observations: checked, not returned whole
    EXPECT_EQ(r.plan.status, PlanStatus::kFound);
    ASSERT_TRUE(d.factor);
    EXPECT_GE(*d.factor, 1.0);
    EXPECT_EQ(r.plan.smoothed.nodes.size(), ahead.plan.smoothed.nodes.size());
    EXPECT_NEAR(r.plan.smoothed.cost_m3, ahead.plan.smoothed.cost_m3,
                1e-9 * ahead.plan.smoothed.cost_m3);
    EXPECT_NEAR(r.plan.smoothed.nodes.back().t_s, ahead.plan.smoothed.nodes.back().t_s, 1e-9);
    // The factor is the cost over the heuristic at K: the exact replan's cost is above h(K), so
    // the prepared plan's own exactness (it is the exact GPS-lost replan) must fit under it.
    EXPECT_LE(ahead.plan.raw.cost_m3, *d.factor * ahead.plan.raw.cost_m3 + 1e-9);
  }
  EXPECT_TRUE(tried || landmarks == 0) << "every landmark is on the prepared path";
}

TEST(ReplanDeadline, SameInputSameBytesWithAnExpansionBudget) {
  const Flown& f = flown("canyon");
  const std::size_t k = f.plan.smoothed.nodes.size() / 3;
  ReplanRequest request = gps_lost_at(k);
  request.deadline = ReplanDeadline{};
  request.deadline->expansions = 400;
  const std::string first = plan_to_json(replan(f, request).plan);
  const std::string second = plan_to_json(replan(f, request).plan);
  EXPECT_EQ(first, second);
  // A new session (nothing shared) gives the same bytes too.
  const PlanningSession fresh(f.session->scenario());
  Result<ReplanResult> again = ReplanSession(fresh).replan(f.plan, request);
  ASSERT_TRUE(again);
  EXPECT_EQ(plan_to_json(again->plan), first);
}

TEST(ReplanDeadline, WithoutADeadlineNothingChanges) {
  // No deadline: no deadline block, the search of ReplanRequest::search as before.
  const Flown& f = flown("canyon");
  const ReplanResult r = replan(f, gps_lost_at(f.plan.smoothed.nodes.size() / 3));
  ASSERT_TRUE(r.plan.replan);
  EXPECT_FALSE(r.plan.replan->deadline);
  EXPECT_TRUE(r.passes.empty());
  EXPECT_EQ(plan_to_json(r.plan).find("\"deadline\""), std::string::npos);
}

}  // namespace
}  // namespace corridor
