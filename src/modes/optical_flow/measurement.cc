// The measurement model of the mode (docs/model.md section 4), compiled into corridor_navigation.
#include <array>
#include <memory>

#include "corridor/navigation/navigation_model.h"
#include "optical_flow.h"

namespace corridor::modes::optical_flow {
namespace {

// Optical flow/INS: the downward camera measures V / h_g (1/s), h_g the height above terrain.
// d(V/h_g)/dZ = -V/h_g^2 (h_g grows with Z), d(V/h_g)/dV = I/h_g.
class OpticalFlowModel final : public MeasurementModel {
 public:
  explicit OpticalFlowModel(const NavigationParams& params) {
    for (std::size_t k = 0; k < 3; ++k) {
      variance_[k] = params.optical_flow_std[k] * params.optical_flow_std[k];
    }
  }

  void append_measurements(const SubStep& s, std::vector<ScalarMeasurement>& out) const override {
    const double height = s.height_above_terrain;
    if (!flow_defined(height)) return;
    const double inverse_height = 1.0 / height;
    for (int k = 0; k < 3; ++k) {
      ScalarMeasurement m;
      m.h(2) = -s.velocity(k) * inverse_height * inverse_height;
      m.h(3 + k) = inverse_height;
      m.variance = variance_[std::size_t(k)];
      out.push_back(m);
    }
  }

 private:
  std::array<double, 3> variance_{};
};

}  // namespace

std::unique_ptr<MeasurementModel> make_measurement_model(const NavigationParams& params) {
  return std::make_unique<OpticalFlowModel>(params);
}

}  // namespace corridor::modes::optical_flow
