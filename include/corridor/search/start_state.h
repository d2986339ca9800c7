// Where a search starts when it is not the scenario's start with P_start: a replan in flight
// (issue 18, docs/replanning.md) starts at a node of the plan being flown, with the belief the
// vehicle has there. Set `PlanningContext::start` to one, and the planner, the path evaluator and
// the smoother all start from it: the search's root, the first node of every evaluated path and
// of the smoothed path carry this node and this belief.
#pragma once

#include <Eigen/Core>
#include <span>
#include <vector>

#include "corridor/core/types.h"
#include "corridor/guidance/execution_model.h"
#include "corridor/search/path_evaluation.h"
#include "corridor/search/planning_context.h"

namespace corridor {

struct StartState {
  NodeIndex node;
  // The filter's covariance: 6 x 6, or N x N with the bias state (a 6 x 6 one then keeps the
  // scenario's initial bias block).
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(6, 6);
  Mat6 E = Mat6::Zero();  // flown-path error covariance, state [X, V]
  // Cov(e, x~) of the joint execution model, 6 x N. Empty: -P's first six rows, the convention
  // of the mission's start (e_0 = -x~_0).
  Eigen::MatrixXd C;
};

// The full belief (P, E, C) at every node of `steps`, propagated from the context's start (its
// `start`, or the scenario's start with P_start) with the modes of the steps, without any check:
// the belief a vehicle flying these steps has at each node. Steps of a valid plan path give the
// plan's own P and E exactly. Empty for empty steps; stops early at a wall-following step with
// no wall.
std::vector<StartState> beliefs_along(const PlanningContext& context,
                                      std::span<const PathStep> steps,
                                      ExecutionModelKind execution_model);

}  // namespace corridor
