// VIO/INS's numbers, shared by its measurement model, its sensor and its availability rule
// (docs/model.md section 4, "VIO/INS").
//
// Error model. The VIO reports the velocity V with white noise v ~ N(0, diag(s_x^2, s_y^2,
// s_z^2)) every sub-step of length h, with
//     s_a^2 = q_a max(V0, v_min) / h,   q_a = (rho_a / 100)^2 d_ref   (m^2 per m flown),
// rho_a the drift in per cent of the distance (horizontal for x and y, vertical for z) at the
// reference distance d_ref, V0 the nominal speed and v_min = 0.5 m/s (a hovering VIO still
// tracks with some noise: the floor keeps R > 0). Integrating those readings over a distance d
// gives a position error of variance q_a d, i.e. rho_a % of d_ref at d = d_ref, growing as
// sqrt(d): a random walk in the distance flown, independent of the sub-step and of the speed.
// The filter fuses them with the INS prediction, so P stays at or below that bound.
#pragma once

#include <algorithm>
#include <array>

#include "corridor/core/mode_descriptor.h"

namespace corridor::modes::vio {

inline constexpr double kMinSpeed = 0.5;  // m/s, v_min

// Indices of the `noise` section's parameters (descriptor.cc's order).
inline constexpr std::size_t kDriftPercent = 0;
inline constexpr std::size_t kVerticalDriftPercent = 1;
inline constexpr std::size_t kDriftDistance = 2;
// Indices of the `availability` section's parameters.
inline constexpr std::size_t kTextureRange = 0;
inline constexpr std::size_t kMinTexturedArea = 1;

// q_a per axis, m^2 per m flown.
inline std::array<double, 3> drift_rate(const ModeParameterValues& noise) {
  const double d_ref = noise.value(NavigationMode::kVio, kDriftDistance);
  const double horizontal = noise.value(NavigationMode::kVio, kDriftPercent) / 100.0;
  const double vertical = noise.value(NavigationMode::kVio, kVerticalDriftPercent) / 100.0;
  return {horizontal * horizontal * d_ref, horizontal * horizontal * d_ref,
          vertical * vertical * d_ref};
}

// s_a^2 of one velocity reading at nominal speed `speed` (m/s) over a sub-step of `h` s.
inline double velocity_variance(double q, double speed, double h) {
  return q * std::max(speed, kMinSpeed) / h;
}

}  // namespace corridor::modes::vio
