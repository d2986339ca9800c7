// GPS/INS (paper section III.B): position and velocity fixes where the sky view is open enough.
#include "corridor/core/mode_descriptor.h"

namespace corridor::modes::gps {

const NavigationModeDescriptor& descriptor() {
  static constexpr NavigationModeDescriptor kDescriptor{
      .label = "GPS/INS",
      .colour = {31, 119, 180},
      .kml_colour = "ff2ca02c",  // green
      .reads_height_above_terrain = false,
      .reads_landmarks = false,
      .availability_title = "GPS",
      .availability_rule = "sky-view angle above availability.gps_sky_view_deg",
      .parameters = {},
  };
  return kDescriptor;
}

}  // namespace corridor::modes::gps
