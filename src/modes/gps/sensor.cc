// GPS receiver: position and velocity with white noise, every gps_period_substeps sub-steps.
#include "corridor/simulation/sensor.h"

#include <algorithm>
#include <array>
#include <memory>

namespace corridor::modes::gps {
namespace {

class Receiver final : public SimulatedSensor {
 public:
  explicit Receiver(const NavigationParams& params)
      : period_(std::max(1, params.gps_period_substeps)), std_(params.gps_std) {}

  void measure(const SensorContext& c, RunRandom& random, SensorFilter& filter) const override {
    if (c.substep % period_ != 0) return;
    for (int k = 0; k < 6; ++k) {
      const double std = std_[std::size_t(k)];
      const double reading = c.truth(k) + std * random.normal();
      RowVec6 H = RowVec6::Zero();
      H(k) = 1.0;
      filter.update(H, reading - filter.estimate()(k), std * std);
    }
  }

 private:
  int period_;
  std::array<double, 6> std_;
};

}  // namespace

std::unique_ptr<SimulatedSensor> make_sensor(const NavigationParams& params) {
  return std::make_unique<Receiver>(params);
}

}  // namespace corridor::modes::gps
