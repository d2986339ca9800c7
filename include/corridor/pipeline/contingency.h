// Contingency-aware plans (issue 18, docs/replanning.md): among plans of nearly equal cost, prefer
// the one from whose every node the vehicle still has a safe way out if GPS (or any aiding) is
// lost there.
//
// The fallback of a node: descend INS-only to land. From the node, with the plan's full belief
// there, the vehicle descends straight down the lattice column, INS navigation and waypoint
// tracking, to its landing approach: the lowest node of the column where the safety ellipsoid S
// alone still clears the ground or roof below (the final touch-down is inside S by definition).
// Its augmented ellipsoid must stay posable and swept clear all the way down (the planner's own
// checks, path_evaluation.h). With the benchmark's accelerometer noise INS alone doubles a 2 m
// error in about two seconds, so a descent that stays clear for at least 3 s (the time an
// autopilot's failsafe needs to take over on barometer and rangefinder) also counts. A node
// already at its approach height has the fallback when it is posable with its belief.
//
// The choice: the plan of the session (candidate 0, cost c0); then, for up to `rounds` rounds, the
// smoothed nodes of the last candidate without a fallback, and the lattice nodes along the legs
// joining two such nodes, are blocked (no mode there; never the start's and the goal's 26
// neighbours, and the blocks accumulate from round to round) and the search runs again; a round
// that has nothing new to block widens the blocks by a lattice step (up to two). Among the
// candidates whose cost is at most (1 + tolerance) c0 the one with the largest share of nodes with
// a fallback wins (ties: the cheaper). With tolerance 0 the plan is the session's plan, with its
// share reported.
#pragma once

#include <optional>
#include <vector>

#include "corridor/pipeline/planning_session.h"

namespace corridor {

struct ContingencyOptions {
  double tolerance = 0.10;  // relative cost a fallback may buy
  int rounds = 6;           // re-searches at most
};

// The fallback of the context's start node (PlanningContext::start, with its belief): the
// INS-only descent above, or none when it is not safe (or the context has no start).
struct FallbackDescent {
  PlanPath path;                  // from the start node down; every edge passes every check
  bool reaches_approach = false;  // the whole column to the landing approach (else >= 3 s of it)
  double clear_s = 0.0;           // the time the path flies
};
std::optional<FallbackDescent> fallback_descent(const PlanningContext& context,
                                                ExecutionModelKind execution_model);

// Per smoothed node of `path`: whether its INS-only landing is safe (see above).
std::vector<bool> fallback_nodes(const PlanningContext& context, const PlanPath& path,
                                 ExecutionModelKind execution_model);

// The share of true entries (0 for none).
double fallback_share(const std::vector<bool>& fallback);

// The plan chosen as above, with Plan::contingency filled in.
Plan plan_with_contingency(const PlanningSession& session, const PlannerOptions& options,
                           const ContingencyOptions& contingency = {});

// The same choice from `first`, the plan `session.plan(options)` made (candidate 0).
Plan choose_contingency_plan(const PlanningSession& session, const PlannerOptions& options,
                             Plan first, const ContingencyOptions& contingency = {});

}  // namespace corridor
