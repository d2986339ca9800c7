#include "label_search.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <vector>

#include "budget.h"
#include "corridor/search/edge_evaluator.h"
#include "corridor/search/risk.h"
#include "format.h"
#include "moves.h"
#include "open_list.h"
#include "paged_storage.h"

namespace corridor::internal {

namespace {

constexpr std::int32_t kNoLabel = -1;

std::string format_probability(double p) {
  std::array<char, 32> text{};
  std::snprintf(text.data(), text.size(), "%.3g", p);
  return text.data();
}

// The part of a label every pop and dominance test reads; its belief is at the same index of
// the belief store (kept for the whole search: a closed label still dominates newcomers).
struct MultiLabel {
  double g = 0.0;
  double h = 0.0;
  double risk = 0.0;  // accumulated collision-probability bound (0 without a risk limit)
  std::int32_t parent = kNoLabel;
  std::int32_t next = kNoLabel;  // the next live label of the same state
  NodeId node = 0;
  NavigationMode navigation = NavigationMode::kIns;
  GuidanceMode guidance = GuidanceMode::kWaypoint;
  bool closed = false;
  bool dead = false;  // dominated before it was expanded: its open entry is skipped
};

template <int N>
struct StoredBelief {
  Belief<N> belief;
  Mat3 shape = Mat3::Zero();
};

// Whether B - A is positive semidefinite within kDominanceTolerance of the larger entry, for the
// joint covariance [P C^T; C E] of [x~; e] (P, E and their coupling; C = 0 under kPaper).
template <int N>
bool covariance_no_larger(const Belief<N>& A, const Belief<N>& B, double b_scale = 1.0) {
  using Joint = Eigen::Matrix<double, 6 + N, 6 + N>;
  const double scale = std::max({A.P.cwiseAbs().maxCoeff(), B.P.cwiseAbs().maxCoeff(),
                                 A.E.cwiseAbs().maxCoeff(), B.E.cwiseAbs().maxCoeff()});
  const double slack = kDominanceTolerance * scale;
  // Necessary conditions first: a diagonal entry of B - A below -slack fails at once.
  const double k = b_scale;
  if (((k * B.P.diagonal() - A.P.diagonal()).array() < -slack).any()) return false;
  if (((k * B.E.diagonal() - A.E.diagonal()).array() < -slack).any()) return false;
  Joint D;
  D.template topLeftCorner<N, N>() = k * B.P - A.P;
  D.template bottomLeftCorner<6, N>() = k * B.C - A.C;
  D.template topRightCorner<N, 6>() = (k * B.C - A.C).transpose();
  D.template bottomRightCorner<6, 6>() = k * B.E - A.E;
  D.diagonal().array() += slack;
  const Eigen::LLT<Joint> cholesky(D);
  return cholesky.info() == Eigen::Success;
}

template <int N>
class LabelSearch {
 public:
  LabelSearch(const PlanningContext& context, const PlannerOptions& options, const ModeSet& modes,
              const CostToGo& cost_to_go)
      : context_(context),
        options_(options),
        modes_(modes),
        g_(context.geometry()),
        evaluator_(context, options.execution_model),
        cost_to_go_(cost_to_go),
        moves_(lattice_moves(g_, context.cost, evaluator_.safety_shape_matrix())),
        S_(evaluator_.safety_shape_matrix()),
        pareto_(options.search == SearchKind::kPareto),
        epsilon_(options.pareto_epsilon),
        cap_(options.pareto_max_labels),
        weight_(options.suboptimality),
        heads_(g_.node_count() * kNavigationModeCount * kGuidanceModeCount, kNoLabel),
        open_(open_bucket_width()) {
    if (options.risk) risk_.emplace(context);
  }

