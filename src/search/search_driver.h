// Private to the search module: the one A* over the strategy graph (paper section V.E) behind
// both searches, the single-label search of planner.cc and the label-set searches of
// label_search.cc (docs/model.md sections 8a, 8b). The driver owns everything they share: the
// open list and its pops, the stop checks (search/budget.h), the lazy expansion of the 26 moves,
// the propagation of each move into the pairs of modes of its successor (with the move's
// guidance references, search/moves.h), the cost, finiteness and safety checks, the optional
// collision-risk bound of each edge, the goal, the outcome and its stats. What a search keeps at
// a state is its label store, the template parameter:
//
//   using Label;  // g, h, parent, node, navigation, guidance, closed (and risk with kLabelSets)
//   static constexpr bool kLabelSets;  // true: the risk limit applies (labels carry their risk),
//                                      // and a failed search is explained as the label search's
//   Store(std::size_t states, const PlannerOptions&);
//   Label& label(std::int32_t) (and const);
//   const StoredBelief<N>& belief(std::int32_t label) const;  // held while the label is needed
//   bool stale(const OpenEntry&) const;          // a popped label entry to skip
//   bool may_take(StateId, double g, std::int32_t parent) const;  // could a label of cost >= g
//                                                // from the label `parent` still enter?
//   bool refuses(StateId, const Candidate<N>&) const;  // would not take it for any risk at
//                                  // least candidate.risk (an existing label makes it unneeded,
//                                  // or a full state turns it away)
//   std::int32_t insert(StateId, const Candidate<N>&);   // its index (the root's: 0), or
//                                                        // kNoLabel if refused
//   void queued_move(std::int32_t), expanded(std::int32_t), relaxed_move(std::int32_t);
//                      // a label's lazy moves: queued, its expansion done, one move relaxed
//   std::size_t bytes() const;  void fill_stats(PlanStats&) const;
//
// The single-label store (one label per state, the cheapest; beliefs pooled while on the
// frontier) is the paper's search; the label-set store keeps every non-dominated label of a
// state (search kPareto) or one label per state whose edges respect a risk limit.
#pragma once

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "budget.h"
#include "corridor/search/cost_to_go.h"
#include "corridor/search/edge_evaluator.h"
#include "corridor/search/risk.h"
#include "edge_risk.h"
#include "format.h"
#include "moves.h"
#include "open_list.h"
#include "paged_storage.h"

namespace corridor::internal {

constexpr std::int32_t kNoLabel = -1;

// Search state id: node, navigation mode and guidance mode of the edge into it, and back.
inline StateId state_id(NodeId node, NavigationMode nav, GuidanceMode guid) {
  return (StateId(node) * kNavigationModeCount + StateId(nav)) * kGuidanceModeCount + StateId(guid);
}
inline NodeId node_of(StateId state) {
  return NodeId(state / (StateId(kNavigationModeCount) * StateId(kGuidanceModeCount)));
}
inline NavigationMode navigation_of(StateId state) {
  return NavigationMode((state / kGuidanceModeCount) % kNavigationModeCount);
}
inline GuidanceMode guidance_of(StateId state) { return GuidanceMode(state % kGuidanceModeCount); }
inline std::size_t state_count(const LatticeGeometry& g) {
  return g.node_count() * kNavigationModeCount * kGuidanceModeCount;
}

// A label's belief and the augmented ellipsoid of its E.
template <int N>
struct StoredBelief {
  Belief<N> belief;
  Mat3 shape = Mat3::Zero();
};

// An edge that passed every check, offered to the store for its state.
template <int N>
struct Candidate {
  std::int32_t parent;
  NodeId node;
  NavigationMode navigation;
  GuidanceMode guidance;
  double g;
  double h;
  double risk;  // accumulated collision-probability bound (0 without a risk limit)
  const Belief<N>& belief;
  const Mat3& shape;
};

// Writes a candidate over a label (the fields every store's labels have) and its belief.
template <int N, class Label>
void write_label(const Candidate<N>& candidate, Label& label, StoredBelief<N>& slot) {
  slot.belief = candidate.belief;
  slot.shape = candidate.shape;
  label.g = candidate.g;
  label.h = candidate.h;
  label.parent = candidate.parent;
  label.node = candidate.node;
  label.navigation = candidate.navigation;
  label.guidance = candidate.guidance;
  label.closed = false;
}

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
  PagedTable<std::uint64_t, 12> bits_;
};

