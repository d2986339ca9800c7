// Navigation modes: how the localization covariance P evolves along an edge (paper section III,
// docs/model.md sections 3 and 4).
//
// Every mode shares the INS prediction of a double integrator driven by noisy acceleration; the
// modes differ in the measurement that corrects it: none (INS-only), GPS position and velocity,
// optical flow of the ground (velocity over height), or the image coordinates of known landmarks.
// The filter is an EKF linearized on the nominal trajectory of the edge, so P depends only on the
// edge, never on a simulated estimate.
//
// The state is x = [X; V] (N = 6) or, with the acceleration-bias option, [X; V; b] (N = 9).
// Measurements never observe the bias directly, so a measurement row is written over [X; V] and
// padded with zeros. All R matrices of the benchmark are diagonal, so an update is a sequence of
// scalar Joseph-form updates, exactly equal to the batch update and free of matrix inverses.
//
// Thread safety: models are immutable after construction; `step` may be called concurrently.
#pragma once

#include <array>
#include <memory>
#include <span>
#include <vector>

#include "corridor/core/mode_descriptor.h"
#include "corridor/core/modes.h"
#include "corridor/core/types.h"

namespace corridor {

// Noise and timing of the navigation filter; defaults are docs/model.md's benchmark values.
struct NavigationParams {
  double substep_s = 0.1;         // h_max: edges are split into ceil(T / substep_s) sub-steps
  double accel_std = 1.0;         // m/s^2, the INS acceleration noise (Qa = accel_std^2 I)
  bool bias_state = false;        // estimate the acceleration bias (9 states)
  double bias_walk_std = 0.6;     // m/s^2 per sqrt(s), bias random walk (only with bias_state)
  double initial_bias_std = 0.0;  // m/s^2, prior on the bias (only with bias_state)
  int gps_period_substeps = 5;    // GPS update when the sub-step index is a multiple of this
  std::array<double, 6> gps_std = {0.2, 0.2, 0.5, 0.1, 0.1, 0.2};  // m, m, m, m/s, m/s, m/s
  std::array<double, 3> optical_flow_std = {0.02, 0.02, 0.04};     // 1/s
  double landmark_std = 0.03;  // normalized image coordinates (focal length 1)
  // The `noise` parameters of registered extension modes (core/mode_descriptor.h), e.g. VIO's
  // drift; the paper's modes use the fields above.
  ModeParameterValues mode_parameters =
      ModeParameterValues::defaults(ModeParameter::Section::kNoise);
};

// Where the vehicle nominally is during one sub-step of an edge (docs/model.md section 3).
struct SubStep {
  int index = 1;                      // i = 1..n within the edge
  double h = 0.1;                     // sub-step length, s
  Vec3 position = Vec3::Zero();       // nominal position at the end of the sub-step, m
  Vec3 velocity = Vec3::Zero();       // nominal velocity V0 u, m/s
  double height_above_terrain = 0.0;  // h_g at `position`, m (optical flow)
  std::span<const Vec3> landmarks;    // landmarks visible from the edge's end node (landmark)
};

// One scalar measurement z = h [X; V] + v, Var(v) = variance.
struct ScalarMeasurement {
  RowVec6 h = RowVec6::Zero();
  double variance = 1.0;
};

// The measurement model of one navigation mode: the extension point for a new sensor.
// Contract: appends the scalar measurements available at sub-step `s` (none when the mode does
// not update at this sub-step) to `out`; rows are linearized at the nominal state; variances > 0;
// `out` is not cleared. Must not allocate once `out` has grown to its steady capacity.
class MeasurementModel {
 public:
  virtual ~MeasurementModel() = default;
  virtual void append_measurements(const SubStep& s, std::vector<ScalarMeasurement>& out) const = 0;
};

// The model of each mode (docs/model.md section 4), one class per mode in
// src/modes/<name>/measurement.cc (docs/extending.md):
//  - kIns: no measurement.
//  - kGps: the six rows of H = I6 when s.index % gps_period_substeps == 0 (a period < 1 counts as
//    1), variances gps_std^2.
//  - kOpticalFlow: three rows (1/h_g) [0 0 -V_k/h_g | e_k^T], variances optical_flow_std^2,
//    every sub-step. None when h_g = s.height_above_terrain is <= 0 or not finite (the flow of
//    a camera at or below the terrain is undefined).
//  - kLandmark: two rows per landmark of s.landmarks, every sub-step; a landmark with c_z <= 0
//    (level with or above the nadir camera, no image) is skipped, the others still count.
std::unique_ptr<MeasurementModel> make_measurement_model(NavigationMode mode,
                                                         const NavigationParams& params);

template <int N>
using NavMatrix = Eigen::Matrix<double, N, N>;

// What one filter sub-step does to the estimation error x~ = x-hat - x:
// x~_after = transition * x~_before + (zero-mean noise independent of x~_before), so that
// P_after = transition P_before transition^T + noise, with
// transition = (I - K_m h_m) ... (I - K_1 h_1) Phi over the predict and the m scalar updates.
// The joint execution model needs it to carry the cross-covariance of flown error and
// estimation error.
//
// `transition` is accumulated when `track_transition` is set (the default). When `cross` is set,
// the filter also right-multiplies that 6 x N cross-covariance Cov(y, x~) by each factor's
// transpose as it goes (Phi^T, then (I - K h)^T: O(N) work per scalar update instead of a final
// N x N product), leaving Cov(y, x~_after) = cross_before transition^T for any y independent of
// the step's noises. Both may be used together.
//
// With `gains`, every scalar update appends its gain k = P h^T / (h P h^T + r) (`applied` false
// when the row was zero or its innovation variance not positive, and nothing was updated), so
// that `update_cross` can later apply the same step to another cross-covariance without P.
template <int N>
struct FilterGain {
  Eigen::Matrix<double, N, 1> k = Eigen::Matrix<double, N, 1>::Zero();
  bool applied = false;
};

template <int N>
struct FilterTransfer {
  NavMatrix<N> transition = NavMatrix<N>::Identity();
  bool track_transition = true;
  Eigen::Matrix<double, 6, N>* cross = nullptr;
  std::vector<FilterGain<N>>* gains = nullptr;
};

// The EKF of docs/model.md section 4 for a state of dimension N (6 or 9).
template <int N>
class NavigationFilter {
 public:
  static_assert(N == 6 || N == 9, "state is [X; V] or [X; V; b]");

