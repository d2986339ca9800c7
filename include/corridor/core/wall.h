// A wall face as wall-following guidance sees it (paper section IV.B, docs/model.md section 2):
// the reference of the wall_following guidance mode (core/guidance_reference.h). Only that
// mode's code (src/modes/wall_following/: its closed loop and its simulated loop), the
// availability maps that find faces and the exports name it; the search, the smoother, the
// simulator and the plan files carry it as an opaque GuidanceReference.
#pragma once

#include <array>
#include <optional>

#include "corridor/core/guidance_reference.h"
#include "corridor/core/types.h"

namespace corridor {

// The face of a building node that an edge follows. The wall frame has x along the wall, y toward
// the wall (y = -distance at the vehicle) and z up.
struct Wall {
  Vec3 normal = Vec3::UnitX();      // unit, horizontal, pointing from the wall to the free side
  double distance = 0.0;            // d-hat: perpendicular distance from the face to the node, m
  Vec3 face_centre = Vec3::Zero();  // centre c of the face, m
};

// The wall as wall following's GuidanceReference. Layout of the values (map frame, m): normal
// x, y, z; distance; face centre x, y, z. The closed loop reads the first four (normal and
// distance), the plan file's "wall" object all seven (docs/formats.md).
inline GuidanceReference to_reference(const Wall& wall) {
  const std::array<double, 7> values{
      wall.normal.x(),      wall.normal.y(),      wall.normal.z(),     wall.distance,
      wall.face_centre.x(), wall.face_centre.y(), wall.face_centre.z()};
  return GuidanceReference(GuidanceMode::kWallFollowing, values);
}

// The wall of a reference made by to_reference (or read from a plan file's "wall" object).
// Precondition: reference.mode() == GuidanceMode::kWallFollowing.
inline Wall wall_of(const GuidanceReference& reference) {
  return Wall{Vec3(reference.value(0), reference.value(1), reference.value(2)), reference.value(3),
              Vec3(reference.value(4), reference.value(5), reference.value(6))};
}

// The wall of a plan node's or an edge's reference when it is wall following's, else nullopt.
inline std::optional<Wall> followed_wall(const std::optional<GuidanceReference>& reference) {
  if (!reference || reference->mode() != GuidanceMode::kWallFollowing) return std::nullopt;
  return wall_of(*reference);
}

}  // namespace corridor