template <int N, class Store>
class SearchDriver {
 public:
  SearchDriver(const PlanningContext& context, const PlannerOptions& options, const ModeSet& modes,
               const CostToGo& cost_to_go)
      : context_(context),
        options_(options),
        modes_(modes),
        g_(context.geometry()),
        evaluator_(context, options.execution_model),
        cost_to_go_(cost_to_go),
        moves_(lattice_moves(g_, context.cost, evaluator_.safety_shape_matrix())),
        statics_(context, evaluator_.safety_shape_matrix()),
        S_(evaluator_.safety_shape_matrix()),
        weight_(options.suboptimality),
        store_(state_count(g_), options),
        open_(open_bucket_width()) {
    if constexpr (Store::kLabelSets) {
      if (options.risk) risk_.emplace(context);
    }
  }

  // Runs the search from start to goal; fills `result` with status, reason, path and stats.
  void run(NodeId start, NodeId goal, SearchResult& result) {
    const auto t0 = std::chrono::steady_clock::now();
    goal_position_ = g_.position(goal);

    const Belief<N> root_belief = evaluator_.initial_belief();
    const Mat3 root_shape = evaluator_.shape(root_belief);
    const double root_h = heuristic(start, g_.position(start));
    const auto root_navigation = NavigationMode::kIns;
    const auto root_guidance = GuidanceMode::kWaypoint;
    const StateId root_state = state_id(start, root_navigation, root_guidance);
    const std::int32_t root =
        store_.insert(root_state, {kNoLabel, start, root_navigation, root_guidance, 0.0, root_h,
                                   0.0, root_belief, root_shape});
    open_.push({key(0.0, root_h), root_h, 0.0, root_state, root, -1});

    std::int32_t reached_goal = kNoLabel;
    std::int32_t closest = root;
    std::optional<PlanReason> budget;
    std::uint64_t expansions = 0;
    double key_reached = 0.0;
    while (!open_.empty()) {
      const OpenEntry top = open_.pop();
      key_reached = std::max(key_reached, top.f);
      if (top.move >= 0) {
        relax(top);
        continue;
      }
      if (store_.stale(top)) continue;
      auto& label = store_.label(top.label);
      label.closed = true;
      if (label.h < store_.label(closest).h) closest = top.label;
      if (label.node == goal) {
        reached_goal = top.label;
        break;
      }
      if ((budget = check_budget(expansions, t0))) break;
      if ((++expansions & 4095) == 0 && options_.progress) {
        const std::chrono::duration<double> elapsed = std::chrono::steady_clock::now() - t0;
        options_.progress({"search", 0, 0, expansions, elapsed.count()});
      }
      expand(top.label);
      store_.expanded(top.label);
      peak_bytes_ = std::max(peak_bytes_, bytes_in_use());
    }

    result.key_reached = key_reached;
    result.stats.expanded = expansions;
    result.stats.generated = generated_;
    result.stats.edges_evaluated = edges_evaluated_;
    result.stats.peak_bytes = peak_bytes_;
    result.stats.suboptimality = weight_;
    result.stats.search = std::string(to_string(options_.search));
    result.stats.risk_limit = options_.risk;
    store_.fill_stats(result.stats);
    result.stats.time_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();

    if (reached_goal != kNoLabel) {
      result.status = PlanStatus::kFound;
      result.reason = PlanReason::kReachedGoal;
      result.path = trace(reached_goal);
      if constexpr (Store::kLabelSets) result.stats.risk_bound = store_.label(reached_goal).risk;
      return;
    }
    const auto& near = store_.label(closest);
    const std::string approach =
        "the closest state reached is node " + format_index(g_.index(near.node)) + ", " +
        format_number((g_.position(near.node) - goal_position_).norm()) + " m from the goal";
    if (budget) {
      result.status = PlanStatus::kBudgetExceeded;
      result.reason = *budget;
      result.message = budget_words(*budget, options_) + " after " + std::to_string(expansions) +
                       " expansions; " + approach + " (the raw path below leads there)";
      result.path = trace(closest);
      return;
    }
    result.status = PlanStatus::kNoPath;
    result.reason = PlanReason::kSearchExhausted;
    if constexpr (Store::kLabelSets) {
      result.message = unreachable_within_limits(start) + "; " + std::to_string(expansions) +
                       " labels expanded, " + approach;
    } else {
      result.message = diagnose(start, goal) + "; " + std::to_string(expansions) +
                       " states expanded, " + approach;
    }
  }

