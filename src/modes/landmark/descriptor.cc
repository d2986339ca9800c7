// Landmark/INS (paper section III.D): image coordinates of known landmarks in the downward view.
#include "corridor/core/mode_descriptor.h"

namespace corridor::modes::landmark {

const NavigationModeDescriptor& descriptor() {
  static constexpr NavigationModeDescriptor kDescriptor{
      .label = "landmark/INS",
      .colour = {148, 103, 189},
      .kml_colour = "ff0e7fff",  // orange
      .reads_height_above_terrain = false,
      .reads_landmarks = true,
      .availability_title = "landmark",
      .availability_rule = "a landmark in the camera's view, in line of sight",
      .parameters = {},
  };
  return kDescriptor;
}

}  // namespace corridor::modes::landmark
