#include "label_search.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cstdint>
#include <limits>
#include <vector>

#include "paged_storage.h"
#include "search_driver.h"

namespace corridor::internal {

namespace {

// The part of a label every pop and dominance test reads (kept for the whole search: the path
// is traced through it); its belief is in a pool slot while the label is needed: while it is one
// of its state's labels (a closed label still dominates newcomers), or until its last lazy move
// is relaxed.
struct MultiLabel {
  double g = 0.0;
  double h = 0.0;
  double risk = 0.0;  // accumulated collision-probability bound (0 without a risk limit)
  std::int32_t parent = kNoLabel;
  std::int32_t next = kNoLabel;  // the next live label of the same state
  NodeId node = 0;
  std::uint32_t belief = 0;  // slot in the belief pool while it is held
  NavigationMode navigation = NavigationMode::kIns;
  GuidanceMode guidance = GuidanceMode::kWaypoint;
  bool closed = false;
  bool dead = false;  // dominated before it was expanded: its open entry is skipped
  // Pareto search: the label the single-label search has at this state (from such a label, the
  // cheapest offered while the state's was open; the root is one). Never refused, dominated
  // away or evicted, so the single-label search runs inside the Pareto search.
  bool single = false;
  bool linked = true;        // one of its state's labels
  std::uint8_t pending = 0;  // lazy moves queued from it and not yet relaxed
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

// The label sets of a state, newest first: under kPareto every label no other label of the
// state dominates (cost within 1 + epsilon, risk and the joint covariance in the semidefinite
// order), at most `pareto_max_labels` of them; under kSingle (a risk limit) one label, the
// cheapest. Beliefs are kept for the whole search (a closed label still dominates newcomers).
template <int N>
class LabelSetStore {
 public:
  using Label = MultiLabel;
  static constexpr bool kLabelSets = true;

  LabelSetStore(std::size_t states, const PlannerOptions& options)
      : pareto_(options.search == SearchKind::kPareto),
        epsilon_(options.pareto_epsilon),
        cap_(options.pareto_max_labels),
        heads_(states, kNoLabel) {}

  MultiLabel& label(std::int32_t index) { return labels_[std::size_t(index)]; }
  const MultiLabel& label(std::int32_t index) const { return labels_[std::size_t(index)]; }
  const StoredBelief<N>& belief(std::int32_t index) const { return beliefs_[label(index).belief]; }

  bool stale(const OpenEntry& top) const {
    const MultiLabel& x = label(top.label);
    return x.closed || x.dead;
  }

  // With one label per state, the state's label must be open and costlier. With a set, a label
  // from a single-search label may still become the state's single-search label (the same
  // rule); otherwise a cost alone rules a state out only when it is full: a label of cost >= g
  // enters a full state only by evicting a costlier one (a costlier label may have the smaller
  // covariance, and one that dominates a label costs no more than it).
  bool may_take(StateId state, double g, std::int32_t parent) const {
    if (!pareto_) {
      const std::int32_t x = heads_.get(state);
      if (x == kNoLabel) return true;
      const MultiLabel& old = label(x);
      return !old.closed && old.g > g;
    }
    if (cap_ == 0) return true;
    const StateSummary here = summarize(state);
    return becomes_single(here, g, parent) || here.live < cap_ || here.costliest > g;
  }

  // Whether the store turns the candidate away for any risk at least candidate.risk: a label of
  // the state makes it unnecessary, or the state is full and every ordinary label there is
  // cheaper (then insert() would refuse it). The driver asks before the safety tests and the
  // risk bound with its parent's risk in candidate.risk (an edge's bound is never negative), and
  // again once the risk is known.
  bool refuses(StateId state, const Candidate<N>& candidate) const {
    if (pareto_) {
      const StateSummary here = summarize(state);
      if (becomes_single(here, candidate.g, candidate.parent)) return false;
      // insert() would keep every ordinary label, each costing less than g / (1 + epsilon) (so
      // the candidate covers none), and refuse the candidate for the costliest of them.
      if (cap_ > 0 && here.live >= cap_ && candidate.g > here.costliest * (1.0 + epsilon_)) {
        return true;
      }
    }
    for (std::int32_t x = heads_.get(state); x != kNoLabel; x = label(x).next) {
      if (covers(x, candidate)) return true;
    }
    return false;
  }

