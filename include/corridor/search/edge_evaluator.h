// One edge of the strategy graph (paper section V.E), propagated and checked with the scenario's
// models. The planner, the path evaluator and the smoother (corridor::smoothing) all go through
// this class, so an edge means the same thing to each of them. Public so that the smoother, one
// module up, uses it through the search's interface; its namespace says that it is the
// planner's machinery, not an API for programs that only plan (those use PlanningSession).
//
// Not thread-safe: it owns scratch buffers that make propagation allocation-free. Use one per
// thread.
#pragma once

#include <Eigen/Eigenvalues>
#include <array>
#include <cmath>
#include <optional>
#include <vector>

#include "corridor/guidance/execution_model.h"
#include "corridor/map/lattice_moves.h"
#include "corridor/safety/safety.h"
#include "corridor/search/path_evaluation.h"
#include "corridor/search/planning_context.h"
#include "corridor/search/start_state.h"

namespace corridor::internal {

// Whether every number of a belief is finite. An overflow in propagation (absurd noise, a
// diverging loop) gives inf or NaN, and a NaN compares false with everything, so a test written
// as "reject when x > limit" would pass it: an edge whose belief or cost is not finite is unsafe,
// whatever the safety test says (issue 12).
template <int N>
bool finite_belief(const Belief<N>& belief) {
  return belief.P.allFinite() && belief.E.allFinite() && belief.C.allFinite();
}

// Whether a covariance is positive semi-definite within the plan reader's tolerance (an
// eigenvalue below -1e-9 of the largest magnitude is not). Extreme but accepted parameters (a
// crawl for minutes with a bias random walk) can grow P past 1e13, where rounding in the
// measurement updates breaks definiteness: such a belief is a numerical breakdown, not a
// prediction, so a path through it is not flown (the search's hot loop checks finiteness only;
// this check is the re-evaluation's, once per node of a path or shortcut).
inline bool semi_definite(const Mat6& m) {
  const double scale = m.cwiseAbs().maxCoeff();
  if (!(scale > 0.0)) return scale == 0.0;
  const Eigen::SelfAdjointEigenSolver<Mat6> eigen(0.5 * (m + m.transpose()),
                                                  Eigen::EigenvaluesOnly);
  if (eigen.info() != Eigen::Success) return false;
  return eigen.eigenvalues().minCoeff() >= -1e-9 * eigen.eigenvalues().cwiseAbs().maxCoeff();
}

// The outcome of flying one segment of a path from a known belief.
template <int N>
struct SegmentOutcome {
  std::string problem;  // empty when the segment may be flown
  Belief<N> belief;     // at the end of the segment
  Mat3 shape;           // augmented ellipsoid at the end
  double cost = 0.0;    // tube volume, m^3
  std::optional<GuidanceReference> guidance_reference;  // under a mode that needs one
  bool ok() const { return problem.empty(); }
};

template <int N>
class EdgeEvaluator {
 public:
  EdgeEvaluator(const PlanningContext& context, ExecutionModelKind kind)
      : context_(context),
        propagator_(context.scenario.navigation, context.scenario.guidance, kind),
        safety_shape_(safety_shape(context.scenario.vehicle.safety_distance)) {
    // The durations of the lattice's 26 moves: the edges the planner flies millions of times.
    std::vector<double> durations;
    for (const NodeIndex& offset : kLatticeMoveOffsets) {
      const double length = move_displacement_m(context.geometry(), offset).norm();
      durations.push_back(length / context.scenario.vehicle.speed);
    }
    propagator_.precompute_runs(durations);
    for (int m = 0; m < kNavigationModeCount; ++m) {
      reads_landmarks_[std::size_t(m)] = descriptor(NavigationMode(m)).reads_landmarks;
    }
    for (int m = 0; m < kGuidanceModeCount; ++m) {
      needs_reference_[std::size_t(m)] = descriptor(GuidanceMode(m)).needs_edge_reference;
    }
  }

  // Whether guidance mode `mode` flies relative to a per-edge reference, which
  // AvailabilityMaps::edge_reference gives (its descriptor's needs_edge_reference, resolved once).
  bool needs_reference(GuidanceMode mode) const { return needs_reference_[std::size_t(mode)]; }

  Belief<N> initial_belief() const {
    Belief<N> belief = propagator_.initial_belief(context_.scenario.vehicle.initial_position_std,
                                                  context_.scenario.vehicle.initial_velocity_std);
    if (context_.start != nullptr) start_belief(*context_.start, belief);
    return belief;
  }

  // Augmented ellipsoid of a belief (docs/model.md section 6).
  Mat3 shape(const Belief<N>& belief) const {
    return augmented_shape(belief.E.template topLeftCorner<3, 3>(), safety_shape_);
  }
  const Mat3& safety_shape_matrix() const { return safety_shape_; }

