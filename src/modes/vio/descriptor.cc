// VIO/INS: visual-inertial odometry (docs/extending.md's worked example, docs/model.md section 4).
//
// A visual-inertial odometry front end (a forward camera tracked against the same IMU) reports
// the vehicle's velocity; fused with the INS, the position error grows as a random walk in the
// distance flown, the way VIO benchmarks report drift: a percentage of the distance travelled
// (relative translation error over sub-trajectories of a given length, Zhang & Scaramuzza 2018;
// the EuRoC comparison of Delmerico & Scaramuzza, ICRA 2018, reports it for the common VIO
// pipelines). It works where the camera sees textured surfaces close enough for parallax.
#include "corridor/core/mode_descriptor.h"

namespace corridor::modes::vio {
namespace {

using Section = ModeParameter::Section;

// Order within each section is the value order measurement.cc and availability.cc read.
constexpr ModeParameter kParameters[] = {
    {Section::kNoise, "vio_drift_percent", 1.0, 0.0, 100.0, true, false, "in (0, 100] (%)"},
    {Section::kNoise, "vio_vertical_drift_percent", 1.0, 0.0, 100.0, true, false,
     "in (0, 100] (%)"},
    {Section::kNoise, "vio_drift_distance", 100.0, 0.0, 1e5, true, false, "in (0, 100000] (m)"},
    {Section::kAvailability, "vio_texture_range", 30.0, 0.0, 1000.0, true, false,
     "in (0, 1000] (m)"},
    {Section::kAvailability, "vio_min_textured_area", 200.0, 0.0, 1e8, false, false,
     "in [0, 1e8] (m^2)"},
};

}  // namespace

const NavigationModeDescriptor& descriptor() {
  static constexpr NavigationModeDescriptor kDescriptor{
      .label = "VIO/INS",
      .colour = {23, 190, 207},  // cyan
      .kml_colour = "ffcfbe17",
      .reads_height_above_terrain = false,
      .reads_landmarks = false,
      .availability_title = "VIO",
      .availability_rule = "textured surface within the camera's range",
      .parameters = kParameters,
  };
  return kDescriptor;
}

}  // namespace corridor::modes::vio