 private:
  // The states of a node, one per pair of modes available there in this run.
  using StateList = std::array<StateId, std::size_t(kNavigationModeCount) * kGuidanceModeCount>;

  // Both bounds are admissible and consistent, so is their maximum; the table is the tighter
  // one wherever obstacles force a detour.
  double heuristic(NodeId node, const Vec3& position) const {
    return std::max(context_.cost.heuristic(position, goal_position_), cost_to_go_.at(node));
  }

  // The open list's key: f = g + w h (w = 1: A*; 1 * h == h exactly, so the exact search's keys
  // are bit for bit those of g + h). The lazy-move argument holds for any w: a move's floor and
  // its successor's label share the node's h, so a cheaper floor still has a smaller key.
  double key(double g, double h) const { return g + weight_ * h; }

  std::optional<PlanReason> check_budget(std::uint64_t expansions,
                                         std::chrono::steady_clock::time_point t0) const {
    return search_budget_exceeded(options_, expansions, t0, [&] { return bytes_in_use(); });
  }

  // An eighth of the cheapest edge's floor: the f of a successor lies a few buckets ahead of its
  // parent's. Only speed depends on it, never the order of the entries.
  double open_bucket_width() const {
    double cheapest = std::numeric_limits<double>::infinity();
    for (const LatticeMove& move : moves_) cheapest = std::min(cheapest, move.min_cost);
    return cheapest / 8.0;
  }

  std::uint64_t bytes_in_use() const {
    return store_.bytes() + open_.bytes() + statics_.bytes() + evaluator_.cache_bytes() +
           planes_into_.bytes();
  }

  bool bounds_risk() const {
    if constexpr (Store::kLabelSets) {
      return risk_.has_value();
    } else {
      return false;
    }
  }

  // The states of `node` that the store would still let a label of cost g from the label
  // `parent` enter, at most `limit` of them (1 asks whether there is any); returns how many were
  // written to `out`.
  int open_states(NodeId node, double g, std::int32_t parent, StateList& out,
                  int limit = int(std::tuple_size_v<StateList>)) const {
    const std::uint8_t navigation = context_.availability.navigation_mask(node) & modes_.navigation;
    int count = 0;
    for (int nav = 0; nav < kNavigationModeCount; ++nav) {
      if ((navigation & (1u << nav)) == 0) continue;
      for (int guid = 0; guid < kGuidanceModeCount; ++guid) {
        if (!modes_.has(GuidanceMode(guid))) continue;
        const StateId state = state_id(node, NavigationMode(nav), GuidanceMode(guid));
        if (!store_.may_take(state, g, parent)) continue;
        out[std::size_t(count++)] = state;
        if (count == limit) return count;
      }
    }
    return count;
  }

  // Lazy edge evaluation: expanding a label only queues its moves, each keyed by the floor of its
  // edges' cost (the cost ending in S alone, which no belief undercuts). A move's edges are
  // propagated when its entry is popped, for the states that can still take a label; any edge
  // that could improve a state has a floor below that label's key, so it is popped, and relaxed,
  // before the state closes: the labels are those of eager evaluation, for fewer propagations
  // and a smaller open list.
  void expand(std::int32_t from_label) {
    const auto& from = store_.label(from_label);
    const double from_g = from.g;
    const NodeId from_node = from.node;
    const Mat3& from_shape = store_.belief(from_label).shape;
    const NodeIndex a = g_.index(from_node);
    const Vec3 pa = g_.position(a);
    for_each_neighbour(g_, a, moves_, [&](int m, NodeId nb) {
      if (context_.map.occupied(nb) || !statics_.edge_clear(from_node, m, nb)) return;
      const Vec3 pb = pa + moves_[std::size_t(m)].delta_m;
      const double h = heuristic(nb, pb);
      if (!std::isfinite(h)) return;  // the goal cannot be reached from there even with S alone
      // No belief makes the edge cheaper than the one ending in S alone (the cost is monotone in
      // both shapes and every augmented ellipsoid contains S).
      const double g_floor = from_g + context_.cost.edge_cost(pa, from_shape, pb, S_);
      if (g_floor + h >= options_.cost_bound) return;  // no cheaper plan than the incumbent's
      StateList first;
      if (open_states(nb, g_floor, from_label, first, 1) == 0) return;
      store_.queued_move(from_label);
      open_.push({key(g_floor, h), h, g_floor, state_id(nb, NavigationMode(0), GuidanceMode(0)),
                  from_label, std::int8_t(m)});
    });
  }

