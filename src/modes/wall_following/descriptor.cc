// Wall following (paper section IV.B): the vehicle holds its distance to a building face by range
// and optical flow of the wall. Its per-edge reference is the followed face (core/wall.h: the
// layout of its values); plan files carry it as the node's "wall" object (docs/formats.md).
#include "corridor/core/mode_descriptor.h"

namespace corridor::modes::wall_following {

const GuidanceModeDescriptor& descriptor() {
  // The keys and their order are fixed by docs/formats.md (the writer's order).
  static constexpr GuidanceReferenceField kPlanFields[] = {
      {.key = "normal", .offset = 0, .count = 3, .required = true},
      {.key = "distance", .offset = 3, .count = 1, .required = true},
      {.key = "face_centre", .offset = 4, .count = 3, .required = false},
  };
  static constexpr GuidanceModeDescriptor kDescriptor{
      .label = "wall-following guidance",
      .short_label = "wall",
      .needs_edge_reference = true,
      .reads_estimate = false,
      .loop_value_count = 4,  // normal and distance
      .unavailable_text = "no wall to follow",
      .plan_key = "wall",
      .plan_fields = kPlanFields,
  };
  return kDescriptor;
}

}  // namespace corridor::modes::wall_following
