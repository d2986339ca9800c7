// A wall face as wall-following guidance sees it (paper section IV.B, docs/model.md section 2).
#pragma once

#include "corridor/core/types.h"

namespace corridor {

// The face of a building node that an edge follows. The wall frame has x along the wall, y toward
// the wall (y = -distance at the vehicle) and z up.
struct Wall {
  Vec3 normal = Vec3::UnitX();      // unit, horizontal, pointing from the wall to the free side
  double distance = 0.0;            // d-hat: perpendicular distance from the face to the node, m
  Vec3 face_centre = Vec3::Zero();  // centre c of the face, m
};

}  // namespace corridor
