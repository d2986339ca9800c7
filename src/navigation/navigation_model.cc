#include "corridor/navigation/navigation_model.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>

#include "corridor/core/symmetrize.h"

// The measurement models and the EKF of docs/model.md section 4, on the nominal trajectory of an
// edge.
//
// Every measurement row is linearized on the edge's nominal trajectory (SubStep), never on an
// estimate, so the covariance a plan predicts depends only on the plan. Rows are written over
// [X; V]; the filter pads them with zeros for the bias state.
//
// Phi = I + F h is sparse (identity blocks times h), so Phi P Phi^T is applied as block
// operations instead of N x N products, and the Joseph update of a scalar measurement is a few
// rank-one corrections. Both are exact rewrites of the dense formulas, and the planner calls them
// millions of times per plan.

namespace corridor {

// Each registered navigation mode defines its model in src/modes/<name>/measurement.cc.
#define CORRIDOR_MODE_DECLARE(id, name)                                                     \
  namespace modes::name {                                                                   \
  std::unique_ptr<MeasurementModel> make_measurement_model(const NavigationParams& params); \
  }
CORRIDOR_NAVIGATION_MODES(CORRIDOR_MODE_DECLARE)
#undef CORRIDOR_MODE_DECLARE

std::unique_ptr<MeasurementModel> make_measurement_model(NavigationMode mode,
                                                         const NavigationParams& params) {
  using Factory = std::unique_ptr<MeasurementModel> (*)(const NavigationParams&);
#define CORRIDOR_MODE_ENTRY(id, name) &modes::name::make_measurement_model,
  static constexpr std::array<Factory, kNavigationModeCount> kFactories = {
      CORRIDOR_NAVIGATION_MODES(CORRIDOR_MODE_ENTRY)};
#undef CORRIDOR_MODE_ENTRY
  return kFactories[std::size_t(mode)](params);
}

namespace {

// M <- Phi M with Phi = [I hI 0; 0 I -hI; 0 0 I] (the last block row/column only when N = 9).
// The position rows read the old velocity rows, so they are updated first.
template <int N, class Derived>
void apply_phi_rows(double h, Eigen::MatrixBase<Derived>& m) {
  m.template middleRows<3>(0) += h * m.template middleRows<3>(3);
  if constexpr (N == 9) m.template middleRows<3>(3) -= h * m.template middleRows<3>(6);
}

// M <- M Phi^T, the same operation on columns.
template <int N, class Derived>
void apply_phi_transpose_cols(double h, Eigen::MatrixBase<Derived>& m) {
  m.template middleCols<3>(0) += h * m.template middleCols<3>(3);
  if constexpr (N == 9) m.template middleCols<3>(3) -= h * m.template middleCols<3>(6);
}

}  // namespace

template <int N>
NavigationFilter<N>::NavigationFilter(const NavigationParams& params) : params_(params) {
  for (int m = 0; m < kNavigationModeCount; ++m) {
    models_[std::size_t(m)] = make_measurement_model(NavigationMode(m), params_);
  }
}

template <int N>
void NavigationFilter<N>::predict(double h, NavMatrix<N>& P, FilterTransfer<N>* transfer) const {
  // Gw Q Gw^T h: the acceleration noise enters V (through -L_BI^T = -I, sign irrelevant for a
  // covariance) and the bias random walk enters b.
  const double accel_variance = params_.accel_std * params_.accel_std * h;
  if constexpr (N == 6) {
    // Phi P Phi^T in blocks: P_XX + h (P_XV + P_VX) + h^2 P_VV, P_XV + h P_VV, P_VV. Each block
    // is formed from symmetric parts, so P stays exactly symmetric.
    const Mat3 xv = P.template block<3, 3>(0, 3);
    const Mat3 vv = P.template block<3, 3>(3, 3);
    P.template block<3, 3>(0, 0) += h * (xv + xv.transpose()) + (h * h) * vv;
    P.template block<3, 3>(0, 3) = xv + h * vv;
    P.template block<3, 3>(3, 0) = P.template block<3, 3>(0, 3).transpose();
  } else {
    apply_phi_rows<N>(h, P);
    apply_phi_transpose_cols<N>(h, P);
    const double walk_variance = params_.bias_walk_std * params_.bias_walk_std * h;
    P.template block<3, 3>(6, 6).diagonal().array() += walk_variance;
    symmetrize(P);
  }
  P.template block<3, 3>(3, 3).diagonal().array() += accel_variance;
  if (transfer != nullptr) {
    if (transfer->track_transition) apply_phi_rows<N>(h, transfer->transition);
    if (transfer->cross != nullptr) apply_phi_transpose_cols<N>(h, *transfer->cross);
  }
}

namespace {

// One scalar measurement whose row has `Count` non-zero entries, at `support`. Rows are sparse
// (one entry for GPS, two for optical flow and landmarks) and zero over the bias: products with
// them are sums over their non-zero entries, the same numbers a dense product forms, and with the
// count known at compile time those sums are unrolled.
// Cov(y, x~) <- Cov(y, x~) (I - k h)^T for the scalar update of row m with gain k.
template <int N, int Count>
void cross_update(const ScalarMeasurement& m, const std::array<int, 6>& support,
                  const Eigen::Matrix<double, N, 1>& k, Eigen::Matrix<double, 6, N>& cross) {
  Vec6 cross_ht = Vec6::Zero();
  for (int t = 0; t < Count; ++t) {
    const int j = support[std::size_t(t)];
    cross_ht += m.h(j) * cross.col(j);
  }
  for (int c = 0; c < N; ++c) cross.col(c) -= k(c) * cross_ht;
}

// Returns R / (h P h^T + R), the share of the innovation variance the measurement's own noise
// is (1 when the update is skipped).
template <int N, int Count>
double joseph_update(const ScalarMeasurement& m, const std::array<int, 6>& support, NavMatrix<N>& P,
                     FilterTransfer<N>* transfer) {
  using Vec = Eigen::Matrix<double, N, 1>;
  Vec p_ht = Vec::Zero();  // P h^T
  for (int t = 0; t < Count; ++t) {
    const int j = support[std::size_t(t)];
    p_ht += m.h(j) * P.col(j);
  }
  double innovation_variance = m.variance;
  for (int t = 0; t < Count; ++t) {
    const int j = support[std::size_t(t)];
    innovation_variance += m.h(j) * p_ht(j);
  }
  // Only reachable with a non-positive variance, which the MeasurementModel contract forbids.
  if (!(innovation_variance > 0.0) || !std::isfinite(innovation_variance)) {
    if (transfer != nullptr && transfer->gains != nullptr) transfer->gains->emplace_back();
    return 1.0;
  }
  const Vec k = p_ht * (1.0 / innovation_variance);
  // Joseph form (I - k h) P (I - k h)^T + r k k^T as two products, with h P = (P h^T)^T:
  //   Q = (I - k h) P = P - k p^T,  then  Q (I - k h)^T + r k k^T = Q + (r k - Q h^T) k^T.
  // Forming Q first, as the product form does, keeps r when it is far below the prior: a
  // position fix 1e-18 times more precise than the prediction leaves P ~ r, where the expanded
  // form P - k p^T - p k^T + (h P h^T + r) k k^T cancels to rounding noise
  // (tests/guidance/covariance_robustness_test.cc). The result is symmetric up to rounding,
  // which is all the next measurement's h P = (P h^T)^T needs; the symmetrization after the last
  // one makes it exact. Q h^T only needs Q's columns on the row's support, so those are formed
  // first and both products are then applied in one pass over P, with the roundings of forming
  // all of Q.
  Vec q_ht = Vec::Zero();  // Q h^T
  for (int t = 0; t < Count; ++t) {
    const int j = support[std::size_t(t)];
    q_ht += m.h(j) * (P.col(j) - p_ht(j) * k);
  }
  const Vec correction = m.variance * k - q_ht;
  for (int c = 0; c < N; ++c) P.col(c) = (P.col(c) - p_ht(c) * k) + k(c) * correction;
  const double noise_share = m.variance / innovation_variance;
  if (transfer == nullptr) return noise_share;
  if (transfer->track_transition) {
    const Eigen::Matrix<double, 1, N> h_t = m.h * transfer->transition.template topRows<6>();
    transfer->transition.noalias() -= k * h_t;
  }
  if (transfer->cross != nullptr) cross_update<N, Count>(m, support, k, *transfer->cross);
  if (transfer->gains != nullptr) transfer->gains->push_back({k, true});
  return noise_share;
}

// The non-zero entries of a measurement row (at most 6), in order; returns their count.
int row_support(const ScalarMeasurement& m, std::array<int, 6>& support) {
  int count = 0;
  for (int j = 0; j < 6; ++j) {
    if (m.h(j) != 0.0) support[std::size_t(count++)] = j;
  }
  return count;
}

// Below this R / (h P h^T + R) an update can leave P indefinite by rounding alone: it shrinks
// the measured direction from the prior's scale to R's, while every entry it forms keeps an
// error of ~1e-16 of the prior's scale. Cross terms with that error break Cauchy-Schwarz
// against the tiny posterior variances, and the next measurement of a correlated state turns
// them into a negative variance (gps_std 1e-6 after accel_std 1e3, with vio's velocity fix:
// P_zz = -1.7e-10 where R = 1e-12; tests/guidance/covariance_robustness_test.cc). Such an update
// is followed by a check, and P by its nearest positive semi-definite matrix when it failed.
// Measurements a prediction does not dwarf by eight orders of magnitude (every suite scenario)
// never reach it, so their plans keep the plain Joseph update's bytes.
constexpr double kRoundingDominatedNoiseShare = 1e-8;

}  // namespace

template <int N>
void NavigationFilter<N>::update(std::span<const ScalarMeasurement> measurements, NavMatrix<N>& P,
                                 FilterTransfer<N>* transfer) const {
  double smallest_noise_share = 1.0;
  for (const ScalarMeasurement& m : measurements) {
    std::array<int, 6> support{};
    const int count = row_support(m, support);
    double share = 1.0;
    switch (count) {
      case 0:
        // A zero row carries no information.
        if (transfer != nullptr && transfer->gains != nullptr) transfer->gains->emplace_back();
        break;
      case 1:
        share = joseph_update<N, 1>(m, support, P, transfer);
        break;
      case 2:
        share = joseph_update<N, 2>(m, support, P, transfer);
        break;
      case 3:
        share = joseph_update<N, 3>(m, support, P, transfer);
        break;
      case 4:
        share = joseph_update<N, 4>(m, support, P, transfer);
        break;
      case 5:
        share = joseph_update<N, 5>(m, support, P, transfer);
        break;
      default:
        share = joseph_update<N, 6>(m, support, P, transfer);
        break;
    }
    smallest_noise_share = std::min(smallest_noise_share, share);
  }
  if (!measurements.empty()) symmetrize(P);
  if (smallest_noise_share < kRoundingDominatedNoiseShare) nearest_psd(P);
}

template <int N>
void NavigationFilter<N>::step(NavigationMode mode, const SubStep& s, NavMatrix<N>& P,
                               std::vector<ScalarMeasurement>& scratch,
                               FilterTransfer<N>* transfer) const {
  scratch.clear();
  predict(s.h, P, transfer);
  model(mode).append_measurements(s, scratch);
  update(std::span<const ScalarMeasurement>(scratch), P, transfer);
}

template <int N>
void NavigationFilter<N>::predict_cross(double h, Eigen::Matrix<double, 6, N>& cross) const {
  apply_phi_transpose_cols<N>(h, cross);
}

template <int N>
void NavigationFilter<N>::update_cross(std::span<const ScalarMeasurement> measurements,
                                       std::span<const FilterGain<N>> gains,
                                       Eigen::Matrix<double, 6, N>& cross) const {
  for (std::size_t i = 0; i < measurements.size(); ++i) {
    if (!gains[i].applied) continue;
    const ScalarMeasurement& m = measurements[i];
    std::array<int, 6> support{};
    switch (row_support(m, support)) {
      case 1:
        cross_update<N, 1>(m, support, gains[i].k, cross);
        break;
      case 2:
        cross_update<N, 2>(m, support, gains[i].k, cross);
        break;
      case 3:
        cross_update<N, 3>(m, support, gains[i].k, cross);
        break;
      case 4:
        cross_update<N, 4>(m, support, gains[i].k, cross);
        break;
      case 5:
        cross_update<N, 5>(m, support, gains[i].k, cross);
        break;
      default:
        cross_update<N, 6>(m, support, gains[i].k, cross);
        break;
    }
  }
}

template <int N>
NavMatrix<N> NavigationFilter<N>::initial_covariance(const Vec3& position_std,
                                                     const Vec3& velocity_std) const {
  Eigen::Matrix<double, N, 1> variance;
  variance.template head<3>() = position_std.cwiseProduct(position_std);
  variance.template segment<3>(3) = velocity_std.cwiseProduct(velocity_std);
  if constexpr (N == 9) {
    variance.template tail<3>().setConstant(params_.initial_bias_std * params_.initial_bias_std);
  }
  return variance.asDiagonal();
}

template class NavigationFilter<6>;
template class NavigationFilter<9>;

}  // namespace corridor
