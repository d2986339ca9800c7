#include "corridor/search/planner.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <queue>
#include <tuple>
#include <unordered_map>
#include <vector>

#include "corridor/search/cost_to_go.h"
#include "corridor/search/edge_evaluator.h"
#include "corridor/search/start_state.h"
#include "budget.h"
#include "format.h"
#include "label_search.h"
#include "moves.h"
#include "open_list.h"
#include "paged_storage.h"

namespace corridor {

namespace {

using internal::format_index;
using internal::format_number;
using internal::format_position;

using internal::LatticeMove;
using Move = LatticeMove;

// What the map alone says about a node and its 26 edges, with the safety ellipsoid S and no
// uncertainty: since every augmented ellipsoid contains S, an edge blocked here is blocked for
// every belief. Computed lazily, two bits per question.
class StaticClearance {
 public:
  StaticClearance(const PlanningContext& context, const Mat3& S)
      : context_(context), S_(S), bits_(context.geometry().node_count(), 0) {}

  bool posable(NodeId node) {
    return answer(node, kPosableBit,
                  [&] { return context_.safety.posable(context_.geometry().position(node), S_); });
  }
  bool edge_clear(NodeId from, int move, NodeId to) {
    return answer(from, move, [&] {
      const LatticeGeometry& g = context_.geometry();
      return posable(to) && context_.safety.sweep_clear(g.position(from), S_, g.position(to), S_);
    });
  }
  std::size_t bytes() const { return bits_.bytes(); }

 private:
  static constexpr int kPosableBit = 26;
  template <class Compute>
  bool answer(NodeId node, int slot, Compute compute) {
    const std::uint64_t known = std::uint64_t(1) << (2 * slot);
    const std::uint64_t yes = known << 1;
    std::uint64_t& word = bits_.at(node);
    if ((word & known) == 0) word |= known | (compute() ? yes : 0);
    return (word & yes) != 0;
  }

  const PlanningContext& context_;
  Mat3 S_;
  // Pages of 4 096 nodes (32 KiB): only the part of the map the search reaches.
  internal::PagedTable<std::uint64_t, 12> bits_;
};

using internal::LowerPriority;
using internal::OpenEntry;
using internal::OpenList;
using internal::StateId;

// Search state id: node, navigation mode and guidance mode of the edge into it, and back.
StateId state_id(NodeId node, NavigationMode nav, GuidanceMode guid) {
  return (StateId(node) * kNavigationModeCount + StateId(nav)) * kGuidanceModeCount + StateId(guid);
}
NodeId node_of(StateId state) {
  return NodeId(state / (StateId(kNavigationModeCount) * StateId(kGuidanceModeCount)));
}
NavigationMode navigation_of(StateId state) {
  return NavigationMode((state / kGuidanceModeCount) % kNavigationModeCount);
}
GuidanceMode guidance_of(StateId state) { return GuidanceMode(state % kGuidanceModeCount); }

// state id -> label index, in pages of 4 096 nodes x 8 mode pairs (128 KiB) written on first
// use: its memory follows the states the search reaches, not the lattice.
class StateTable {
 public:
  static constexpr std::int32_t kNone = -1;
  explicit StateTable(std::size_t states) : table_(states, kNone) {}
  std::int32_t find(StateId s) const { return table_.get(s); }
  void set(StateId s, std::int32_t label) { table_.set(s, label); }
  std::size_t bytes() const { return table_.bytes(); }

 private:
  internal::PagedTable<std::int32_t, 15> table_;
};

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
struct LabelBelief {
  Belief<N> belief;
  Mat3 shape = Mat3::Zero();  // augmented ellipsoid of belief.E
};

// Beliefs in pages that never move, with the slots of released ones reused first (last
// released, first reused: deterministic).
template <int N>
class BeliefPool {
 public:
  std::uint32_t acquire() {
    if (!free_.empty()) {
      const std::uint32_t slot = free_.back();
      free_.pop_back();
      return slot;
    }
    records_.emplace_back();
    return std::uint32_t(records_.size() - 1);
  }
  void release(std::uint32_t slot) { free_.push_back(slot); }
  LabelBelief<N>& operator[](std::uint32_t slot) { return records_[slot]; }
  const LabelBelief<N>& operator[](std::uint32_t slot) const { return records_[slot]; }
  std::size_t bytes() const { return records_.bytes() + free_.capacity() * sizeof(std::uint32_t); }