  // Propagates the edges of the lazy move `entry` into every state of its successor that can
  // still take a label; each traversable edge the store takes becomes a label, queued.
  void relax(const OpenEntry& entry) {
    relax_states(entry);
    // The parent's belief is held until its last lazy move is done, here.
    store_.relaxed_move(entry.label);
  }

  void relax_states(const OpenEntry& entry) {
    const NodeId nb = node_of(entry.state);
    StateList states;
    const int count = open_states(nb, entry.g, entry.label, states);
    if (count == 0) return;
    const auto& parent = store_.label(entry.label);
    const double from_g = parent.g;
    const NodeId from_node = parent.node;
    // Pages never move, and the parent's belief is held while this runs.
    const StoredBelief<N>& from = store_.belief(entry.label);
    const Vec3 pa = g_.position(from_node);
    const Vec3 pb = pa + moves_[std::size_t(static_cast<unsigned char>(entry.move))].delta_m;
    // Once per move and mode, and only when a state of that mode is relaxed.
    MoveReferences references(context_.availability, g_, pa, nb);
    // The faces of the edge into the parent (the risk bound's entry term) and of this move's
    // edge: the same for every state of the move (geometry alone), found at the first edge that
    // needs them.
    const EdgePlanes* previous = nullptr;
    std::optional<EdgePlanes> faces;
    // Each state is relaxed once here, so whether it can take a label was settled above.
    for (int k = 0; k < count; ++k) {
      const StateId state = states[std::size_t(k)];
      const NavigationMode nav = navigation_of(state);
      const GuidanceMode guid = guidance_of(state);
      const std::optional<GuidanceReference>* found =
          references.find(guid, evaluator_.needs_reference(guid));
      if (found == nullptr) continue;
      const std::optional<GuidanceReference>& reference = *found;
      Belief<N> belief = from.belief;
      ++edges_evaluated_;
      evaluator_.propagate_along(from_node, nb, nav, guid, reference, belief);
      const Mat3 shape = evaluator_.shape(belief);
      // The cost first: most edges that get this far do not improve their state (the floor is
      // about 20 % below their cost), and the safety tests cost several times more.
      const double g = from_g + context_.cost.edge_cost(pa, from.shape, pb, shape);
      // Not finite: an overflow, never an edge to fly (finite_belief says why).
      if (!std::isfinite(g) || !finite_belief(belief)) continue;
      if (g + entry.h >= options_.cost_bound) continue;
      Candidate<N> candidate{entry.label, nb, nav, guid, g, entry.h, 0.0, belief, shape};
      // Whether the store takes it is settled before the safety tests and the risk bound, which
      // cost more, for the least risk the candidate can have: its parent's (an edge's bound is
      // never negative), 0 without a risk limit.
      if constexpr (Store::kLabelSets) candidate.risk = parent.risk;
      if (store_.refuses(state, candidate)) continue;
      if (!context_.safety.posable(pb, shape)) continue;
      if (!context_.safety.sweep_clear(pa, from.shape, pb, shape)) continue;
      if constexpr (Store::kLabelSets) {
        if (risk_) {
          if (!faces) {
            previous = planes_into(entry.label, pa);
            faces = risk_->bound().planes(pa, pb);
          }
          // The entry terms are owed before any sub-step: an edge they already carry past the
          // limit is not flown (most traced edges end above it).
          EdgeEntryTerms entries;
          const double least = parent.risk + risk_->bound().entry_bound(pa, pb, from.belief.E,
                                                                        previous, *faces, &entries);
          if (!(least <= *options_.risk)) continue;
          candidate.risk = parent.risk + edge_risk(from, from_node, nb, nav, guid, reference, pa,
                                                   pb, previous, *faces, entries);
          if (!(candidate.risk <= *options_.risk)) continue;
          if (store_.refuses(state, candidate)) continue;  // now with its own risk
        }
      }
      const std::int32_t index = store_.insert(state, candidate);
      if (index == kNoLabel) continue;
      ++generated_;
      open_.push({key(g, entry.h), entry.h, g, state, index, -1});
    }
  }

