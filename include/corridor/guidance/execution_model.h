// Guidance modes: how the flown-path error covariance E evolves along an edge (paper section IV,
// docs/model.md sections 3 and 5).
//
// E is the covariance of e = [X - X*; V - V*], the flown path against the edge's reference. Under
// waypoint tracking the guidance law acts on the navigation estimate, so the estimation error
// drives e; under wall following it acts on range and optical-flow readings of the wall, so e no
// longer depends on the localization error.
//
// Two execution models are provided (`ExecutionModelKind`):
//  - kPaper: the paper's equations 12 and 19, an Euler step of a Lyapunov equation that treats
//    the estimation error as white noise of covariance P. Known to be optimistic in INS-only
//    flight, where the estimation error is strongly correlated in time.
//  - kJoint: the exact linear-Gaussian closed loop at the sub-step, carrying the cross-covariance
//    C = Cov(e, x~) of flown error and estimation error (the default).
//
// `EdgePropagator` advances the whole belief (P, E and C) along one straight edge, interleaving
// the guidance step and the navigation filter exactly as docs/model.md section 5 orders them.
//
// Speed (issue 6): under the joint model and waypoint tracking, a run of sub-steps without a
// measurement is a fixed linear map of the joint covariance of [e; x~] that depends only on the
// sub-step length h. `precompute_runs` forms those maps once for the edge durations a planner
// will fly (the lattice's 26 moves), so that such an edge costs one congruence per run instead
// of one closed-loop step per sub-step: INS-only edges become one product, GPS edges one per
// GPS period. The result equals the sub-step loop up to rounding (relative 1e-15).
// A guidance mode with a per-edge reference that does not read the estimate (wall following)
// has a flown error that evolves on its own (no coupling to x~): a run is E <- a E a^T + q,
// C <- a C phi^T and the filter's P <- phi P phi^T + qp, with a and q depending on the reference
// (the wall) and the edge's velocity as well as h. Those are built on first use into a
// `GuidanceRunCache` that the caller owns and passes to `propagate`.
//
// Thread safety: all classes here are immutable after construction (and after
// `precompute_runs`, which must be called before the propagator is shared); the scratch buffer
// and the guidance-run cache passed to `propagate` must not be shared between threads.
#pragma once

#include <array>
#include <cmath>
#include <memory>
#include <optional>
#include <span>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "corridor/core/guidance_reference.h"
#include "corridor/core/modes.h"
#include "corridor/core/types.h"
#include "corridor/guidance/guidance_model.h"
#include "corridor/navigation/navigation_model.h"

namespace corridor {

class OccupancyMap;

enum class ExecutionModelKind { kPaper, kJoint };
std::string_view to_string(ExecutionModelKind kind);  // "paper", "joint"
std::optional<ExecutionModelKind> parse_execution_model(std::string_view name);

struct GuidanceParams {
  double kp = 0.1;           // 1/s^2, proportional gain
  std::optional<double> kd;  // 1/s, derivative gain; default 1.4 sqrt(kp)
  double range_std = 0.1;    // m, wall range sensor (r_d = range_std^2)
  double process_std = 0.0;  // m/s^2, Qg = process_std^2 I (0 in the benchmark)
  ExecutionModelKind execution_model = ExecutionModelKind::kJoint;

  double derivative_gain() const { return kd ? *kd : 1.4 * std::sqrt(kp); }
};

template <int N>
struct Belief {
  NavMatrix<N> P = NavMatrix<N>::Zero();  // localization covariance
  Mat6 E = Mat6::Zero();                  // flown-path error covariance
  Eigen::Matrix<double, 6, N> C = Eigen::Matrix<double, 6, N>::Zero();  // Cov(e, x~), joint only
};

// One straight edge flown at constant speed with one pair of modes (docs/model.md section 3).
struct EdgeSpec {
  Vec3 from = Vec3::Zero();
  Vec3 to = Vec3::Zero();
  double speed = 3.5;  // V0, m/s
  NavigationMode navigation = NavigationMode::kIns;
  GuidanceMode guidance = GuidanceMode::kWaypoint;
  // The edge's reference: required under a mode that needs one (GuidanceModeDescriptor::
  // needs_edge_reference, e.g. the followed wall), ignored otherwise.
  std::optional<GuidanceReference> reference;
  std::span<const Vec3> landmarks;  // landmarks visible from the end node
};

// Number of sub-steps n = ceil(T / h_max), never fewer than one (also for T <= 0); their length
// is T / n. A ratio within 1e-9 (relative) above an integer counts as that integer, so that an
// edge of exactly 0.5 s at 0.1 s sub-steps has 5 sub-steps despite floating-point division.
int substep_count(double duration_s, double max_substep_s);

template <int N>
class EdgePropagator;

// The E-part of the runs of a referenced mode that does not read the estimate (see the file
// comment), keyed by everything the closed loop depends on: the mode, the reference's loop values
// (the wall's normal and distance), the edge's velocity, the sub-step length and count.
// Filled by `EdgePropagator::propagate`; a table costs about half an edge to build and
// 10 KiB to keep (for 14 sub-steps), and is reused by every edge along the same wall at the same
// offset and heading. Past `capacity` tables are built per edge and not kept, which gives the
// same numbers. Not thread-safe: one per thread, like the scratch buffer.
//
// It also remembers the filter of the last edge propagated with runs (issue 16): P, its gains
// and the measurements per sub-step do not depend on the guidance mode, and a planner
// propagates the waypoint and the wall-following edge of a move and navigation mode one after
// the other from the same belief. The second then replays the filter (the same P after every
// update, its cross-covariance updated with the recorded gains) instead of recomputing it: the
// same operations on the same numbers, so the same bits. The memo is keyed by the exact bits of
// the start P and of the edge (ends, speed, navigation mode, landmarks, terrain).
template <int N>
class GuidanceRunCache {
 public:
  explicit GuidanceRunCache(std::size_t capacity = 2048) : capacity_(capacity) {}
  std::size_t size() const { return tables_.size(); }
  // Approximate heap memory held (the filter memo included).
  std::size_t bytes() const { return bytes_ + filter_.bytes(); }
  // Edges whose filter was replayed from the memo (for benchmarks and tests).
  std::size_t filter_replays() const { return filter_.replays; }

