#include "corridor/guidance/guidance_model.h"

#include <Eigen/Geometry>

#include "corridor/guidance/execution_model.h"

// The guidance layer's side of the guidance-mode registry: the building blocks every law uses
// and the factory over the registered modes. Each law is in src/modes/<name>/closed_loop.cc.

namespace corridor {

// I + h A~, A~ = [0 I; -Kp -Kd].
Mat6 closed_loop_transition(double h, const Mat3& kp, const Mat3& kd) {
  Mat6 transition = Mat6::Identity();
  transition.block<3, 3>(0, 3) = h * Mat3::Identity();
  transition.block<3, 3>(3, 0) = -h * kp;
  transition.block<3, 3>(3, 3) = Mat3::Identity() - h * kd;
  return transition;
}

// B Qg B^T h: the disturbance acceleration acts on the velocity error only.
Mat6 disturbance_noise(double h, double process_std) {
  Mat6 noise = Mat6::Zero();
  noise.block<3, 3>(3, 3).diagonal().setConstant(process_std * process_std * h);
  return noise;
}

Mat3 world_to_wall(const Vec3& normal) {
  const Vec3 y_axis = -normal;
  const Vec3 z_axis = Vec3::UnitZ();
  const Vec3 x_axis = y_axis.cross(z_axis);
  Mat3 rotation;
  rotation.row(0) = x_axis.transpose();
  rotation.row(1) = y_axis.transpose();
  rotation.row(2) = z_axis.transpose();
  return rotation;
}

// Each registered guidance mode defines its law in src/modes/<name>/closed_loop.cc.
#define CORRIDOR_MODE_DECLARE(id, name)                                                  \
  namespace modes::name {                                                                \
  std::unique_ptr<GuidanceModel> make_guidance_model(const GuidanceParams& guidance,     \
                                                     const std::array<double, 3>& flow); \
  }
CORRIDOR_GUIDANCE_MODES(CORRIDOR_MODE_DECLARE)
#undef CORRIDOR_MODE_DECLARE

std::unique_ptr<GuidanceModel> make_guidance_model(GuidanceMode mode,
                                                   const GuidanceParams& guidance,
                                                   const std::array<double, 3>& optical_flow_std) {
#define CORRIDOR_MODE_CASE(id, name) \
  case GuidanceMode::id:             \
    return modes::name::make_guidance_model(guidance, optical_flow_std);
  switch (mode) { CORRIDOR_GUIDANCE_MODES(CORRIDOR_MODE_CASE) }
#undef CORRIDOR_MODE_CASE
  return nullptr;  // not a registered mode: unreachable
}

}  // namespace corridor
