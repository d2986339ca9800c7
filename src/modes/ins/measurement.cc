// The measurement model of the mode (docs/model.md section 4), compiled into corridor_navigation.
#include <memory>

#include "corridor/navigation/navigation_model.h"

namespace corridor::modes::ins {
namespace {

// INS-only: the INS runs open loop.
class InsOnlyModel final : public MeasurementModel {
 public:
  void append_measurements(const SubStep&, std::vector<ScalarMeasurement>&) const override {}
};

}  // namespace

std::unique_ptr<MeasurementModel> make_measurement_model(const NavigationParams& params) {
  (void)params;
  return std::make_unique<InsOnlyModel>();
}

}  // namespace corridor::modes::ins
