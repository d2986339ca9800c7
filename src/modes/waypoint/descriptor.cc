// Waypoint tracking (paper section IV.A): the vehicle tracks the next waypoint on its own
// estimate; available wherever the navigation is, with no per-edge reference.
#include "corridor/core/mode_descriptor.h"

namespace corridor::modes::waypoint {

const GuidanceModeDescriptor& descriptor() {
  static constexpr GuidanceModeDescriptor kDescriptor{
      .label = "waypoint tracking guidance",
      .short_label = "wp",
      .needs_edge_reference = false,
      .reads_estimate = true,
      .loop_value_count = 0,
      .unavailable_text = "",
      .plan_key = "",
      .plan_fields = {},
  };
  return kDescriptor;
}

}  // namespace corridor::modes::waypoint
