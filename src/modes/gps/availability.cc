// GPS needs an open sky (docs/model.md section 2): a sky-view angle above the threshold.
#include <memory>
#include <numbers>

#include "corridor/availability/availability_maps.h"

namespace corridor::modes::gps {
namespace {

class OpenSky final : public AvailabilityRule {
 public:
  explicit OpenSky(double threshold_rad) : threshold_rad_(threshold_rad) {}
  bool available(const AvailabilityProbe& probe) const override {
    return probe.sky_view_rad > threshold_rad_;
  }

 private:
  double threshold_rad_;
};

}  // namespace

std::unique_ptr<AvailabilityRule> make_availability_rule(const OccupancyMap&,
                                                         const AvailabilityParams& params) {
  return std::make_unique<OpenSky>(params.gps_sky_view_deg * std::numbers::pi / 180.0);
}

}  // namespace corridor::modes::gps
