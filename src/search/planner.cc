#include "corridor/search/planner.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

#include "corridor/search/cost_to_go.h"
#include "corridor/search/edge_evaluator.h"
#include "corridor/search/start_state.h"
#include "format.h"
#include "label_search.h"
#include "paged_storage.h"
#include "search_driver.h"

namespace corridor {

namespace {

using internal::Candidate;
using internal::format_index;
using internal::format_number;
using internal::format_position;
using internal::OpenEntry;
using internal::StateId;
using internal::StoredBelief;

// A label is split in two: the part every open-list pop and improvement test reads (32 bytes,
// kept for the whole search: the path is traced through it), and its belief (P, E, C and the
// augmented shape: about 1 KiB) in a pool. A belief is needed until the label is expanded and
// every lazy move queued from it has been relaxed; then its slot returns to the pool, so the
// pool holds the frontier, not every state ever reached.
struct SearchLabel {
  double g = 0.0;
  double h = 0.0;
  std::int32_t parent = -1;
  NodeId node = 0;
  std::uint32_t belief = 0;  // slot in the belief pool while it is held
  NavigationMode navigation = NavigationMode::kIns;
  GuidanceMode guidance = GuidanceMode::kWaypoint;
  bool closed = false;
  std::uint8_t pending = 0;  // lazy moves queued from this label and not yet relaxed
};

template <int N>
using BeliefPool = internal::SlotPool<StoredBelief<N>, 10>;

// The paper's label store (section V.E): one label per state, the cheapest, written in place
// over the state's worse one; a state is closed once expanded. The state table maps a state id
// to its label in pages of 4 096 nodes x 8 mode pairs (128 KiB) written on first use, so its
// memory follows the states the search reaches, not the lattice.
template <int N>
class SingleLabelStore {
 public:
  using Label = SearchLabel;
  static constexpr bool kLabelSets = false;

  SingleLabelStore(std::size_t states, const PlannerOptions& /*options*/)
      : states_(states, internal::kNoLabel) {}

  SearchLabel& label(std::int32_t index) { return labels_[std::size_t(index)]; }
  const SearchLabel& label(std::int32_t index) const { return labels_[std::size_t(index)]; }
  const StoredBelief<N>& belief(std::int32_t index) const { return beliefs_[label(index).belief]; }

  // A label entry is stale once its label closed or was improved (a new g, written in place).
  bool stale(const OpenEntry& top) const {
    const SearchLabel& x = label(top.label);
    return x.closed || x.g != top.g;
  }

  bool may_take(StateId state, double g, std::int32_t /*parent*/) const {
    return !cannot_improve(state, g);
  }
  bool refuses(StateId state, const Candidate<N>& candidate) const {
    return cannot_improve(state, candidate.g);
  }

  // Written in place: a new label at the end, or over the state's worse one (which is open, so
  // it still holds its belief slot).
  std::int32_t insert(StateId state, const Candidate<N>& candidate) {
    std::int32_t index = states_.get(state);
    if (index == internal::kNoLabel) {
      index = std::int32_t(labels_.size());
      labels_.emplace_back().belief = beliefs_.acquire();
      states_.set(state, index);
    }
    SearchLabel& x = label(index);
    internal::write_label(candidate, x, beliefs_[x.belief]);
    return index;
  }

  // A belief is held until its label is expanded and its last lazy move relaxed.
  void queued_move(std::int32_t index) { ++label(index).pending; }
  void expanded(std::int32_t index) {
    if (label(index).pending == 0) beliefs_.release(label(index).belief);
  }
  void relaxed_move(std::int32_t index) {
    SearchLabel& x = label(index);
    if (--x.pending == 0) beliefs_.release(x.belief);
  }

  std::size_t bytes() const { return labels_.bytes() + beliefs_.bytes() + states_.bytes(); }
  void fill_stats(PlanStats& /*stats*/) const {}

 private:
  bool cannot_improve(StateId state, double g) const {
    const std::int32_t existing = states_.get(state);
    if (existing == internal::kNoLabel) return false;
    const SearchLabel& old = label(existing);
    return old.closed || old.g <= g;
  }

