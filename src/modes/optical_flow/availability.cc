// Optical flow needs flat ground in the downward camera's footprint (docs/model.md section 2);
// the sweep computes that test with prefix sums (AvailabilityProbe::flat_ground).
#include <memory>

#include "corridor/availability/availability_maps.h"

namespace corridor::modes::optical_flow {
namespace {

class FlatGround final : public AvailabilityRule {
 public:
  bool available(const AvailabilityProbe& probe) const override { return probe.flat_ground; }
};

}  // namespace

std::unique_ptr<AvailabilityRule> make_availability_rule(const OccupancyMap&,
                                                         const AvailabilityParams&) {
  return std::make_unique<FlatGround>();
}

}  // namespace corridor::modes::optical_flow