 private:
  friend class EdgePropagator<N>;
  struct Key {
    // The reference's loop values, then velocity and h (exact bits compared; unused ones 0).
    std::array<double, GuidanceReference::kCapacity + 4> values;
    int substeps;
    GuidanceMode mode;
    bool operator==(const Key&) const = default;
  };
  struct KeyHash {
    std::size_t operator()(const Key& key) const;
  };
  struct Run {
    Mat6 a;  // transition of k sub-steps
    Mat6 q;  // their summed noise
  };
  struct Table {
    ClosedLoopStep loop;
    std::vector<Run> runs;  // runs[k - 1]: k sub-steps
  };
  std::size_t capacity_;
  std::size_t bytes_ = 0;
  std::unordered_map<Key, Table, KeyHash> tables_;
  Table spare_;  // the table of the last edge when the cache is full

  struct FilterMemo {
    // Key: what the filter of an edge depends on.
    bool valid = false;
    NavMatrix<N> p_start = NavMatrix<N>::Zero();
    Vec3 from = Vec3::Zero();
    Vec3 to = Vec3::Zero();
    double speed = 0.0;
    NavigationMode navigation = NavigationMode::kIns;
    const OccupancyMap* terrain = nullptr;
    std::vector<Vec3> landmarks;
    // Recorded: the measurements of each sub-step (counts[i - 1] of them at sub-step i, in
    // order), the gain of each, and P after each filter update of the edge.
    std::vector<int> counts;
    std::vector<ScalarMeasurement> measurements;
    std::vector<FilterGain<N>> gains;
    std::vector<NavMatrix<N>> p_after;
    std::size_t replays = 0;

    bool matches(const EdgeSpec& edge, const OccupancyMap& map, const NavMatrix<N>& p) const;
    void start(const EdgeSpec& edge, const OccupancyMap& map, const NavMatrix<N>& p);
    std::size_t bytes() const {
      return landmarks.capacity() * sizeof(Vec3) + counts.capacity() * sizeof(int) +
             measurements.capacity() * sizeof(ScalarMeasurement) +
             gains.capacity() * sizeof(FilterGain<N>) + p_after.capacity() * sizeof(NavMatrix<N>);
    }
  };
  FilterMemo filter_;
};

template <int N>
class EdgePropagator {
 public:
  EdgePropagator(const NavigationParams& navigation, const GuidanceParams& guidance,
                 ExecutionModelKind kind);

  // The belief at the start: P from the standard deviations, E = P's [X; V] block, C = -P's
  // [X; V] rows (the vehicle starts on its own estimate of the start). Under kPaper C is not
  // part of the model and stays zero.
  Belief<N> initial_belief(const Vec3& position_std, const Vec3& velocity_std) const;

  // Advances `belief` from edge.from to edge.to. Heights above terrain are read from `terrain`
  // (optical flow only). When `trace` is given, the belief after every sub-step is appended to
  // it. A zero-duration edge (from == to, or speed <= 0) takes no time and leaves the belief
  // unchanged with nothing traced. Per-edge constants (guidance matrices, sub-step length) are
  // formed once; the sub-step loop does not allocate (besides `trace`) once `scratch` has grown.
  // Precondition: under a mode that needs a reference edge.reference is set (checked: a missing
  // wall aborts).
  // With `guidance_runs`, untraced edges of a referenced mode that does not read the estimate
  // (wall following) under kJoint whose duration has precomputed
  // runs take the run fast path too (equal to the loop up to rounding); the same edge always
  // gives the same numbers whether its table was cached or not.
  void propagate(const EdgeSpec& edge, const OccupancyMap& terrain, Belief<N>& belief,
                 std::vector<ScalarMeasurement>& scratch, std::vector<Belief<N>>* trace = nullptr,
                 GuidanceRunCache<N>* guidance_runs = nullptr) const;

