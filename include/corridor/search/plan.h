// A plan: the path, the modes flown on each edge, and the predicted uncertainty at every node
// (paper section V.E; the file format is docs/formats.md's corridor-plan/1).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "corridor/core/georeference.h"
#include "corridor/core/guidance_reference.h"
#include "corridor/core/modes.h"
#include "corridor/core/stop.h"
#include "corridor/core/types.h"
#include "corridor/guidance/execution_model.h"

namespace corridor {

enum class PlanStatus { kFound, kNoPath, kBudgetExceeded };

// "found", "no_path", "budget_exceeded"
inline std::string_view to_string(PlanStatus status) {
  switch (status) {
    case PlanStatus::kFound: return "found";
    case PlanStatus::kNoPath: return "no_path";
    case PlanStatus::kBudgetExceeded: return "budget_exceeded";
  }
  return "no_path";
}

// Why a search ended as it did, for programs to branch on (as Ceres' TerminationType); the plan's
// message says the same to a person. Not written to plan files (corridor-plan/1 has the message
// only): a plan read from a file has kUnknown.
enum class PlanReason {
  kReachedGoal,          // found
  kSearchExhausted,      // no_path: every state reachable under the mode set was expanded
  kEndpointOutsideMap,   // no_path: start or goal has no nearest node in the lattice
  kEndpointNotPosable,   // no_path: start or goal cannot hold the vehicle (occupied, too close)
  kNoModes,              // no_path: the run's mode set shares no mode with the vehicle's
  kInvalidOptions,       // no_path: PlannerOptions::validate refused the options
  kReevaluationFailed,   // no_path: the searched path failed re-evaluation (a bug)
  kExpansionLimit,       // budget_exceeded: PlannerOptions::max_expansions
  kTimeLimit,            // budget_exceeded: PlannerOptions::time_limit_s
  kMemoryLimit,          // budget_exceeded: PlannerOptions::memory_limit_bytes (or the maps')
  kInterrupted,          // budget_exceeded: PlannerOptions::cancel was set (Ctrl-C)
  kOutOfMemory,          // budget_exceeded: the machine ran out before any limit
  kNotRun,               // budget_exceeded: the run was never started (interrupted before)
  kUnknown,              // read from a plan file
};

// "reached_goal", "search_exhausted", ..., "unknown"
std::string_view to_string(PlanReason reason);
// Whether `reason` is one of the budget reasons (the status is then budget_exceeded).
bool is_budget(PlanReason reason);
// The budget reason of a stopped run (core/stop.h): kInterrupted, kTimeLimit or kMemoryLimit;
// kNotRun for StopCause::kNone.
PlanReason budget_reason(StopCause cause);

struct PlanNode {
  NodeIndex index;
  Vec3 position = Vec3::Zero();
  double t_s = 0.0;                          // nominal time of arrival
  std::optional<NavigationMode> navigation;  // modes of the edge into this node; none at start
  std::optional<GuidanceMode> guidance;
  Mat6 P = Mat6::Zero();                     // localization covariance, state [X, V]
  Mat6 E = Mat6::Zero();                     // flown-path error covariance, state [X, V]
  // Under a guidance mode with a per-edge reference (wall following: the followed wall,
  // core/wall.h), the reference of the edge into this node; written as the mode's plan-file
  // object ("wall", docs/formats.md).
  std::optional<GuidanceReference> guidance_reference;
  std::optional<Vec2> lat_lon;               // WGS84 degrees, when the plan is georeferenced
};

struct PlanPath {
  double cost_m3 = 0.0;
  double length_m = 0.0;
  std::vector<PlanNode> nodes;

  bool empty() const { return nodes.empty(); }
  double flight_time_s() const { return nodes.empty() ? 0.0 : nodes.back().t_s; }
};

struct PlanStats {
  std::uint64_t expanded = 0;
  std::uint64_t generated = 0;
  std::uint64_t edges_evaluated = 0;
  double time_ms = 0.0;
  std::uint64_t peak_bytes = 0;
  // The search's stated bound on its cost over the exact search's: the heuristic weight w of
  // PlannerOptions::suboptimality (1: exact). Written to the plan file only when above 1.
  double suboptimality = 1.0;
  // Multi-label search (PlannerOptions::search): the kind searched, the labels stored and the
  // most any one state held. Written to the plan file only for the Pareto search.
  std::string search = "single";
  std::uint64_t labels = 0;
  std::uint64_t max_labels_per_state = 0;
  // Chance-constrained search (PlannerOptions::risk): the limit R and the bound of the flown
  // (smoothed) path's collision probability (docs/model.md); written only when R was given.
  std::optional<double> risk_limit = std::nullopt;
  std::optional<double> risk_bound = std::nullopt;
};

// Where a replanned plan starts (issue 18, docs/replanning.md): the node of the plan it replaces,
// the mission time there, the observations it respects (all of them, older replans' included, in
// the command line's spelling) and the joint model's Cov(e, x~) at its first node, which with that
// node's P and E is the whole belief the re-evaluation of the plan starts from.
// A replan made within a deadline (pipeline/replan.h, docs/replanning.md "A replan with a
// deadline"): the budget it had, what came back and the factor it proves.
struct DeadlineSummary {
  double ms = 0.0;               // the time budget asked for (0: none)
  std::uint64_t expansions = 0;  // the expansion budget asked for (0: none)
  // "plan" (a plan to the goal from a search pass), "prepared" (the prepared replan's path, still
  // flying), "no_path" (the exact pass proved none), "descent" (the INS-only fallback descent from
  // K, no plan to the goal), "none" (nothing safe within the budget).
  std::string outcome;
  // For "plan" and "prepared": the raw path's cost is at most this times the exact replan's.
  std::optional<double> factor;
  std::size_t passes = 0;        // search passes run
  std::uint64_t expanded = 0;    // states expanded over all of them
};

struct ReplanOrigin {
  std::size_t from_node = 0;  // smoothed node K of the plan replaced
  double from_t_s = 0.0;      // its nominal time; the new plan's times continue from it
  std::vector<std::string> observations;
  Mat6 C = Mat6::Zero();  // 6-state filter; zero under the paper model
  std::string kept;       // "kept" (the rest of the plan still flies) or "replanned"
  std::optional<DeadlineSummary> deadline;  // only for a replan with a deadline
};

// The contingency summary of a plan made with PlannerOptions-level contingency (issue 18): the
// share of its smoothed nodes from which an INS-only descent to a landing spot is safe.
struct ContingencySummary {
  double fallback_share = 0.0;  // in [0, 1]
  double tolerance = 0.0;       // the cost tolerance the choice allowed, relative
  std::size_t candidates = 1;   // plans compared
};

struct Plan {
  std::string scenario;
  std::string modes;            // mode-set name, e.g. "TEST4"
  ExecutionModelKind execution_model = ExecutionModelKind::kJoint;
  PlanStatus status = PlanStatus::kNoPath;
  PlanReason reason = PlanReason::kUnknown;
  std::string message;          // why, when not found
  PlanPath raw;
  PlanPath smoothed;
  PlanStats stats;
  std::optional<Georeference> georeference;  // where the local frame is; none for box worlds
  std::optional<ReplanOrigin> replan;        // only for a plan made in flight
  std::optional<ContingencySummary> contingency;
};

}  // namespace corridor