  // Stores the candidate as a label of `state`, unlinking the labels it makes unnecessary, in
  // one walk over the state's labels; kNoLabel when the cap refuses it.
  std::int32_t insert(StateId state, const Candidate<N>& candidate) {
    // Whether the candidate becomes the state's single-search label is settled at the state's
    // flagged label (or at the end, if there is none): its parent is one and the flagged label
    // is open and costlier. The former flagged label then stays as an ordinary one (the
    // single-label search overwrites it) and may be unlinked like any other.
    const bool from_single = candidate.parent == kNoLabel || label(candidate.parent).single;
    bool single = pareto_ && from_single;
    std::int32_t* link = &heads_.at(state);
    // The costliest ordinary label kept (the last of equal ones), the cap's victim.
    std::int32_t* victim = nullptr;
    std::uint64_t kept = 0;
    while (*link != kNoLabel) {
      MultiLabel& old = label(*link);
      if (old.single && pareto_) {
        single = from_single && !old.closed && old.g > candidate.g;
        old.single = !single;
      }
      if (!old.single && covered_by(*link, candidate)) {
        const std::int32_t covered = *link;
        *link = old.next;
        unlinked(covered);
        continue;
      }
      ++kept;
      if (!old.single && (victim == nullptr || old.g >= label(*victim).g)) victim = link;
      link = &old.next;
    }
    if (pareto_ && cap_ > 0 && kept >= cap_) {
      // Full: the costliest ordinary label leaves for a cheaper one, so a state holds the
      // cheapest labels it was offered that no other dominates; the single-search label enters
      // whatever it costs. An ordinary closed label leaves only for the single-search one (A*
      // offers a state no label cheaper than one it has expanded).
      if (victim == nullptr || !(single || label(*victim).g > candidate.g)) return kNoLabel;
      const std::int32_t evicted = *victim;
      *victim = label(evicted).next;
      unlinked(evicted);
      --kept;
    }
    const auto index = std::int32_t(labels_.size());
    MultiLabel& x = labels_.emplace_back();
    x.belief = beliefs_.acquire();
    write_label(candidate, x, beliefs_[x.belief]);
    x.risk = candidate.risk;
    x.single = single;
    x.next = heads_.get(state);
    heads_.set(state, index);
    max_per_state_ = std::max(max_per_state_, kept + 1);
    return index;
  }

  void queued_move(std::int32_t index) { ++label(index).pending; }
  void expanded(std::int32_t index) { release_if_done(index); }
  void relaxed_move(std::int32_t index) {
    --label(index).pending;
    release_if_done(index);
  }

  std::size_t bytes() const { return labels_.bytes() + beliefs_.bytes() + heads_.bytes(); }
  void fill_stats(PlanStats& stats) const {
    stats.labels = labels_.size();
    stats.max_labels_per_state = max_per_state_;
  }

 private:
  // A label has left its state's list: one never expanded is dead (its open entry is skipped),
  // and its belief is no longer needed once its lazy moves are relaxed (at once if it has none).
  void unlinked(std::int32_t index) {
    MultiLabel& x = label(index);
    x.linked = false;
    x.dead = !x.closed;
    release_if_done(index);
  }
  void release_if_done(std::int32_t index) {
    const MultiLabel& x = label(index);
    if (!x.linked && x.pending == 0) beliefs_.release(x.belief);
  }

  // One walk over a state's labels: how many, the costliest ordinary (unflagged) one, and the
  // flagged one (at most one per state).
  struct StateSummary {
    std::uint64_t live = 0;
    double costliest = -std::numeric_limits<double>::infinity();
    std::int32_t single = kNoLabel;
  };
  StateSummary summarize(StateId state) const {
    StateSummary here;
    for (std::int32_t x = heads_.get(state); x != kNoLabel; x = label(x).next) {
      ++here.live;
      if (label(x).single) {
        here.single = x;
      } else {
        here.costliest = std::max(here.costliest, label(x).g);
      }
    }
    return here;
  }

  // Whether a label of cost g from `parent` would be the single-label search's label of the
  // state: its parent is one (or it is the root) and the state's is open and costlier, or none.
  bool becomes_single(const StateSummary& here, double g, std::int32_t parent) const {
    if (parent != kNoLabel && !label(parent).single) return false;
    if (here.single == kNoLabel) return true;
    const MultiLabel& x = label(here.single);
    return !x.closed && x.g > g;
  }

  // Whether the existing label x makes the candidate unnecessary.
  bool covers(std::int32_t x, const Candidate<N>& c) const {
    const MultiLabel& old = label(x);
    if (!pareto_) return old.closed || old.g <= c.g;
    if (old.g > c.g * (1.0 + epsilon_) || old.risk > c.risk) return false;
    return covariance_no_larger(belief(x).belief, c.belief, 1.0 + epsilon_);
  }
  // Whether the candidate makes the existing label x unnecessary (then x leaves the state).
  bool covered_by(std::int32_t x, const Candidate<N>& c) const {
    const MultiLabel& old = label(x);
    if (!pareto_) return true;  // the candidate passed covers(): it is cheaper and x is open
    if (c.g > old.g * (1.0 + epsilon_) || c.risk > old.risk) return false;
    return covariance_no_larger(c.belief, belief(x).belief, 1.0 + epsilon_);
  }

  bool pareto_;
  double epsilon_;
  std::uint64_t cap_;
  PagedTable<std::int32_t, 15> heads_;  // state -> its newest live label
  PagedVector<MultiLabel, 14> labels_;
  SlotPool<StoredBelief<N>, 10> beliefs_;
  std::uint64_t max_per_state_ = 1;
};

}  // namespace

template <int N>
void run_label_search(const PlanningContext& context, const PlannerOptions& options,
                      const ModeSet& modes, const CostToGo& cost_to_go, NodeId start, NodeId goal,
                      SearchResult& result) {
  SearchDriver<N, LabelSetStore<N>> search(context, options, modes, cost_to_go);
  search.run(start, goal, result);
}

template void run_label_search<6>(const PlanningContext&, const PlannerOptions&, const ModeSet&,
                                  const CostToGo&, NodeId, NodeId, SearchResult&);
template void run_label_search<9>(const PlanningContext&, const PlannerOptions&, const ModeSet&,
                                  const CostToGo&, NodeId, NodeId, SearchResult&);

}  // namespace corridor::internal
