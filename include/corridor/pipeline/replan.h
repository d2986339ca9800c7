// Replanning in flight (issue 18, docs/replanning.md): from a plan being flown, a node K of its
// smoothed path, the belief there and what the vehicle observed (pipeline/observation.h), plan
// again from K to the goal with the availability maps updated.
//
// A `ReplanSession` keeps what the first plan's session computed and a replan cannot change:
// the labelled map, the distance field of the safety test, the cost objective and the goal's
// cost-to-go table (observations only remove availability, never free space or add
// obstacles, so the table, computed with the safety ellipsoid alone and no modes, stays an
// admissible and consistent heuristic). Per replan it copies the availability maps, applies the
// observations and then:
//  1. repairs: when the rest of the plan (K to the goal, same nodes, same modes) still flies
//     under the updated maps from the belief at K, it is kept (re-evaluated: the numbers are the
//     original plan's from K on) and no search runs: the search tree of the first plan is reused
//     wholesale where the change does not touch it;
//  2. otherwise, given a replan prepared ahead for the same K and observations
//     (ReplanRequest::prepared) that re-evaluates from the belief at K to its own numbers,
//     returns it: the search moved ahead of the event, for the anticipated events (GPS lost);
//  3. otherwise searches from K with the belief at K (search/start_state.h) and smooths, like
//     `PlanningSession::plan`.
// The new plan's first smoothed node is node K with that belief; its times continue the mission
// clock from K's; its `replan` block (search/plan.h, docs/formats.md) records K, the
// observations and the cross-covariance C, so that it re-evaluates exactly.
//
// Thread safety: `replan` is const and may run concurrently.
#pragma once

#include <optional>
#include <vector>

#include "corridor/pipeline/observation.h"
#include "corridor/pipeline/planning_session.h"
#include "corridor/search/start_state.h"

namespace corridor {

// A replan that must answer within a budget (docs/replanning.md, "A replan with a deadline"):
// an anytime search from K. Weighted A* passes run with decreasing weights while the budget
// lasts, each pruned by the best plan so far (PlannerOptions::cost_bound: a later pass only
// looks for a cheaper one); the best plan found is returned with the factor it proves over the
// exact replan's cost: the weight of the pass that found it, or its cost over a lower bound on
// the exact cost (h at K, or the key the exact pass reached), whichever is smaller. A weighted
// pass that ends without a path skips to the exact pass (only it proves no_path). Without a plan
// to the goal the answer is the fallback: the prepared replan's path when it still flies from
// this belief under these observations, else the INS-only descent from K (pipeline/
// contingency.h) when it is safe; the plan is then budget_exceeded and says which.
struct ReplanDeadline {
  // The wall-clock budget of the whole replan (maps, bound, passes, re-evaluation, smoothing),
  // ms from the call; 0: none. A time budget cannot give the same bytes twice (how far a pass
  // gets depends on the machine); the expansion budget does.
  double ms = 0.0;
  // States expanded over all passes; 0: none. With this budget alone the replan is deterministic.
  std::uint64_t expansions = 0;
  // The passes' weights, decreasing; the last should be 1 (the exact pass, the only one that
  // proves the factor 1 or no_path).
  // Two by default: every pass starts afresh (its set-up and smoothing cost a few ms), and an
  // exact pass cut by the budget still proves a factor from the key it reached.
  std::vector<double> weights = {3.0, 1.0};
  // Time kept back from the last pass for re-evaluating and smoothing its path, ms.
  double reserve_ms = 5.0;
};

// One search pass of a replan with a deadline.
struct ReplanPass {
  double weight = 1.0;
  PlanStatus status = PlanStatus::kNoPath;
  std::uint64_t expanded = 0;
  double cost_m3 = 0.0;  // the raw path's, when found
  double ms = 0.0;       // search, re-evaluation and smoothing
};

struct ReplanRequest {
  std::size_t at_node = 0;  // K, counting the smoothed nodes of the plan from 0
  // The belief the vehicle reports at K (P, E, optionally C; its node is ignored). None: the
  // plan's own, re-propagated along its path (P and E then equal the plan file's node K).
  std::optional<StartState> belief;
  std::vector<Observation> observations;  // new ones; a replanned plan's older ones still apply
  // Keep the rest of the plan when it still flies (step 1 above); false always searches.
  bool keep_valid_remainder = true;
  PlannerOptions search;  // budget, cancel, suboptimality; modes and model come from the plan
  // A replan made ahead of the event (anticipatory replanning): a result of `replan` for the same
  // plan, K and observations, computed in the background while the vehicle flies towards K.
  // When it re-evaluates from this request's belief to the same numbers it is returned without a
  // search (ReplanResult::prepared); so is a prepared no_path result when the belief is the
  // plan's own; otherwise it is ignored and the search runs.
  const Plan* prepared = nullptr;
  // Search from K with the event-aware cost-to-go (docs/replanning.md, "A bound that knows the
  // event"): the same plan as the S-only table gives, for fewer expansions where the
  // observations leave regions with INS alone. false: the S-only table (to compare).
  bool drift_bound = true;
  // Answer within this budget (anytime search and fallback, above); none: the search of
  // `search`, exact or weighted, to its end or its own limits.
  std::optional<ReplanDeadline> deadline;
};

struct ReplanResult {
  Plan plan;
  bool kept = false;      // the rest of the original plan was kept (no search)
  bool prepared = false;  // ReplanRequest::prepared was valid and returned (no search)
  // The search from K ran with the event-aware cost-to-go; INS-only nodes it found and those of
  // them where no belief fits (no state can be there).
  bool drift_bound = false;
  std::size_t ins_only_nodes = 0;
  std::size_t drift_blocked_nodes = 0;
  // With a deadline: the passes run and what came back (Plan::replan->deadline, the factor in
  // plan.stats.suboptimality).
  std::vector<ReplanPass> passes;
  double bound_ms = 0.0;   // computing that table (part of search_ms)
  double maps_ms = 0.0;    // copying the availability maps and applying the observations
  double search_ms = 0.0;  // repair check, search, evaluation and smoothing
  double total_ms = 0.0;
};

class ReplanSession {
 public:
  explicit ReplanSession(const PlanningSession& session) : session_(session) {}

  // Errors (kInvalidInput): a plan without a found path, a node K outside it or at the goal, a
  // plan whose beliefs do not re-evaluate in this scenario, an observation the scenario cannot
  // have. A replan that finds no path is a result, with status no_path and the reason.
  Result<ReplanResult> replan(const Plan& plan, const ReplanRequest& request) const;

  // The full belief at smoothed node K of `plan`, re-propagated from the plan's own start; checked
  // against the file's P and E (relative 1e-6).
  Result<StartState> belief_at(const Plan& plan, std::size_t node) const;

  // The observations a plan already respects (its replan block), parsed back.
  static Result<std::vector<Observation>> observations_of(const Plan& plan);

  const PlanningSession& session() const { return session_; }

 private:
  const PlanningSession& session_;
};

// The start state a replanned plan was made from (its first node and replan block), for
// re-evaluating it: none for a plan that starts at the scenario's start.
std::optional<StartState> start_state_of(const Plan& plan);

// The plan's execution model and mode set, parsed back from its names.
Result<PlannerOptions> planner_options_of(const Plan& plan);

}  // namespace corridor
