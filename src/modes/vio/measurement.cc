// VIO/INS's measurement model: the velocity reading of vio.h, every sub-step.
#include <array>
#include <memory>

#include "corridor/navigation/navigation_model.h"
#include "vio.h"

namespace corridor::modes::vio {
namespace {

class VelocityModel final : public MeasurementModel {
 public:
  explicit VelocityModel(const NavigationParams& params)
      : rate_(drift_rate(params.mode_parameters)) {}

  void append_measurements(const SubStep& s, std::vector<ScalarMeasurement>& out) const override {
    const double speed = s.velocity.norm();
    for (int k = 0; k < 3; ++k) {
      ScalarMeasurement m;
      m.h(3 + k) = 1.0;
      m.variance = velocity_variance(rate_[std::size_t(k)], speed, s.h);
      out.push_back(m);
    }
  }

 private:
  std::array<double, 3> rate_;
};

}  // namespace

std::unique_ptr<MeasurementModel> make_measurement_model(const NavigationParams& params) {
  return std::make_unique<VelocityModel>(params);
}

}  // namespace corridor::modes::vio
