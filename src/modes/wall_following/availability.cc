// Wall following flies an edge when a building face in the node's layer is within range and at
// most wall_angle_deg off the edge's direction (docs/model.md section 2): the face search is the
// availability maps' (`wall_for_edge`, precomputed per node and normal); the reference is the
// face as core/wall.h packs it.
#include "corridor/availability/availability_maps.h"

namespace corridor::modes::wall_following {

std::optional<GuidanceReference> edge_reference(const AvailabilityMaps& maps, NodeId node,
                                                const Vec3& u) {
  const std::optional<Wall> wall = maps.wall_for_edge(node, u);
  if (!wall) return std::nullopt;
  return to_reference(*wall);
}

}  // namespace corridor::modes::wall_following
