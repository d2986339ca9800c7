// The accepted range of every number of a scenario (docs/formats.md, "Parameter ranges"): wide
// enough for any vehicle and city (speeds from a crawl to an airliner's, noise from a survey
// GNSS to no sensor at all), narrow enough that every product the planner forms stays finite in
// a double (covariances grow like accel_std^2 T^3, the costs like their square roots times the
// length) and that no edge needs more than kMaxSubstepsPerEdge sub-steps. The edge checks of the
// search still treat any non-finite number as unsafe; these ranges make it not happen.
//
// One table for both checks of a scenario: the YAML reader refuses a value out of range where it
// reads it (with the file's line), `validate` refuses the same value in a Scenario built in code,
// both with the words below ("expected a number in [0.01, 1000] (m/s)").
#pragma once

#include <string>

namespace corridor {

// The accepted range of a number, with the words that describe it in messages ("> 0").
struct ParameterRange {
  double lo = -1e308;
  double hi = 1e308;
  bool lo_open = false;
  bool hi_open = false;
  const char* words = "";  // e.g. "> 0", "in (0, 180)"; empty for any finite number

  constexpr bool contains(double v) const {
    return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  }
};

// "a number in [0.01, 1000] (m/s)": what a message says was expected.
std::string expected_number_words(const ParameterRange& range);

namespace ranges {
inline constexpr ParameterRange kAngleUpTo180{0.0, 180.0, false, false, "in [0, 180]"};
inline constexpr ParameterRange kFieldOfView{0.0, 180.0, true, true, "in (0, 180)"};
inline constexpr ParameterRange kWallAngle{0.0, 90.0, false, false, "in [0, 90]"};
inline constexpr ParameterRange kCoordinate{-1e8, 1e8, false, false, "in [-1e8, 1e8] (m)"};
inline constexpr ParameterRange kResolution{0.01, 1000.0, false, false, "in [0.01, 1000] (m)"};
inline constexpr ParameterRange kSpeed{0.01, 1000.0, false, false, "in [0.01, 1000] (m/s)"};
inline constexpr ParameterRange kSafetyDistance{0.001, 1e4, false, false, "in [0.001, 10000] (m)"};
inline constexpr ParameterRange kInitialPositionStd{0.0, 1e4, false, false, "in [0, 10000] (m)"};
inline constexpr ParameterRange kInitialVelocityStd{0.0, 1000.0, false, false,
                                                    "in [0, 1000] (m/s)"};
inline constexpr ParameterRange kElevationVariance{0.0, 1e8, false, false, "in [0, 1e8] (m^2)"};
inline constexpr ParameterRange kWallRange{0.0, 1000.0, true, false, "in (0, 1000] (m)"};
inline constexpr ParameterRange kMeasurementStd{1e-6, 1e4, false, false, "in [1e-6, 10000]"};
inline constexpr ParameterRange kAccelStd{1e-6, 1000.0, false, false, "in [1e-6, 1000] (m/s^2)"};
inline constexpr ParameterRange kProcessStd{0.0, 1000.0, false, false, "in [0, 1000]"};
inline constexpr ParameterRange kGain{1e-6, 1e4, false, false, "in [1e-6, 10000]"};
inline constexpr ParameterRange kSubstep{0.001, 10.0, false, false, "in [0.001, 10] (s)"};
inline constexpr int kMaxGpsPeriod = 1'000'000;
// The filter steps each edge in ceil(T / substep_s) sub-steps; a crawl across a coarse lattice
// at a fine step would make every edge (and the set-up's precomputed runs) arbitrarily long.
inline constexpr double kMaxSubstepsPerEdge = 10'000;
}  // namespace ranges

}  // namespace corridor