  // Propagates `belief` along the straight segment from node a to node b with the given modes.
  // The guidance reference (under a mode that needs one: the wall under wall following) and the
  // landmarks are those seen from b with the segment's direction. Returns false, leaving
  // `belief` untouched, when the guidance mode has no reference there.
  // With `trace`, the belief after every sub-step is appended to it (the chance constraint's
  // samples, search/risk.h).
  bool propagate(NodeId a, NodeId b, NavigationMode navigation, GuidanceMode guidance,
                 Belief<N>& belief, std::optional<GuidanceReference>* reference_out = nullptr,
                 std::vector<Belief<N>>* trace = nullptr) {
    std::optional<GuidanceReference> reference;
    if (needs_reference(guidance)) {
      const LatticeGeometry& g = context_.geometry();
      reference = context_.availability.edge_reference(
          guidance, b, (g.position(b) - g.position(a)).normalized());
      if (!reference) return false;
    }
    propagate_along(a, b, navigation, guidance, reference, belief, trace);
    if (reference_out != nullptr) *reference_out = reference;
    return true;
  }

  // The same with the reference already looked up (the planner does it once per move and mode,
  // not once per mode pair). Precondition: `reference` is set under a mode that needs one.
  void propagate_along(NodeId a, NodeId b, NavigationMode navigation, GuidanceMode guidance,
                       const std::optional<GuidanceReference>& reference, Belief<N>& belief,
                       std::vector<Belief<N>>* trace = nullptr) {
    const LatticeGeometry& g = context_.geometry();
    EdgeSpec edge;
    edge.from = g.position(a);
    edge.to = g.position(b);
    edge.speed = context_.scenario.vehicle.speed;
    edge.navigation = navigation;
    edge.guidance = guidance;
    if (needs_reference(guidance)) edge.reference = reference;
    if (reads_landmarks_[std::size_t(navigation)]) {
      landmarks_.clear();
      for (std::uint32_t l : context_.availability.visible_landmarks(b)) {
        landmarks_.push_back(context_.scenario.landmarks[l]);
      }
      edge.landmarks = landmarks_;
    }
    propagator_.propagate(edge, context_.map, belief, measurements_, trace, &guidance_runs_);
  }

  // Every check of one segment of a path (availability along it, propagation, traversability
  // from `shape` at `from`, which must be posable) and its cost.
  SegmentOutcome<N> fly(const PathStep& from, const Belief<N>& belief, const Mat3& shape,
                        const PathStep& to) {
    SegmentOutcome<N> out;
    const LatticeGeometry& g = context_.geometry();
    out.problem = segment_availability_problem(context_, from, to);
    if (!out.ok()) return out;
    const NodeId a = g.id(from.node), b = g.id(to.node);
    out.belief = belief;
    if (!propagate(a, b, to.navigation, to.guidance, out.belief, &out.guidance_reference)) {
      out.problem = std::string(descriptor(to.guidance).unavailable_text);
      return out;
    }
    out.shape = this->shape(out.belief);
    const Vec3 pa = g.position(a), pb = g.position(b);
    if (!finite_belief(out.belief) || !out.shape.allFinite()) {
      out.problem = "the predicted covariance is not finite (overflow in propagation)";
      return out;
    }
    if (!semi_definite(out.belief.P.template topLeftCorner<6, 6>()) ||
        !semi_definite(out.belief.E)) {
      out.problem =
          "the predicted covariance is not positive semi-definite (numerical breakdown of the "
          "filter at these parameters)";
      return out;
    }
    if (!context_.safety.posable(pb, out.shape) ||
        !context_.safety.sweep_clear(pa, shape, pb, out.shape)) {
      out.problem = "not traversable: the uncertainty corridor touches an obstacle";
      return out;
    }
    out.cost = context_.cost.edge_cost(pa, shape, pb, out.shape);
    if (!std::isfinite(out.cost)) out.problem = "the corridor volume is not finite (overflow)";
    return out;
  }

  const EdgePropagator<N>& propagator() const { return propagator_; }
  std::size_t cache_bytes() const { return guidance_runs_.bytes(); }

 private:
  // The context's start belief over the scenario's initial one (search/start_state.h).
  void start_belief(const StartState& start, Belief<N>& belief) const {
    const Eigen::Index n = std::min<Eigen::Index>(start.P.rows(), N);
    belief.P.topLeftCorner(n, n) = start.P.topLeftCorner(n, n);
    belief.E = start.E;
    if (start.C.rows() == 6 && start.C.cols() == N) {
      belief.C = start.C;
    } else if (propagator_.kind() == ExecutionModelKind::kJoint) {
      belief.C = -belief.P.template topRows<6>();
    }
  }

  const PlanningContext& context_;
  EdgePropagator<N> propagator_;
  Mat3 safety_shape_;
  // Whether mode m's model reads the landmarks seen from the edge's end (its descriptor's
  // reads_landmarks), resolved once.
  std::array<bool, kNavigationModeCount> reads_landmarks_{};
  std::array<bool, kGuidanceModeCount> needs_reference_{};
  std::vector<Vec3> landmarks_;
  std::vector<ScalarMeasurement> measurements_;
  GuidanceRunCache<N> guidance_runs_;
};

}  // namespace corridor::internal