  internal::PagedTable<std::int32_t, 15> states_;  // state -> its label
  internal::PagedVector<SearchLabel, 14> labels_;
  BeliefPool<N> beliefs_;
};

// Checks of start and goal that must pass before searching; empty when they do.
template <int N>
std::string endpoint_problem(const PlanningContext& context, const ExecutionModelKind kind,
                             NodeId start, NodeId goal) {
  const LatticeGeometry& g = context.geometry();
  const auto label_name = [](Label l) {
    switch (l) {
      case Label::kBuilding:
        return "a building";
      case Label::kOther:
        return "an obstacle";
      case Label::kGround:
        return "ground";
      case Label::kFree:
        break;
    }
    return "free";
  };
  for (const auto& [name, node] : {std::pair{"start", start}, std::pair{"goal", goal}}) {
    if (context.map.occupied(node)) {
      return std::string(name) + " node " + format_index(g.index(node)) + " at " +
             format_position(g.position(node)) + " is inside " +
             label_name(context.map.label(node));
    }
  }
  internal::EdgeEvaluator<N> evaluator(context, kind);
  const ExactSafetyTest exact(context.map);
  const auto not_posable = [&](const char* name, NodeId node, const Mat3& shape,
                               const char* with) -> std::string {
    const auto violation = exact.posability_violation(g.position(node), shape);
    std::string text = std::string(name) + " node " + format_index(g.index(node)) + " at " +
                       format_position(g.position(node)) + " is not posable " + with;
    if (violation) {
      text += ": occupied node " + format_index(violation->obstacle) + " lies inside the " +
              "augmented ellipsoid, " + format_number(violation->clearance_missing, 2) +
              " m of clearance missing";
    }
    return text;
  };
  const Mat3 start_shape = evaluator.shape(evaluator.initial_belief());
  if (!context.safety.posable(g.position(start), start_shape)) {
    return not_posable("start", start, start_shape, "with the initial covariance");
  }
  const Mat3& S = evaluator.safety_shape_matrix();
  if (!context.safety.posable(g.position(goal), S)) {
    return not_posable("goal", goal, S, "even with no uncertainty");
  }
  return {};
}

template <int N>
void solve_with(const PlanningContext& context, const PlannerOptions& options,
                SearchResult& result) {
  const LatticeGeometry& g = context.geometry();
  // A replan starts at its own node (search/start_state.h).
  const auto start_index = context.start == nullptr ? g.nearest(context.scenario.start)
                           : g.contains(context.start->node)
                               ? std::optional<NodeIndex>(context.start->node)
                               : std::nullopt;
  const auto goal_index = g.nearest(context.scenario.goal);
  if (!start_index || !goal_index) {
    result.reason = PlanReason::kEndpointOutsideMap;
    result.message = std::string(!start_index ? "start" : "goal") + " lies outside the map";
    return;
  }
  const NodeId start = g.id(*start_index), goal = g.id(*goal_index);
  if (std::string problem = endpoint_problem<N>(context, options.execution_model, start, goal);
      !problem.empty()) {
    result.reason = PlanReason::kEndpointNotPosable;
    result.message = problem;
    return;
  }
  if (Status valid = options.validate(); !valid) {
    result.reason = PlanReason::kInvalidOptions;
    result.message = valid.error().message;
    return;
  }
  if (result.modes.empty()) {
    result.reason = PlanReason::kNoModes;
    result.message = "mode set " + options.modes.name + " shares no navigation or no guidance " +
                     "mode with the vehicle's modes of the scenario";
    return;
  }
  std::optional<CostToGo> own_table;
  const CostToGo* table = context.cost_to_go;
  if (table == nullptr || table->goal() != goal) {
    own_table = CostToGo::compute(context, goal);
    table = &*own_table;
  }
  if (options.search == SearchKind::kPareto || options.risk) {
    if (options.risk && !(*options.risk > 0.0 && *options.risk < 1.0)) {
      result.message =
          "the risk limit must lie strictly between 0 and 1, got " + format_number(*options.risk);
      return;
    }
    if (!(options.pareto_epsilon >= 0.0) || !std::isfinite(options.pareto_epsilon)) {
      result.message = "pareto epsilon must be a finite number of at least 0, got " +
                       format_number(options.pareto_epsilon);
      return;
    }
    internal::run_label_search<N>(context, options, result.modes, *table, start, goal, result);
    return;
  }
  internal::SearchDriver<N, SingleLabelStore<N>> search(context, options, result.modes, *table);
  search.run(start, goal, result);
}

}  // namespace

std::string_view to_string(SearchKind kind) {
  return kind == SearchKind::kPareto ? "pareto" : "single";
}

std::optional<SearchKind> parse_search_kind(std::string_view name) {
  if (name == "single") return SearchKind::kSingle;
  if (name == "pareto") return SearchKind::kPareto;
  return std::nullopt;
}

std::string_view to_string(PlanReason reason) {
  switch (reason) {
    case PlanReason::kReachedGoal:
      return "reached_goal";
    case PlanReason::kSearchExhausted:
      return "search_exhausted";
    case PlanReason::kEndpointOutsideMap:
      return "endpoint_outside_map";
    case PlanReason::kEndpointNotPosable:
      return "endpoint_not_posable";
    case PlanReason::kNoModes:
      return "no_modes";
    case PlanReason::kInvalidOptions:
      return "invalid_options";
    case PlanReason::kReevaluationFailed:
      return "reevaluation_failed";
    case PlanReason::kExpansionLimit:
      return "expansion_limit";
    case PlanReason::kTimeLimit:
      return "time_limit";
    case PlanReason::kMemoryLimit:
      return "memory_limit";
    case PlanReason::kInterrupted:
      return "interrupted";
    case PlanReason::kOutOfMemory:
      return "out_of_memory";
    case PlanReason::kNotRun:
      return "not_run";
    case PlanReason::kUnknown:
      return "unknown";
  }
  return "unknown";
}

PlanReason budget_reason(StopCause cause) {
  switch (cause) {
    case StopCause::kInterrupted:
      return PlanReason::kInterrupted;
    case StopCause::kTimeLimit:
      return PlanReason::kTimeLimit;
    case StopCause::kMemoryLimit:
      return PlanReason::kMemoryLimit;
    case StopCause::kNone:
      break;
  }
  return PlanReason::kNotRun;
}

bool is_budget(PlanReason reason) {
  switch (reason) {
    case PlanReason::kExpansionLimit:
    case PlanReason::kTimeLimit:
    case PlanReason::kMemoryLimit:
    case PlanReason::kInterrupted:
    case PlanReason::kOutOfMemory:
    case PlanReason::kNotRun:
      return true;
    default:
      return false;
  }
}

Status PlannerOptions::validate() const {
  if (!(suboptimality >= 1.0) || !std::isfinite(suboptimality)) {
    return make_error(
        ErrorCode::kInvalidInput,
        "suboptimality must be a finite factor of at least 1, got " + format_number(suboptimality));
  }
  if (!(time_limit_s >= 0.0) || !std::isfinite(time_limit_s)) {
    return make_error(ErrorCode::kInvalidInput,
                      "time_limit_s must be a finite number of seconds >= 0 (0: no limit), got " +
                          format_number(time_limit_s));
  }
  return Ok{};
}

std::string budget_words(PlanReason reason, const PlannerOptions& options) {
  switch (reason) {
    case PlanReason::kExpansionLimit:
      return "expansion limit of " + std::to_string(options.max_expansions) + " reached";
    case PlanReason::kTimeLimit:
      return "time limit of " + format_number(options.time_limit_s, 3) + " s reached";
    case PlanReason::kMemoryLimit:
      return "memory limit of " + std::to_string(options.memory_limit_bytes >> 20) + " MiB reached";
    case PlanReason::kInterrupted:
      return "interrupted";
    default:
      return "";
  }
}

SearchResult StrategyPlanner::solve(const PlannerOptions& options) const {
  SearchResult result;
  result.modes = options.modes.intersect(context_.scenario.modes);
  if (context_.scenario.navigation.bias_state) {
    solve_with<9>(context_, options, result);
  } else {
    solve_with<6>(context_, options, result);
  }
  return result;
}

}  // namespace corridor
