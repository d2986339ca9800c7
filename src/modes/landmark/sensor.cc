// Downward camera imaging known landmarks: normalized image coordinates of the true position.
#include "corridor/simulation/sensor.h"

#include <memory>

#include "landmark.h"

namespace corridor::modes::landmark {
namespace {

class LandmarkCamera final : public SimulatedSensor {
 public:
  explicit LandmarkCamera(const NavigationParams& params) : std_(params.landmark_std) {}

  void measure(const SensorContext& c, RunRandom& random, SensorFilter& filter) const override {
    const double variance = std_ * std_;
    for (const Vec3& landmark : c.landmarks) {
      const double noise_u = std_ * random.normal();
      const double noise_v = std_ * random.normal();
      // Image (c_x / c_z, c_y / c_z) of the landmark's position c in the camera frame.
      const Vec3 c_true = camera_point(landmark, c.truth.head<3>());
      const Vec3 c_prior = camera_point(landmark, c.prior.head<3>());
      if (!in_view(c_true) || !in_view(c_prior)) continue;  // no image
      const double depth = c_prior.z();
      const double px = c_prior.x() / depth;
      const double py = c_prior.y() / depth;
      RowVec6 hu = RowVec6::Zero();
      hu(0) = -1.0 / depth;
      hu(2) = -px / depth;
      RowVec6 hv = RowVec6::Zero();
      hv(1) = 1.0 / depth;
      hv(2) = -py / depth;
      const double reading_u = c_true.x() / c_true.z() + noise_u;
      const double reading_v = c_true.y() / c_true.z() + noise_v;
      const double predicted_u = px + hu.dot((filter.estimate() - c.prior).transpose());
      filter.update(hu, reading_u - predicted_u, variance);
      const double predicted_v = py + hv.dot((filter.estimate() - c.prior).transpose());
      filter.update(hv, reading_v - predicted_v, variance);
    }
  }

 private:
  double std_;
};

}  // namespace

std::unique_ptr<SimulatedSensor> make_sensor(const NavigationParams& params) {
  return std::make_unique<LandmarkCamera>(params);
}

}  // namespace corridor::modes::landmark
