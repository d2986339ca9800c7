// Optical flow/INS's camera, shared by its measurement model and its sensor (docs/model.md
// section 4): a downward camera reads the velocity over the height above the terrain, V / h_g.
#pragma once

#include <cmath>

namespace corridor::modes::optical_flow {

// Whether the flow V / h_g is defined at height `height` above the terrain (m): above it, and
// finite (no terrain below). At or below the terrain the camera gives no measurement.
inline bool flow_defined(double height) { return height > 0.0 && std::isfinite(height); }

}  // namespace corridor::modes::optical_flow