 private:
  internal::PagedVector<LabelBelief<N>, 10> records_;
  std::vector<std::uint32_t> free_;
};

template <int N>
class Search {
 public:
  Search(const PlanningContext& context, const PlannerOptions& options, const ModeSet& modes,
         const CostToGo& cost_to_go)
      : context_(context),
        options_(options),
        modes_(modes),
        g_(context.geometry()),
        evaluator_(context, options.execution_model),
        cost_to_go_(cost_to_go),
        moves_(internal::lattice_moves(g_, context.cost, evaluator_.safety_shape_matrix())),
        statics_(context, evaluator_.safety_shape_matrix()),
        S_(evaluator_.safety_shape_matrix()),
        weight_(options.suboptimality),
        states_(g_.node_count() * kNavigationModeCount * kGuidanceModeCount),
        open_(open_bucket_width()) {}

  // Runs A* from start to goal; fills `result` with status, path and stats.
  void run(NodeId start, NodeId goal, SearchResult& result) {
    const auto t0 = std::chrono::steady_clock::now();
    const Vec3 goal_position = g_.position(goal);

    SearchLabel& root = labels_.emplace_back();
    root.belief = beliefs_.acquire();
    LabelBelief<N>& root_belief = beliefs_[root.belief];
    root_belief.belief = evaluator_.initial_belief();
    root_belief.shape = evaluator_.shape(root_belief.belief);
    root.node = start;
    root.h = heuristic(start, g_.position(start), goal_position);
    const StateId root_state = state_id(start, root.navigation, root.guidance);
    states_.set(root_state, 0);
    open_.push({key(0.0, root.h), root.h, 0.0, root_state, 0, -1});

    std::int32_t reached_goal = -1;
    std::int32_t closest = 0;
    std::optional<PlanReason> budget;
    std::uint64_t expansions = 0;
    while (!open_.empty()) {
      const OpenEntry top = open_.pop();
      if (top.move >= 0) {
        relax(top);
        continue;
      }
      SearchLabel& label = labels_[std::size_t(top.label)];
      if (label.closed || label.g != top.g) continue;  // stale entry
      label.closed = true;
      if (label.h < labels_[std::size_t(closest)].h) closest = top.label;
      if (label.node == goal) {
        reached_goal = top.label;
        break;
      }
      if ((budget = check_budget(expansions, t0))) break;
      if ((++expansions & 4095) == 0 && options_.progress) {
        const std::chrono::duration<double> elapsed = std::chrono::steady_clock::now() - t0;
        options_.progress({"search", 0, 0, expansions, elapsed.count()});
      }
      expand(top.label, goal_position);
      if (label.pending == 0) beliefs_.release(label.belief);
      peak_bytes_ = std::max(peak_bytes_, bytes_in_use());
    }

    result.stats.expanded = expansions;
    result.stats.generated = generated_;
    result.stats.edges_evaluated = edges_evaluated_;
    result.stats.peak_bytes = peak_bytes_;
    result.stats.suboptimality = weight_;
    result.stats.time_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();

    if (reached_goal >= 0) {
      result.status = PlanStatus::kFound;
      result.reason = PlanReason::kReachedGoal;
      result.path = trace(reached_goal);
      return;
    }
    const SearchLabel& near = labels_[std::size_t(closest)];
    const double distance = (g_.position(near.node) - goal_position).norm();
    const std::string approach = "the closest state reached is node " +
                                 format_index(g_.index(near.node)) + ", " +
                                 format_number(distance) + " m from the goal";
    if (budget) {
      result.status = PlanStatus::kBudgetExceeded;
      result.reason = *budget;
      result.message = budget_words(*budget, options_) + " after " + std::to_string(expansions) + " expansions; " +
                       approach + " (the raw path below leads there)";
      result.path = trace(closest);
      return;
    }
    result.status = PlanStatus::kNoPath;
    result.reason = PlanReason::kSearchExhausted;
    result.message =
        diagnose(start, goal) + "; " + std::to_string(expansions) + " states expanded, " + approach;
  }

