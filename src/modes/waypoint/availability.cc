// Waypoint tracking needs no reference: it flies wherever the navigation does.
#include "corridor/availability/availability_maps.h"

namespace corridor::modes::waypoint {

std::optional<GuidanceReference> edge_reference(const AvailabilityMaps& /*maps*/, NodeId /*node*/,
                                                const Vec3& /*u*/) {
  return GuidanceReference(GuidanceMode::kWaypoint, {});
}

}  // namespace corridor::modes::waypoint
