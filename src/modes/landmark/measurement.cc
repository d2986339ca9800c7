// The measurement model of the mode (docs/model.md section 4), compiled into corridor_navigation.
#include <memory>

#include "corridor/navigation/navigation_model.h"
#include "landmark.h"

namespace corridor::modes::landmark {
namespace {

// Landmark/INS: normalized image coordinates of each landmark seen by the downward camera.
class LandmarkModel final : public MeasurementModel {
 public:
  explicit LandmarkModel(const NavigationParams& params)
      : variance_(params.landmark_std * params.landmark_std) {}

  void append_measurements(const SubStep& s, std::vector<ScalarMeasurement>& out) const override {
    for (const Vec3& landmark : s.landmarks) {
      const Vec3 camera = camera_point(landmark, s.position);
      if (!in_view(camera)) continue;
      const double inverse_depth = 1.0 / camera.z();
      const double px = camera.x() * inverse_depth;
      const double py = camera.y() * inverse_depth;
      // -(1/c_z) [1 0 -p_x; 0 1 -p_y] diag(1, -1, -1), written out.
      ScalarMeasurement u;
      u.h(0) = -inverse_depth;
      u.h(2) = -inverse_depth * px;
      u.variance = variance_;
      out.push_back(u);
      ScalarMeasurement v;
      v.h(1) = inverse_depth;
      v.h(2) = -inverse_depth * py;
      v.variance = variance_;
      out.push_back(v);
    }
  }

 private:
  double variance_;
};

}  // namespace

std::unique_ptr<MeasurementModel> make_measurement_model(const NavigationParams& params) {
  return std::make_unique<LandmarkModel>(params);
}

}  // namespace corridor::modes::landmark
