#include "corridor/smoothing/smoother.h"

#include <algorithm>
#include <numeric>
#include <optional>
#include <tuple>

#include "corridor/search/edge_evaluator.h"
#include "corridor/search/risk.h"

namespace corridor {
namespace {

// Mode pairs to try on a segment whose raw end has `preferred` modes: those first, then every
// other pair of the run's set in enum order (a fixed order keeps smoothing deterministic).
std::vector<PathStep> candidate_pairs(const PathStep& preferred, const ModeSet& modes) {
  std::vector<PathStep> pairs{preferred};
  for (int nav = 0; nav < kNavigationModeCount; ++nav) {
    for (int guid = 0; guid < kGuidanceModeCount; ++guid) {
      const PathStep pair{preferred.node, NavigationMode(nav), GuidanceMode(guid)};
      if (!modes.has(pair.navigation) || !modes.has(pair.guidance)) continue;
      if (pair.navigation == preferred.navigation && pair.guidance == preferred.guidance) continue;
      pairs.push_back(pair);
    }
  }
  return pairs;
}

// A node kept by the smoother with the belief the smoothed path reaches it with.
template <int N>
struct Anchor {
  PathStep step;
  Belief<N> belief;
  Mat3 shape;
};

template <int N>
class Smoother {
 public:
  Smoother(const PlanningContext& context, std::span<const PathStep> raw, const ModeSet& modes,
           ExecutionModelKind kind, const SmoothingOptions& options)
      : context_(context),
        kind_(kind),
        raw_(raw),
        modes_(modes),
        evaluator_(context, kind),
        options_(options) {}

  // Greedy Theta*-like walk. From each kept node, every raw node j in line of sight (some pair
  // of modes can fly the segment) is a candidate when the rest of the raw path still flies from
  // the belief the shortcut arrives with: a shortcut changes that belief, and a later edge that
  // was safe from the raw belief (say, leaving a wall with an INS estimate that the raw path had
  // first corrected by GPS) may not be safe from the new one. Among the candidates, the farthest
  // one whose total cost is within `step_tolerance` of the cheapest candidate's is kept: one
  // long segment's tube interpolates its cross-section linearly, so where the uncertainty grows
  // faster than linearly a shortcut costs a little more than the lattice path it replaces, and
  // the tolerance trades that little for fewer waypoints. The total may never exceed the raw
  // path's cost by more than `max_cost_increase`.
  std::optional<std::vector<PathStep>> run(std::string& fallback) {
    Anchor<N> anchor{raw_.front(), evaluator_.initial_belief(), Mat3::Zero()};
    anchor.shape = evaluator_.shape(anchor.belief);
    const std::optional<double> raw_cost = rest_cost(anchor, 0);
    if (!raw_cost) {
      fallback = "the raw path does not re-evaluate";
      return std::nullopt;
    }
    const double cost_bound = *raw_cost * (1.0 + options_.max_cost_increase);
    const double step_tolerance = *raw_cost * options_.step_cost_tolerance;
    double prefix_cost = 0.0;
    std::vector<PathStep> kept{raw_.front()};
    std::size_t a = 0;
    struct Candidate {
      Anchor<N> end;
      std::size_t j;
      double segment_cost;
      double total;
    };
    std::vector<Candidate> candidates;
    while (a + 1 < raw_.size()) {
      candidates.clear();
      for (std::size_t j = a + 1; j < raw_.size(); ++j) {
        bool any_segment = false;
        std::optional<Candidate> best_pair;
        for (const PathStep& pair : candidate_pairs(raw_[j], modes_)) {
          internal::SegmentOutcome<N> flown =
              evaluator_.fly(anchor.step, anchor.belief, anchor.shape, pair);
          if (!flown.ok()) continue;
          any_segment = true;
          const Anchor<N> end{pair, flown.belief, flown.shape};
          const std::optional<double> rest = rest_cost(end, j);
          if (!rest) continue;
          const double total = prefix_cost + flown.cost + *rest;
          if (total > cost_bound) continue;
          if (options_.risk_limit) {
            candidates.push_back(Candidate{end, j, flown.cost, total});
          } else if (!best_pair || total < best_pair->total) {
            best_pair = Candidate{end, j, flown.cost, total};
          }
        }
        if (best_pair) candidates.push_back(std::move(*best_pair));
        // Theta*'s line of sight: once no pair can fly the segment at all, stop extending it.
        if (!any_segment && j > a + 1) break;
      }
      if (candidates.empty()) {
        fallback = "no valid continuation from raw node " + std::to_string(a);
        return std::nullopt;
      }
      double cheapest = candidates.front().total;
      for (const Candidate& c : candidates) cheapest = std::min(cheapest, c.total);
      const Candidate* chosen = nullptr;
      if (options_.risk_limit) {
        chosen = first_within_risk(candidates, cheapest + step_tolerance, kept);
        if (chosen == nullptr) {
          fallback = "no continuation from raw node " + std::to_string(a) +
                     " keeps the collision bound within the limit";
          return std::nullopt;
        }
      } else {
        for (const Candidate& c : candidates) {
          if (c.total <= cheapest + step_tolerance) chosen = &c;  // the farthest such
        }
      }
      kept.push_back(chosen->end.step);
      prefix_cost += chosen->segment_cost;
      anchor = chosen->end;
      a = chosen->j;
    }
    return kept;
  }

