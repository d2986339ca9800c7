// The simulated VIO: the true velocity with the white noise of vio.h.
#include "corridor/simulation/sensor.h"

#include <array>
#include <cmath>
#include <memory>

#include "vio.h"

namespace corridor::modes::vio {
namespace {

class VisualInertialOdometry final : public SimulatedSensor {
 public:
  explicit VisualInertialOdometry(const NavigationParams& params)
      : rate_(drift_rate(params.mode_parameters)) {}

  void measure(const SensorContext& c, RunRandom& random, SensorFilter& filter) const override {
    const double speed = c.reference_velocity.norm();
    for (int k = 0; k < 3; ++k) {
      const double variance = velocity_variance(rate_[std::size_t(k)], speed, c.h);
      const double reading = c.truth(3 + k) + std::sqrt(variance) * random.normal();
      RowVec6 H = RowVec6::Zero();
      H(3 + k) = 1.0;
      filter.update(H, reading - filter.estimate()(3 + k), variance);
    }
  }

 private:
  std::array<double, 3> rate_;
};

}  // namespace

std::unique_ptr<SimulatedSensor> make_sensor(const NavigationParams& params) {
  return std::make_unique<VisualInertialOdometry>(params);
}

}  // namespace corridor::modes::vio
