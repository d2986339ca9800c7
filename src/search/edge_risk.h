// Private to the search module: the collision-probability bound of one flown edge from its
// traced sub-steps (search/risk.h, docs/model.md section 8b), the one walk over an edge's
// sub-steps that both the risk-bounded search (per candidate edge) and the path evaluation (per
// edge of a path, evaluate_path with collision_risk) go through.
//
// Not thread-safe: it owns the trace and sample buffers, reused edge after edge.
#pragma once

#include <optional>
#include <vector>

#include "corridor/guidance/execution_model.h"
#include "corridor/search/planning_context.h"
#include "corridor/search/risk.h"

namespace corridor::internal {

template <int N>
class TracedEdgeRisk {
 public:
  explicit TracedEdgeRisk(const PlanningContext& context)
      : bound_(context), speed_(context.scenario.vehicle.speed) {}

  const CollisionRiskBound& bound() const { return bound_; }

  // The bound of the edge from pa to pb flown from belief `from`. A copy of `from` is flown by
  // `fly_traced(Belief<N>& belief, std::vector<Belief<N>>* sub_steps)` (the evaluator's
  // propagate or propagate_along with a trace; false: the edge cannot be flown, then nullopt),
  // so the caller's untraced belief keeps its bits. `previous` are the planes of the edge into
  // pa (nullptr for the first edge of a flight); the edge's own come back through `out`, or are
  // given in `faces` (bound().planes(pa, pb), shared by the pairs of modes of a move) with, in
  // `entries`, their entry terms from bound().entry_bound for `from`'s E.
  template <class FlyTraced>
  std::optional<double> edge(const Vec3& pa, const Vec3& pb, const Belief<N>& from,
                             FlyTraced&& fly_traced, const EdgePlanes* previous,
                             EdgePlanes* out = nullptr, const EdgePlanes* faces = nullptr,
                             const EdgeEntryTerms* entries = nullptr) {
    Belief<N> traced = from;
    trace_.clear();
    if (!fly_traced(traced, &trace_)) return std::nullopt;
    samples_.clear();
    samples_.push_back(from.E);
    for (const Belief<N>& sub : trace_) samples_.push_back(sub.E);
    if (trace_.empty()) samples_.push_back(samples_.front());  // a zero-length edge
    const double duration_s = (pb - pa).norm() / speed_;
    return bound_.edge(pa, pb, duration_s, samples_, previous, out, faces, entries);
  }

 private:
  CollisionRiskBound bound_;
  double speed_;
  std::vector<Belief<N>> trace_;
  std::vector<Mat6> samples_;
};

}  // namespace corridor::internal
