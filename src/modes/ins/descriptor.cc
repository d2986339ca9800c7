// INS-only (paper section III.A): the INS runs open loop; available everywhere.
#include "corridor/core/mode_descriptor.h"

namespace corridor::modes::ins {

const NavigationModeDescriptor& descriptor() {
  static constexpr NavigationModeDescriptor kDescriptor{
      .label = "INS only",
      .colour = {214, 39, 40},
      .kml_colour = "ff2828d6",  // red
      .reads_height_above_terrain = false,
      .reads_landmarks = false,
      .availability_title = "",
      .availability_rule = "",
      .parameters = {},
  };
  return kDescriptor;
}

}  // namespace corridor::modes::ins