  void run(NodeId start, NodeId goal, SearchResult& result) {
    const auto t0 = std::chrono::steady_clock::now();
    goal_position_ = g_.position(goal);
    MultiLabel& root = labels_.emplace_back();
    StoredBelief<N>& root_belief = beliefs_.emplace_back();
    root_belief.belief = evaluator_.initial_belief();
    root_belief.shape = evaluator_.shape(root_belief.belief);
    root.node = start;
    root.h = heuristic(start, g_.position(start));
    const StateId root_state = state_id(start, root.navigation, root.guidance);
    heads_.set(root_state, 0);
    open_.push({key(0.0, root.h), root.h, 0.0, root_state, 0, -1});

    std::int32_t reached_goal = kNoLabel;
    std::int32_t closest = 0;
    std::optional<PlanReason> budget;
    std::uint64_t expansions = 0;
    while (!open_.empty()) {
      const OpenEntry top = open_.pop();
      if (top.move >= 0) {
        relax_move(top);
        continue;
      }
      MultiLabel& label = labels_[std::size_t(top.label)];
      if (label.closed || label.dead) continue;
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
      expand(top.label);
      peak_bytes_ = std::max(peak_bytes_, bytes_in_use());
    }

    result.stats.expanded = expansions;
    result.stats.generated = generated_;
    result.stats.edges_evaluated = edges_evaluated_;
    result.stats.peak_bytes = peak_bytes_;
    result.stats.suboptimality = weight_;
    result.stats.search = std::string(to_string(options_.search));
    result.stats.labels = labels_.size();
    result.stats.max_labels_per_state = max_per_state_;
    result.stats.risk_limit = options_.risk;
    result.stats.time_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();

    if (reached_goal != kNoLabel) {
      result.status = PlanStatus::kFound;
      result.reason = PlanReason::kReachedGoal;
      result.path = trace(reached_goal);
      result.stats.risk_bound = labels_[std::size_t(reached_goal)].risk;
      return;
    }
    const MultiLabel& near = labels_[std::size_t(closest)];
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
    result.message = "the goal is unreachable with modes " + modes_.name;
    if (options_.risk) {
      result.message += " within the risk limit " + format_probability(*options_.risk);
      // The start belief alone: no flight from it can have a smaller bound.
      const std::array<Mat6, 2> at_start{beliefs_[0].belief.E, beliefs_[0].belief.E};
      const Vec3 p0 = g_.position(start);
      const double start_risk = risk_->edge(p0, p0, 0.0, at_start, nullptr);
      if (start_risk > *options_.risk) {
        result.message +=
            ": the initial belief at the start alone has a collision-probability "
            "bound of " +
            format_probability(start_risk) +
            " (the start's height and initial_position_std set this floor)";
      } else {
        result.message +=
            ": every route either accumulates more uncertainty than its passages allow or a "
            "collision-probability bound above the limit (try a larger limit or mode set)";
      }
    } else {
      result.message +=
          ": every route either needs a mode this set lacks where it is available, or "
          "accumulates more uncertainty than its passages allow (try a larger mode set, e.g. "
          "TEST4)";
    }
    result.message += "; " + std::to_string(expansions) + " labels expanded, " + approach;
  }

 private:
  static StateId state_id(NodeId node, NavigationMode nav, GuidanceMode guid) {
    return (StateId(node) * kNavigationModeCount + StateId(nav)) * kGuidanceModeCount +
           StateId(guid);
  }

  double heuristic(NodeId node, const Vec3& position) const {
    return std::max(context_.cost.heuristic(position, goal_position_), cost_to_go_.at(node));
  }
  double key(double g, double h) const { return g + weight_ * h; }

  double open_bucket_width() const {
    double cheapest = std::numeric_limits<double>::infinity();
    for (const LatticeMove& move : moves_) cheapest = std::min(cheapest, move.min_cost);
    return cheapest / 8.0;
  }

  std::uint64_t bytes_in_use() const {
    return labels_.bytes() + beliefs_.bytes() + open_.bytes() + heads_.bytes() +
           evaluator_.cache_bytes();
  }

  std::optional<PlanReason> check_budget(std::uint64_t expansions,
                                         std::chrono::steady_clock::time_point t0) const {
    return search_budget_exceeded(options_, expansions, t0, [&] { return bytes_in_use(); });
  }

