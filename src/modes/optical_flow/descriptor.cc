// Optical flow/INS (paper section III.C): a downward camera over flat ground measures V / h_g.
#include "corridor/core/mode_descriptor.h"

namespace corridor::modes::optical_flow {

const NavigationModeDescriptor& descriptor() {
  static constexpr NavigationModeDescriptor kDescriptor{
      .label = "optical flow/INS",
      .colour = {44, 160, 44},
      .kml_colour = "ffb4771f",  // blue
      .reads_height_above_terrain = true,
      .reads_landmarks = false,
      .availability_title = "optical flow",
      .availability_rule = "flat ground in the camera's view",
      .parameters = {},
  };
  return kDescriptor;
}

}  // namespace corridor::modes::optical_flow
