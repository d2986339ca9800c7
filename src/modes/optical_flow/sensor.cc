// Downward optical-flow camera: V / h_g of the true state, h_g the true height above terrain.
#include "corridor/simulation/sensor.h"

#include <array>
#include <memory>

#include "optical_flow.h"

namespace corridor::modes::optical_flow {
namespace {

class FlowCamera final : public SimulatedSensor {
 public:
  explicit FlowCamera(const NavigationParams& params) : std_(params.optical_flow_std) {}

  void measure(const SensorContext& c, RunRandom& random, SensorFilter& filter) const override {
    const double true_height = c.map->height_above_terrain(c.truth.head<3>());
    const double prior_height = c.map->height_above_terrain(c.prior.head<3>());
    // Drawn in sequence (z, y, x: the order GCC evaluated the former one-call form in, so that
    // runs keep their draws) and before the test below, so that every sub-step draws three.
    const double z_draw = random.normal();
    const double y_draw = random.normal();
    const double x_draw = random.normal();
    const Vec3 noise(std_[0] * x_draw, std_[1] * y_draw, std_[2] * z_draw);
    if (!flow_defined(true_height) || !flow_defined(prior_height)) return;
    for (int k = 0; k < 3; ++k) {
      const double reading = c.truth(3 + k) / true_height + noise(k);
      RowVec6 H = RowVec6::Zero();
      H(2) = -c.prior(3 + k) / (prior_height * prior_height);
      H(3 + k) = 1.0 / prior_height;
      const double predicted =
          c.prior(3 + k) / prior_height + H.dot((filter.estimate() - c.prior).transpose());
      const double std = std_[std::size_t(k)];
      filter.update(H, reading - predicted, std * std);
    }
  }

 private:
  std::array<double, 3> std_;
};

}  // namespace

std::unique_ptr<SimulatedSensor> make_sensor(const NavigationParams& params) {
  return std::make_unique<FlowCamera>(params);
}

}  // namespace corridor::modes::optical_flow