 private:
  // The smoother's preference under a risk limit: the candidates within the step tolerance of
  // the cheapest first, farthest first and cheapest among equals, then the others in the same
  // order; the first whose whole path (kept nodes, candidate, raw rest) has a collision bound
  // within the limit. nullptr when none has.
  template <class Candidate>
  const Candidate* first_within_risk(const std::vector<Candidate>& candidates, double tolerated,
                                     const std::vector<PathStep>& kept) {
    std::vector<std::size_t> order(candidates.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    const auto rank = [&](std::size_t i) {
      const Candidate& c = candidates[i];
      return std::tuple(c.total > tolerated, ~c.j, c.total);
    };
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t x, std::size_t y) { return rank(x) < rank(y); });
    std::vector<PathStep> steps;
    for (const std::size_t i : order) {
      const Candidate& c = candidates[i];
      steps.assign(kept.begin(), kept.end());
      steps.push_back(c.end.step);
      steps.insert(steps.end(), raw_.begin() + std::ptrdiff_t(c.j) + 1, raw_.end());
      const PathRisk risk = path_risk_bound(context_, steps, kind_);
      if (risk.ok() && risk.bound <= *options_.risk_limit) return &c;
    }
    return nullptr;
  }

  // Cost of flying the raw path from its node `j`, reached with `from`, to its end; nullopt when
  // some edge of it fails from that belief.
  std::optional<double> rest_cost(const Anchor<N>& from, std::size_t j) {
    double cost = 0.0;
    Anchor<N> at = from;
    for (std::size_t e = j + 1; e < raw_.size(); ++e) {
      internal::SegmentOutcome<N> flown = evaluator_.fly(at.step, at.belief, at.shape, raw_[e]);
      if (!flown.ok()) return std::nullopt;
      cost += flown.cost;
      at = {raw_[e], flown.belief, flown.shape};
    }
    return cost;
  }

  const PlanningContext& context_;
  ExecutionModelKind kind_;
  std::span<const PathStep> raw_;
  ModeSet modes_;
  internal::EdgeEvaluator<N> evaluator_;
  SmoothingOptions options_;
};

template <int N>
SmoothingResult smooth(const PlanningContext& context, std::span<const PathStep> raw,
                       const ModeSet& modes, ExecutionModelKind kind,
                       const SmoothingOptions& options) {
  SmoothingResult result;
  const auto keep_raw = [&](std::string why) {
    result.fallback = std::move(why);
    result.steps.assign(raw.begin(), raw.end());
    result.shortcuts = 0;
    result.evaluation = evaluate_path(context, result.steps, kind);
    return result;
  };
  if (raw.size() <= 2) return keep_raw("nothing to shorten");
  std::string fallback;
  std::optional<std::vector<PathStep>> kept =
      Smoother<N>(context, raw, modes, kind, options).run(fallback);
  if (!kept) return keep_raw(fallback);
  result.steps = std::move(*kept);
  result.shortcuts = raw.size() - result.steps.size();
  result.evaluation = evaluate_path(context, result.steps, kind);
  if (!result.evaluation.valid)
    return keep_raw("re-evaluation failed: " + result.evaluation.problem);
  return result;
}

}  // namespace

SmoothingResult smooth_path(const PlanningContext& context, std::span<const PathStep> raw,
                            const ModeSet& modes, ExecutionModelKind execution_model,
                            const SmoothingOptions& options) {
  return context.scenario.navigation.bias_state
             ? smooth<9>(context, raw, modes, execution_model, options)
             : smooth<6>(context, raw, modes, execution_model, options);
}

}  // namespace corridor
