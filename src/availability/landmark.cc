#include <algorithm>
#include <cmath>
#include <numbers>

#include "availability_detail.h"
#include "corridor/availability/availability_maps.h"

namespace corridor {
namespace availability_detail {

namespace {
// Relative slack so that a landmark exactly on the edge of the image (up to rounding of tan)
// counts as inside.
constexpr double kFovSlack = 1e-12;
}  // namespace

LandmarkCamera::LandmarkCamera(const std::array<double, 2>& camera_fov_deg)
    : tan_half_fov{std::tan(0.5 * camera_fov_deg[0] * std::numbers::pi / 180.0),
                   std::tan(0.5 * camera_fov_deg[1] * std::numbers::pi / 180.0)} {}

bool LandmarkCamera::in_view(const Vec3& p, const Vec3& l) const {
  // Downward camera: c = (r_x, -r_y, -r_z) with r = L - X (docs/model.md section 4).
  const Vec3 r = l - p;
  const double cz = -r.z();
  if (!(cz > 0.0)) return false;
  return std::abs(r.x()) <= tan_half_fov[0] * cz * (1.0 + kFovSlack) &&
         std::abs(r.y()) <= tan_half_fov[1] * cz * (1.0 + kFovSlack);
}

bool line_of_sight(const OccupancyMap& map, const Vec3& p, const Vec3& l) {
  const LatticeGeometry& g = map.geometry();
  const Vec3 delta = l - p;
  const double spacing = 0.5 * g.resolution.minCoeff();
  const int steps = std::max(1, int(std::ceil(delta.norm() / spacing)));
  // A landmark marks the surface it sits on, so the node holding it (and its neighbours within
  // one resolution) do not hide it.
  const Vec3 near_landmark = g.resolution * (1.0 + 1e-12);
  for (int m = 0; m <= steps; ++m) {
    const Vec3 q = p + (double(m) / double(steps)) * delta;
    if (((q - l).cwiseAbs().array() <= near_landmark.array()).all()) continue;
    if (map.occupied(g.nearest_unclamped(q))) return false;
  }
  return true;
}

}  // namespace availability_detail

bool landmark_visible(const OccupancyMap& map, const Vec3& p, const Vec3& l,
                      const AvailabilityParams& params) {
  const availability_detail::LandmarkCamera camera(params.camera_fov_deg);
  return camera.in_view(p, l) && availability_detail::line_of_sight(map, p, l);
}

}  // namespace corridor
