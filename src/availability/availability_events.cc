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
  // The members of landmark_nodes_ in node order: the r-th owns offsets [r, r + 1).
  std::size_t r = 0;
  const std::size_t count = geometry_.node_count();
  for (std::size_t node = 0; node < count && r + 1 < landmark_offsets_.size(); ++node) {
    if (!landmark_nodes_.contains(NodeId(node))) continue;
    const std::uint32_t begin = landmark_offsets_[r];
    const std::uint32_t end = landmark_offsets_[r + 1];
    landmark_offsets_[r] = std::uint32_t(kept.size());
    const std::size_t before = kept.size();
    for (std::uint32_t i = begin; i < end; ++i) {
      if (landmark_indices_[i] != landmark) kept.push_back(landmark_indices_[i]);
    }
    if (kept.size() == before && end > begin)
      remove_navigation(NodeId(node), NavigationMode::kLandmark);
    ++r;
  }
  landmark_offsets_.back() = std::uint32_t(kept.size());
  landmark_indices_ = std::move(kept);
}

void AvailabilityMaps::remove_walls(NodeId node) {
  if (face_nodes_.contains(node)) face_buildings_[face_nodes_.rank(node)].fill(kNoFace);
}

}  // namespace corridor
