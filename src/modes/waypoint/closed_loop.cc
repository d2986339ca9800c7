// Waypoint tracking's closed loop (paper eqs 9-12; guidance/guidance_model.h).
#include <memory>

#include "corridor/guidance/execution_model.h"
#include "corridor/guidance/guidance_model.h"

namespace corridor::modes::waypoint {
namespace {

class WaypointGuidance final : public GuidanceModel {
 public:
  explicit WaypointGuidance(const GuidanceParams& params)
      : kp_(params.kp), kd_(params.derivative_gain()), process_std_(params.process_std) {}

  ClosedLoopStep closed_loop(const GuidanceEdge& edge) const override {
    const Mat3 kp = kp_ * Mat3::Identity();
    const Mat3 kd = kd_ * Mat3::Identity();
    ClosedLoopStep step;
    step.h = edge.h;
    step.transition = closed_loop_transition(edge.h, kp, kd);
    step.feedback.block<3, 3>(3, 0) = kp;
    step.feedback.block<3, 3>(3, 3) = kd;
    step.coupling = -edge.h * step.feedback;
    step.reads_estimate = true;
    // The same numbers as the matrix entries above, formed the same way.
    step.isotropic = true;
    step.ge_x = -edge.h * kp_;
    step.ge_v = 1.0 - edge.h * kd_;
    step.gx_x = -edge.h * kp_;
    step.gx_v = -edge.h * kd_;
    step.f_x = kp_;
    step.f_v = kd_;
    step.paper_noise = disturbance_noise(edge.h, process_std_);
    step.joint_noise = step.paper_noise;
    return step;
  }

 private:
  double kp_;
  double kd_;
  double process_std_;
};

}  // namespace

std::unique_ptr<GuidanceModel> make_guidance_model(
    const GuidanceParams& guidance, const std::array<double, 3>& /*optical_flow_std*/) {
  return std::make_unique<WaypointGuidance>(guidance);
}

}  // namespace corridor::modes::waypoint
