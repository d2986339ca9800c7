// The measurement model of the mode (docs/model.md section 4), compiled into corridor_navigation.
#include <array>
#include <memory>

#include "corridor/navigation/navigation_model.h"

namespace corridor::modes::gps {
namespace {

// GPS/INS: position and velocity, every `gps_period_substeps` sub-steps of an edge.
class GpsModel final : public MeasurementModel {
 public:
  explicit GpsModel(const NavigationParams& params)
      // A period below one would never divide the index; read it as "every sub-step".
      : period_(params.gps_period_substeps < 1 ? 1 : params.gps_period_substeps) {
    for (std::size_t k = 0; k < 6; ++k) variance_[k] = params.gps_std[k] * params.gps_std[k];
  }

  void append_measurements(const SubStep& s, std::vector<ScalarMeasurement>& out) const override {
    if (s.index % period_ != 0) return;
    for (int k = 0; k < 6; ++k) {
      ScalarMeasurement m;
      m.h(k) = 1.0;
      m.variance = variance_[std::size_t(k)];
      out.push_back(m);
    }
  }

 private:
  int period_;
  std::array<double, 6> variance_{};
};

}  // namespace

std::unique_ptr<MeasurementModel> make_measurement_model(const NavigationParams& params) {
  return std::make_unique<GpsModel>(params);
}

}  // namespace corridor::modes::gps