  explicit NavigationFilter(const NavigationParams& params);

  // Prediction of one sub-step of length h: P <- Phi P Phi^T + Gw Q Gw^T h.
  void predict(double h, NavMatrix<N>& P, FilterTransfer<N>* transfer = nullptr) const;
  // Joseph-form update with each measurement in turn; P stays symmetric.
  void update(std::span<const ScalarMeasurement> measurements, NavMatrix<N>& P,
              FilterTransfer<N>* transfer = nullptr) const;
  // Predict then update with `mode` at sub-step `s`. `scratch` is reused to avoid allocation.
  void step(NavigationMode mode, const SubStep& s, NavMatrix<N>& P,
            std::vector<ScalarMeasurement>& scratch, FilterTransfer<N>* transfer = nullptr) const;

  // What `predict` and `update` (with FilterTransfer::cross) do to a cross-covariance, without P:
  // the same operations, so the same bits. `gains` are those `update` recorded for the same
  // measurements (one per measurement, in order). The guidance modes of one edge share their
  // filter (P does not depend on the guidance), and only their cross-covariances differ.
  void predict_cross(double h, Eigen::Matrix<double, 6, N>& cross) const;
  void update_cross(std::span<const ScalarMeasurement> measurements,
                    std::span<const FilterGain<N>> gains, Eigen::Matrix<double, 6, N>& cross) const;

  const NavigationParams& params() const { return params_; }
  const MeasurementModel& model(NavigationMode mode) const { return *models_[int(mode)]; }

  // Initial covariance from standard deviations (position, velocity, and bias when N = 9).
  NavMatrix<N> initial_covariance(const Vec3& position_std, const Vec3& velocity_std) const;

 private:
  NavigationParams params_;
  std::array<std::shared_ptr<const MeasurementModel>, kNavigationModeCount> models_;
};

extern template class NavigationFilter<6>;
extern template class NavigationFilter<9>;

}  // namespace corridor
