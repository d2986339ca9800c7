// Landmark navigation needs a known landmark in the downward camera's view, in line of sight
// (docs/model.md section 2); the sweep lists them per node (AvailabilityMaps::visible_landmarks).
#include <memory>

#include "corridor/availability/availability_maps.h"

namespace corridor::modes::landmark {
namespace {

class LandmarkInView final : public AvailabilityRule {
 public:
  bool available(const AvailabilityProbe& probe) const override {
    return probe.visible_landmarks > 0;
  }
};

}  // namespace

std::unique_ptr<AvailabilityRule> make_availability_rule(const OccupancyMap&,
                                                         const AvailabilityParams&) {
  return std::make_unique<LandmarkInView>();
}

}  // namespace corridor::modes::landmark