  // Whether the existing label x makes a candidate (g, risk, belief) unnecessary.
  bool covers(std::int32_t x, double g, double risk, const Belief<N>& belief) const {
    const MultiLabel& old = labels_[std::size_t(x)];
    if (!pareto_) return old.closed || old.g <= g;
    if (old.g > g * (1.0 + epsilon_) || old.risk > risk) return false;
    return covariance_no_larger(beliefs_[std::size_t(x)].belief, belief, 1.0 + epsilon_);
  }
  // Whether the candidate makes the existing label x unnecessary (then x leaves the state).
  bool covered_by_candidate(std::int32_t x, double g, double risk, const Belief<N>& belief) const {
    const MultiLabel& old = labels_[std::size_t(x)];
    if (!pareto_) return true;  // the candidate passed covers(): it is cheaper and x is open
    if (g > old.g * (1.0 + epsilon_) || risk > old.risk) return false;
    return covariance_no_larger(belief, beliefs_[std::size_t(x)].belief, 1.0 + epsilon_);
  }
  bool dominated(StateId state, double g, double risk, const Belief<N>& belief) const {
    for (std::int32_t x = heads_.get(state); x != kNoLabel; x = labels_[std::size_t(x)].next) {
      if (covers(x, g, risk, belief)) return true;
    }
    return false;
  }

  // Stores the candidate as a label of `state`, unlinking the labels it makes unnecessary.
  void insert(StateId state, std::int32_t parent, NodeId node, NavigationMode nav,
              GuidanceMode guid, double g, double h, double risk, const Belief<N>& belief,
              const Mat3& shape) {
    std::int32_t* link = &heads_.at(state);
    std::uint64_t kept = 0, removed = 0;
    while (*link != kNoLabel) {
      MultiLabel& old = labels_[std::size_t(*link)];
      if (covered_by_candidate(*link, g, risk, belief)) {
        old.dead = !old.closed;
        *link = old.next;
        ++removed;
      } else {
        ++kept;
        link = &old.next;
      }
    }
    if (pareto_ && cap_ > 0 && removed == 0 && kept >= cap_) {
      ++capped_;
      return;
    }
    const auto index = std::int32_t(labels_.size());
    MultiLabel& label = labels_.emplace_back();
    StoredBelief<N>& stored = beliefs_.emplace_back();
    stored.belief = belief;
    stored.shape = shape;
    label.g = g;
    label.h = h;
    label.risk = risk;
    label.parent = parent;
    label.node = node;
    label.navigation = nav;
    label.guidance = guid;
    label.next = heads_.get(state);
    heads_.set(state, index);
    max_per_state_ = std::max(max_per_state_, kept + 1);
    ++generated_;
    open_.push({key(g, h), h, g, state, index, -1});
  }

  // Lazy expansion, as planner.cc: a move is queued keyed by the floor of its edges' cost (the
  // cost ending in S alone) and its edges are propagated only when it is popped, so moves past
  // the goal's f are never evaluated. With several labels per state a floor cannot rule a state
  // out (a costlier label may have the smaller covariance), except for the single-label store.
  void expand(std::int32_t from_label) {
    const MultiLabel& from = labels_[std::size_t(from_label)];
    const Mat3& from_shape = beliefs_[std::size_t(from_label)].shape;
    const NodeIndex a = g_.index(from.node);
    const Vec3 pa = g_.position(a);
    for_each_neighbour(g_, a, moves_, [&](int m, NodeId nb) {
      if (context_.map.occupied(nb)) return;
      const Vec3 pb = pa + moves_[std::size_t(m)].delta_m;
      const double h = heuristic(nb, pb);
      if (!std::isfinite(h)) return;
      // Blocked with S alone: blocked for every belief.
      if (!context_.safety.posable(pb, S_) || !context_.safety.sweep_clear(pa, S_, pb, S_)) {
        return;
      }
      const double g_floor = from.g + context_.cost.edge_cost(pa, from_shape, pb, S_);
      if (!pareto_ && !improvable(nb, g_floor)) return;
      open_.push({key(g_floor, h), h, g_floor, state_id(nb, NavigationMode(0), GuidanceMode(0)),
                  from_label, std::int8_t(m)});
    });
  }

