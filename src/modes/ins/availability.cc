// INS-only needs no sensor: available at every free node.
#include <memory>

#include "corridor/availability/availability_maps.h"

namespace corridor::modes::ins {
namespace {

class Everywhere final : public AvailabilityRule {
 public:
  bool available(const AvailabilityProbe&) const override { return true; }
};

}  // namespace

std::unique_ptr<AvailabilityRule> make_availability_rule(const OccupancyMap&,
                                                         const AvailabilityParams&) {
  return std::make_unique<Everywhere>();
}

}  // namespace corridor::modes::ins