  // Forms the run transfers (see the file comment) for edges of these durations (s, at the
  // scenario's speed). Effective under kJoint only; untraced waypoint edges whose duration
  // matches one of them (relative 1e-12) then take the fast path. Call before sharing.
  void precompute_runs(std::span<const double> edge_durations_s);
  // Whether an edge of this duration takes the fast path (under waypoint tracking, untraced).
  bool has_runs_for(double edge_duration_s) const;

  ExecutionModelKind kind() const { return kind_; }
  const NavigationFilter<N>& filter() const { return filter_; }
  const GuidanceParams& guidance() const { return guidance_; }

 private:
  // Whether mode m's measurement model reads SubStep::height_above_terrain (its descriptor's
  // reads_height_above_terrain), resolved once: the terrain look-up costs a column scan.
  std::array<bool, kNavigationModeCount> reads_height_{};
  // Per guidance mode, from its descriptor: whether its E-only runs are cached per reference (it
  // needs a reference and does not read the estimate), and how many leading values of the
  // reference its closed loop reads.
  std::array<bool, kGuidanceModeCount> cached_runs_{};
  std::array<std::uint8_t, kGuidanceModeCount> loop_values_{};
  void paper_substep(const ClosedLoopStep& loop, const Mat6& drift, NavigationMode navigation,
                     const SubStep& s, Belief<N>& belief,
                     std::vector<ScalarMeasurement>& scratch) const;
  void joint_substep(const ClosedLoopStep& loop, NavigationMode navigation, const SubStep& s,
                     Belief<N>& belief, std::vector<ScalarMeasurement>& scratch) const;

  // The joint covariance of [e; x~] after k sub-steps without a measurement (waypoint tracking,
  // sub-step h): e <- a11 e + a12 x~ + n_e, x~ <- phi x~ + n_x, Cov([n_e; n_x]) = [qe qc; . qp].
  // Waypoint tracking acts alike on the three axes, so a11, a12 and phi are Kronecker products
  // (scalar 3 x 3 blocks times I3); `isotropic` says so, with the block scalars, and the run
  // is then applied block by block at a third of the dense products' cost.
  static constexpr int kBlocks = N / 3;  // 3 x 3 blocks of the estimation error x~
  struct RunTransfer {
    Mat6 a11;
    Eigen::Matrix<double, 6, N> a12;
    NavMatrix<N> phi;
    Mat6 qe;
    Eigen::Matrix<double, 6, N> qc;
    NavMatrix<N> qp;
    bool isotropic = false;
    Eigen::Matrix<double, 2, 2> a11_blocks;
    Eigen::Matrix<double, 2, kBlocks> a12_blocks;
  };
  struct RunTable {
    double h = 0.0;
    int substeps = 0;
    ClosedLoopStep loop;
    std::vector<RunTransfer> runs;  // runs[k - 1]: k sub-steps, k = 1..substeps
  };
  const RunTable* find_runs(int substeps, double h) const;
  static void apply_run(const RunTransfer& run, Belief<N>& belief);
  // C <- c phi^T + qc and the filter's part of the run, P <- phi P phi^T + qp.
  static void apply_filter_run(const RunTransfer& run, const Eigen::Matrix<double, 6, N>& c,
                               Belief<N>& belief);
  // A run of a mode that does not read the estimate: E <- a E a^T + q, C <- a C phi^T, P as the
  // filter's run.
  static void apply_reference_run(const typename GuidanceRunCache<N>::Run& guidance,
                                  const RunTransfer& filter, Belief<N>& belief);
  const typename GuidanceRunCache<N>::Table& reference_table(const EdgeSpec& edge, int substeps,
                                                             double h,
                                                             GuidanceRunCache<N>& cache) const;
  // The loop over the edge's n sub-steps of length h with every run of measurement-free
  // sub-steps folded into one transfer, `apply(k, belief)`; `loop` flies the lone sub-steps.
  // With `memo`, the filter is replayed from it when it holds this edge's and recorded into it
  // otherwise.
  template <class ApplyRun>
  void propagate_with_runs(const EdgeSpec& edge, const OccupancyMap& terrain,
                           const ClosedLoopStep& loop, int n, double h, ApplyRun apply,
                           Belief<N>& belief, std::vector<ScalarMeasurement>& scratch,
                           typename GuidanceRunCache<N>::FilterMemo* memo) const;
  // The guidance half of joint_substep: E, and the cross-covariance before the filter's step.
  void joint_guidance_step(const ClosedLoopStep& loop, Belief<N>& belief,
                           Eigen::Matrix<double, 6, N>& cross) const;

  NavigationFilter<N> filter_;
  GuidanceParams guidance_;
  std::vector<RunTable> run_tables_;
  ExecutionModelKind kind_;
  std::array<std::shared_ptr<const GuidanceModel>, kGuidanceModeCount> guidance_models_;
};

extern template class EdgePropagator<6>;
extern template class EdgePropagator<9>;

}  // namespace corridor