  // Single-label store: whether some state of `node` could still take a label of cost g.
  bool improvable(NodeId node, double g) const {
    const std::uint8_t navigation = context_.availability.navigation_mask(node) & modes_.navigation;
    for (int n = 0; n < kNavigationModeCount; ++n) {
      if ((navigation & (1u << n)) == 0) continue;
      for (int gm = 0; gm < kGuidanceModeCount; ++gm) {
        if (!modes_.has(GuidanceMode(gm))) continue;
        const std::int32_t x = heads_.get(state_id(node, NavigationMode(n), GuidanceMode(gm)));
        if (x == kNoLabel) return true;
        const MultiLabel& old = labels_[std::size_t(x)];
        if (!old.closed && old.g > g) return true;
      }
    }
    return false;
  }

  // A popped lazy move: every pair of modes of its successor is propagated and checked now.
  void relax_move(const OpenEntry& entry) {
    const std::int32_t from_label = entry.label;
    const MultiLabel& from = labels_[std::size_t(from_label)];
    const NodeId from_node = from.node;
    const double from_g = from.g, from_risk = from.risk;
    // Pages never move: the reference stays valid while labels are appended.
    const StoredBelief<N>& from_stored = beliefs_[std::size_t(from_label)];
    const Vec3 pa = g_.position(from_node);
    const NodeId nb = NodeId(entry.state / (StateId(kNavigationModeCount) * kGuidanceModeCount));
    const Vec3 pb = pa + moves_[std::size_t(static_cast<unsigned char>(entry.move))].delta_m;
    const double h = entry.h;
    MoveReferences references(context_.availability, g_, pa, nb);
    const std::uint8_t navigation = context_.availability.navigation_mask(nb) & modes_.navigation;
    for (int n = 0; n < kNavigationModeCount; ++n) {
      if ((navigation & (1u << n)) == 0) continue;
      for (int gm = 0; gm < kGuidanceModeCount; ++gm) {
        if (!modes_.has(GuidanceMode(gm))) continue;
        const auto nav = NavigationMode(n);
        const auto guid = GuidanceMode(gm);
        if (!pareto_ && !can_take(state_id(nb, nav, guid), entry.g)) continue;
        const std::optional<GuidanceReference>* reference =
            references.find(guid, evaluator_.needs_reference(guid));
        if (reference == nullptr) continue;
        relax(from_label, from_node, from_g, from_risk, from_stored, pa, nb, pb, h, nav, guid,
              *reference);
      }
    }
  }
  bool can_take(StateId state, double g) const {
    const std::int32_t x = heads_.get(state);
    if (x == kNoLabel) return true;
    const MultiLabel& old = labels_[std::size_t(x)];
    return !old.closed && old.g > g;
  }

  void relax(std::int32_t from_label, NodeId from_node, double from_g, double from_risk,
             const StoredBelief<N>& from, const Vec3& pa, NodeId nb, const Vec3& pb, double h,
             NavigationMode nav, GuidanceMode guid,
             const std::optional<GuidanceReference>& reference) {
    const StateId state = state_id(nb, nav, guid);
    Belief<N> belief = from.belief;
    ++edges_evaluated_;
    evaluator_.propagate_along(from_node, nb, nav, guid, reference, belief);
    const Mat3 shape = evaluator_.shape(belief);
    const double g = from_g + context_.cost.edge_cost(pa, from.shape, pb, shape);
    if (!std::isfinite(g) || !finite_belief(belief)) return;
    // Without a risk limit every candidate's risk is 0: dominance can be settled before the
    // safety tests, which cost more.
    if (!risk_ && dominated(state, g, 0.0, belief)) return;
    if (!context_.safety.posable(pb, shape)) return;
    if (!context_.safety.sweep_clear(pa, from.shape, pb, shape)) return;
    double risk = 0.0;
    if (risk_) {
      risk = from_risk + edge_risk(from_label, from, from_node, nb, nav, guid, reference, pa, pb);
      if (!(risk <= *options_.risk)) return;
      if (dominated(state, g, risk, belief)) return;
    }
    insert(state, from_label, nb, nav, guid, g, h, risk, belief, shape);
  }