 private:
  // Both bounds are admissible and consistent, so is their maximum; the table is the tighter
  // one wherever obstacles force a detour.
  double heuristic(NodeId node, const Vec3& position, const Vec3& goal_position) const {
    return std::max(context_.cost.heuristic(position, goal_position), cost_to_go_.at(node));
  }

  // The open list's key: f = g + w h (w = 1: A*; 1 * h == h exactly, so the exact search's keys
  // are bit for bit those of g + h). The lazy-move argument holds for any w: a move's floor and
  // its successor's label share the node's h, so a cheaper floor still has a smaller key.
  double key(double g, double h) const { return g + weight_ * h; }

  std::optional<PlanReason> check_budget(std::uint64_t expansions,
                                         std::chrono::steady_clock::time_point t0) const {
    return internal::search_budget_exceeded(options_, expansions, t0,
                                            [&] { return bytes_in_use(); });
  }

  // An eighth of the cheapest edge's floor: the f of a successor lies a few buckets ahead of its
  // parent's. Only speed depends on it, never the order of the entries.
  double open_bucket_width() const {
    double cheapest = std::numeric_limits<double>::infinity();
    const Vec3 origin = g_.position(NodeId(0));
    for (const Move& move : moves_) {
      cheapest = std::min(cheapest, context_.cost.edge_cost(origin, S_, origin + move.delta_m, S_));
    }
    return cheapest / 8.0;
  }

  std::uint64_t bytes_in_use() const {
    return labels_.bytes() + beliefs_.bytes() + open_.bytes() + states_.bytes() + statics_.bytes() +
           evaluator_.cache_bytes();
  }

  // Lazy edge evaluation: expanding a label only queues its moves, each keyed by the floor of its
  // edges' cost (the cost ending in S alone, which no belief undercuts). A move's edges are
  // propagated when its entry is popped, for the states that can still improve; any edge that
  // could improve a state's label has a floor below that label's key, so it is popped, and
  // relaxed, before the state closes: the labels are those of eager evaluation, for fewer
  // propagations and a smaller open list.
  void expand(std::int32_t from_label, const Vec3& goal_position) {
    SearchLabel& from = labels_[std::size_t(from_label)];
    const Mat3& from_shape = beliefs_[from.belief].shape;
    const NodeIndex a = g_.index(from.node);
    const Vec3 pa = g_.position(a);
    internal::for_each_neighbour(g_, a, moves_, [&](int m, NodeId nb) {
      if (context_.map.occupied(nb) || !statics_.edge_clear(from.node, m, nb)) return;
      const Vec3 pb = pa + moves_[std::size_t(m)].delta_m;
      const double h = heuristic(nb, pb, goal_position);
      if (!std::isfinite(h)) return;  // the goal cannot be reached from there even with S alone
      // No belief makes the edge cheaper than the one ending in S alone (the cost is monotone in
      // both shapes and every augmented ellipsoid contains S).
      const double g_floor = from.g + context_.cost.edge_cost(pa, from_shape, pb, S_);
      StateList first;
      if (improvable_states(nb, g_floor, first, 1) == 0) return;
      ++from.pending;
      open_.push({key(g_floor, h), h, g_floor, state_id(nb, NavigationMode(0), GuidanceMode(0)),
                  from_label, std::int8_t(m)});
    });
  }

  bool cannot_improve(StateId state, double g) const {
    const std::int32_t existing = states_.find(state);
    if (existing == StateTable::kNone) return false;
    const SearchLabel& old = labels_[std::size_t(existing)];
    return old.closed || old.g <= g;
  }

