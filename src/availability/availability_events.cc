// The in-flight edits of the availability maps (issue 18): what the vehicle observed not to be
// as mapped. Kept apart from the computation: they only clear what compute() set.
#include <algorithm>

#include "corridor/availability/availability_maps.h"

namespace corridor {

void AvailabilityMaps::remove_navigation(NodeId node, NavigationMode mode) {
  // INS is the filter itself: it cannot fail while the vehicle flies.
  if (mode == NavigationMode::kIns) return;
  navigation_mask_[node] = std::uint8_t(navigation_mask_[node] & ~bit(mode));
}

void AvailabilityMaps::remove_landmark(std::uint32_t landmark) {
  std::vector<std::uint32_t> kept;
  kept.reserve(landmark_indices_.size());
  std::uint32_t begin = 0;
  for (std::size_t node = 0; node + 1 < landmark_offsets_.size(); ++node) {
    const std::uint32_t end = landmark_offsets_[node + 1];
    const std::size_t before = kept.size();
    for (std::uint32_t i = begin; i < end; ++i) {
      if (landmark_indices_[i] != landmark) kept.push_back(landmark_indices_[i]);
    }
    if (kept.size() == before && end > begin)
      remove_navigation(NodeId(node), NavigationMode::kLandmark);
    begin = end;
    landmark_offsets_[node + 1] = std::uint32_t(kept.size());
  }
  landmark_indices_ = std::move(kept);
}

void AvailabilityMaps::remove_walls(NodeId node) { face_slot_[node] = kNoFaces; }

}  // namespace corridor
