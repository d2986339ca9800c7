// Landmark/INS's camera, shared by its measurement model and its sensor (docs/model.md section 4):
// a downward (nadir) camera images known landmarks in normalized image coordinates
// (c_x / c_z, c_y / c_z) of the landmark's position c in the camera frame.
//
// The projection's Jacobian is written out in each file (the model's at the nominal position,
// the sensor's at its linearization point): the two round differently (x (1 / z) against x / z),
// and the plans and the Monte Carlo results each keep their own bytes.
#pragma once

#include "corridor/core/types.h"

namespace corridor::modes::landmark {

// `landmark` in the frame of the camera at `position` (map frame, m): x along world x, y along
// world -y, z (the optical axis) down.
inline Vec3 camera_point(const Vec3& landmark, const Vec3& position) {
  const Vec3 relative = landmark - position;
  return {relative.x(), -relative.y(), -relative.z()};
}

// Whether a point in the camera frame has an image: below the camera plane. A landmark at or
// above it has no projection (the division by c_z) and gives no measurement.
inline bool in_view(const Vec3& camera) { return camera.z() > 0.0; }

}  // namespace corridor::modes::landmark