  // The states of `node` (its pairs of modes available in this run) whose labels a cost of g
  // would still improve, at most `limit` of them (1 asks whether there is any); returns how many
  // were written to `out`.
  using StateList = std::array<StateId, std::size_t(kNavigationModeCount) * kGuidanceModeCount>;
  int improvable_states(NodeId node, double g, StateList& out,
                        int limit = int(std::tuple_size_v<StateList>)) const {
    const std::uint8_t navigation = context_.availability.navigation_mask(node) & modes_.navigation;
    int count = 0;
    for (int nav = 0; nav < kNavigationModeCount; ++nav) {
      if ((navigation & (1u << nav)) == 0) continue;
      for (int guid = 0; guid < kGuidanceModeCount; ++guid) {
        if (!modes_.has(GuidanceMode(guid))) continue;
        const StateId state = state_id(node, NavigationMode(nav), GuidanceMode(guid));
        if (cannot_improve(state, g)) continue;
        out[std::size_t(count++)] = state;
        if (count == limit) return count;
      }
    }
    return count;
  }

  // Propagates the edges of the lazy move `entry` into every state of its successor that can
  // still improve; each traversable edge that improves its state stores a label and queues it.
  void relax(const OpenEntry& entry) {
    SearchLabel& parent = labels_[std::size_t(entry.label)];
    // The parent's belief is held until its last lazy move is done, here.
    struct Done {
      SearchLabel& parent;
      BeliefPool<N>& beliefs;
      ~Done() {
        if (--parent.pending == 0) beliefs.release(parent.belief);
      }
    } done{parent, beliefs_};
    const NodeId nb = node_of(entry.state);
    StateList states;
    const int count = improvable_states(nb, entry.g, states);
    if (count == 0) return;
    // Pages never move, and the parent's slot is not free while this runs.
    const LabelBelief<N>& from = beliefs_[parent.belief];
    const Belief<N>& from_belief = from.belief;
    const Mat3& from_shape = from.shape;
    const double from_g = parent.g;
    const NodeId from_node = parent.node;
    const Vec3 pa = g_.position(from_node);
    const Vec3 pb = pa + moves_[std::size_t(static_cast<unsigned char>(entry.move))].delta_m;
    // Once per move and mode, and only when a state of that mode can improve.
    internal::MoveReferences references(context_.availability, g_, pa, nb);
    // Each state is relaxed once here, so whether it can improve was settled above.
    for (int k = 0; k < count; ++k) {
      const StateId state = states[std::size_t(k)];
      const NavigationMode nav = navigation_of(state);
      const GuidanceMode guid = guidance_of(state);
      const std::optional<GuidanceReference>* found =
          references.find(guid, evaluator_.needs_reference(guid));
      if (found == nullptr) continue;
      const std::optional<GuidanceReference>& reference = *found;
      Belief<N> belief = from_belief;
      ++edges_evaluated_;
      evaluator_.propagate_along(from_node, nb, nav, guid, reference, belief);
      const Mat3 shape = evaluator_.shape(belief);
      // The cost first: most edges that get this far do not improve their state (the floor is
      // about 20 % below their cost), and the safety tests cost several times more.
      const double g = from_g + context_.cost.edge_cost(pa, from_shape, pb, shape);
      // Not finite: an overflow, never an edge to fly (finite_belief says why).
      if (!std::isfinite(g) || !internal::finite_belief(belief)) continue;
      if (cannot_improve(state, g)) continue;
      if (!context_.safety.posable(pb, shape)) continue;
      if (!context_.safety.sweep_clear(pa, from_shape, pb, shape)) continue;

      // Written in place: a new label at the end, or over the state's worse one.
      std::int32_t index = states_.find(state);
      if (index == StateTable::kNone) {
        index = std::int32_t(labels_.size());
        labels_.emplace_back().belief = beliefs_.acquire();
        states_.set(state, index);
      }
      // An improvable label is open, so it still holds its belief slot.
      SearchLabel& label = labels_[std::size_t(index)];
      LabelBelief<N>& slot = beliefs_[label.belief];
      slot.belief = belief;
      slot.shape = shape;
      label.g = g;
      label.h = entry.h;
      label.parent = entry.label;
      label.node = nb;
      label.navigation = nav;
      label.guidance = guid;
      label.closed = false;
      ++generated_;
      open_.push({key(g, entry.h), entry.h, g, state, index, -1});
    }
  }