  // The faces of the edge into a label's node (the entry term of search/risk.h), from its
  // geometry: computed at the label's first relaxed move and kept for its others; none (nullptr)
  // for the root.
  const EdgePlanes* planes_into(std::int32_t label, const Vec3& position) {
    const std::int32_t parent = store_.label(label).parent;
    if (parent == kNoLabel) return nullptr;
    while (planes_into_.size() <= std::size_t(label)) planes_into_.emplace_back();
    std::optional<EdgePlanes>& known = planes_into_[std::size_t(label)];
    if (!known) known = risk_->bound().planes(g_.position(store_.label(parent).node), position);
    return &*known;
  }

  // The edge's collision bound from its traced sub-steps (a traced copy: the label's belief is
  // the untraced one that evaluate_path reproduces bit for bit).
  double edge_risk(const StoredBelief<N>& from, NodeId from_node, NodeId nb, NavigationMode nav,
                   GuidanceMode guid, const std::optional<GuidanceReference>& reference,
                   const Vec3& pa, const Vec3& pb, const EdgePlanes* previous,
                   const EdgePlanes& faces, const EdgeEntryTerms& entries) {
    return *risk_->edge(
        pa, pb, from.belief,
        [&](Belief<N>& traced, std::vector<Belief<N>>* sub_steps) {
          evaluator_.propagate_along(from_node, nb, nav, guid, reference, traced, sub_steps);
          return true;
        },
        previous, nullptr, &faces, &entries);
  }

  std::vector<PathStep> trace(std::int32_t label) const {
    std::vector<PathStep> steps;
    for (std::int32_t l = label; l != kNoLabel; l = store_.label(l).parent) {
      const auto& x = store_.label(l);
      steps.push_back({g_.index(x.node), x.navigation, x.guidance});
    }
    std::reverse(steps.begin(), steps.end());
    return steps;
  }

  // Why the single-label search found nothing, in words a user can act on.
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
      for_each_neighbour(g_, a, moves_, [&](int m, NodeId nb) {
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
    return "the goal is unreachable with modes " + modes_.name + kNeedsMoreModes;
  }

  static constexpr const char* kNeedsMoreModes =
      ": every route either needs a mode this set lacks where it is available, or accumulates "
      "more uncertainty than its passages allow (try a larger mode set, e.g. TEST4)";

  // Why the label search found nothing, the risk limit included.
  std::string unreachable_within_limits(NodeId start) {
    std::string message = "the goal is unreachable with modes " + modes_.name;
    if (!risk_) return message + kNeedsMoreModes;
    message += " within the risk limit " + format_probability(*options_.risk);
    // The start belief alone: no flight from it can have a smaller bound.
    const Mat6& start_E = store_.belief(0).belief.E;
    const std::array<Mat6, 2> at_start{start_E, start_E};
    const Vec3 p0 = g_.position(start);
    const double start_risk = risk_->bound().edge(p0, p0, 0.0, at_start, nullptr);
    if (start_risk > *options_.risk) {
      return message +
             ": the initial belief at the start alone has a collision-probability bound of " +
             format_probability(start_risk) +
             " (the start's height and initial_position_std set this floor)";
    }
    return message +
           ": every route either accumulates more uncertainty than its passages allow or a "
           "collision-probability bound above the limit (try a larger limit or mode set)";
  }

  const PlanningContext& context_;
  const PlannerOptions& options_;
  ModeSet modes_;
  const LatticeGeometry& g_;
  EdgeEvaluator<N> evaluator_;
  const CostToGo& cost_to_go_;
  std::array<LatticeMove, kLatticeMoveCount> moves_;
  StaticClearance statics_;
  Mat3 S_;
  double weight_;
  Vec3 goal_position_ = Vec3::Zero();
  Store store_;
  OpenList open_;
  std::optional<TracedEdgeRisk<N>> risk_;  // with a risk limit (label sets only)
  PagedVector<std::optional<EdgePlanes>, 12> planes_into_;  // per label, with a risk limit
  std::uint64_t generated_ = 0;
  std::uint64_t edges_evaluated_ = 0;
  std::uint64_t peak_bytes_ = 0;
};

}  // namespace corridor::internal