  // The edge's collision bound from its traced sub-steps (a traced copy: the label's belief is
  // the untraced one that evaluate_path reproduces bit for bit); the faces of the edge into the
  // parent are recomputed from its geometry (the entry term of search/risk.h).
  double edge_risk(std::int32_t from_label, const StoredBelief<N>& from, NodeId from_node,
                   NodeId nb, NavigationMode nav, GuidanceMode guid,
                   const std::optional<GuidanceReference>& reference, const Vec3& pa, const Vec3& pb) {
    Belief<N> traced = from.belief;
    trace_.clear();
    evaluator_.propagate_along(from_node, nb, nav, guid, reference, traced, &trace_);
    samples_.clear();
    samples_.push_back(from.belief.E);
    for (const Belief<N>& sub : trace_) samples_.push_back(sub.E);
    if (trace_.empty()) samples_.push_back(samples_.front());
    const std::int32_t grandparent = labels_[std::size_t(from_label)].parent;
    std::optional<EdgePlanes> previous;
    if (grandparent != kNoLabel) {
      previous = risk_->planes(g_.position(labels_[std::size_t(grandparent)].node), pa);
    }
    const double duration = (pb - pa).norm() / context_.scenario.vehicle.speed;
    return risk_->edge(pa, pb, duration, samples_, previous ? &*previous : nullptr);
  }

  std::vector<PathStep> trace(std::int32_t label) const {
    std::vector<PathStep> steps;
    for (std::int32_t l = label; l != kNoLabel; l = labels_[std::size_t(l)].parent) {
      const MultiLabel& x = labels_[std::size_t(l)];
      steps.push_back({g_.index(x.node), x.navigation, x.guidance});
    }
    std::reverse(steps.begin(), steps.end());
    return steps;
  }

  const PlanningContext& context_;
  const PlannerOptions& options_;
  ModeSet modes_;
  const LatticeGeometry& g_;
  EdgeEvaluator<N> evaluator_;
  const CostToGo& cost_to_go_;
  std::array<LatticeMove, 26> moves_;
  Mat3 S_;
  bool pareto_;
  double epsilon_;
  std::uint64_t cap_;
  std::uint64_t capped_ = 0;  // non-dominated labels refused by the cap
  double weight_;
  std::optional<CollisionRiskBound> risk_;
  Vec3 goal_position_ = Vec3::Zero();
  PagedTable<std::int32_t, 15> heads_;  // state -> its newest live label
  PagedVector<MultiLabel, 14> labels_;
  PagedVector<StoredBelief<N>, 10> beliefs_;
  OpenList open_;
  std::vector<Belief<N>> trace_;
  std::vector<Mat6> samples_;
  std::uint64_t generated_ = 0;
  std::uint64_t edges_evaluated_ = 0;
  std::uint64_t peak_bytes_ = 0;
  std::uint64_t max_per_state_ = 1;
};

}  // namespace

template <int N>
void run_label_search(const PlanningContext& context, const PlannerOptions& options,
                      const ModeSet& modes, const CostToGo& cost_to_go, NodeId start, NodeId goal,
                      SearchResult& result) {
  LabelSearch<N> search(context, options, modes, cost_to_go);
  search.run(start, goal, result);
}

template void run_label_search<6>(const PlanningContext&, const PlannerOptions&, const ModeSet&,
                                  const CostToGo&, NodeId, NodeId, SearchResult&);
template void run_label_search<9>(const PlanningContext&, const PlannerOptions&, const ModeSet&,
                                  const CostToGo&, NodeId, NodeId, SearchResult&);

}  // namespace corridor::internal