  std::vector<PathStep> trace(std::int32_t label) const {
    std::vector<PathStep> steps;
    for (std::int32_t l = label; l >= 0; l = labels_[std::size_t(l)].parent) {
      const SearchLabel& x = labels_[std::size_t(l)];
      steps.push_back({g_.index(x.node), x.navigation, x.guidance});
    }
    std::reverse(steps.begin(), steps.end());
    return steps;
  }

  // Why the search found nothing, in words a user can act on.
  std::string diagnose(NodeId start, NodeId goal) {
    // Is the goal reachable at all with the safety ellipsoid alone (no uncertainty)?
    std::vector<bool> seen(g_.node_count(), false);
    std::vector<NodeId> frontier{start};
    seen[start] = true;
    bool reachable = false;
    while (!frontier.empty() && !reachable) {
      const NodeId n = frontier.back();
      frontier.pop_back();
      const NodeIndex a = g_.index(n);
      internal::for_each_neighbour(g_, a, moves_, [&](int m, NodeId nb) {
        if (seen[nb] || context_.map.occupied(nb) || !statics_.edge_clear(n, m, nb)) return;
        seen[nb] = true;
        if (nb == goal) reachable = true;
        frontier.push_back(nb);
      });
    }
    if (!reachable) {
      return "the goal is unreachable even with no uncertainty: the safety distance alone blocks "
             "every route (reduce vehicle.safety_distance or move the start or goal)";
    }
    return "the goal is unreachable with modes " + modes_.name +
           ": every route either needs a mode this set lacks where it is available, or "
           "accumulates more uncertainty than its passages allow (try a larger mode set, e.g. "
           "TEST4)";
  }

  const PlanningContext& context_;
  const PlannerOptions& options_;
  ModeSet modes_;
  const LatticeGeometry& g_;
  internal::EdgeEvaluator<N> evaluator_;
  const CostToGo& cost_to_go_;
  std::array<Move, 26> moves_;
  StaticClearance statics_;
  Mat3 S_;
  double weight_;
  StateTable states_;
  internal::PagedVector<SearchLabel, 14> labels_;
  BeliefPool<N> beliefs_;
  OpenList open_;
  std::uint64_t generated_ = 0;
  std::uint64_t edges_evaluated_ = 0;
  std::uint64_t peak_bytes_ = 0;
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
  Search<N> search(context, options, result.modes, *table);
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
    case PlanReason::kReachedGoal: return "reached_goal";
    case PlanReason::kSearchExhausted: return "search_exhausted";
    case PlanReason::kEndpointOutsideMap: return "endpoint_outside_map";
    case PlanReason::kEndpointNotPosable: return "endpoint_not_posable";
    case PlanReason::kNoModes: return "no_modes";
    case PlanReason::kInvalidOptions: return "invalid_options";
    case PlanReason::kReevaluationFailed: return "reevaluation_failed";
    case PlanReason::kExpansionLimit: return "expansion_limit";
    case PlanReason::kTimeLimit: return "time_limit";
    case PlanReason::kMemoryLimit: return "memory_limit";
    case PlanReason::kInterrupted: return "interrupted";
    case PlanReason::kOutOfMemory: return "out_of_memory";
    case PlanReason::kNotRun: return "not_run";
    case PlanReason::kUnknown: return "unknown";
  }
  return "unknown";
}

PlanReason budget_reason(StopCause cause) {
  switch (cause) {
    case StopCause::kInterrupted: return PlanReason::kInterrupted;
    case StopCause::kTimeLimit: return PlanReason::kTimeLimit;
    case StopCause::kMemoryLimit: return PlanReason::kMemoryLimit;
    case StopCause::kNone: break;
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
    return make_error(ErrorCode::kInvalidInput,
                      "suboptimality must be a finite factor of at least 1, got " +
                          format_number(suboptimality));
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
