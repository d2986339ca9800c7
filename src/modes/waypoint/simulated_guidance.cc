// Waypoint tracking as the simulated vehicle flies it (paper section IV.A, simulator.h step 1):
// a = -kp (X-hat - X*_{i-1}) - kd (V-hat - V*), on the navigation filter's estimate. It reads no
// sensor of its own and draws nothing.
#include "corridor/simulation/simulated_guidance.h"

#include <memory>

namespace corridor::modes::waypoint {
namespace {

class WaypointLaw final : public GuidanceLaw {
 public:
  WaypointLaw(double kp, double kd, const Vec3& reference_velocity)
      : kp_(kp), kd_(kd), reference_velocity_(reference_velocity) {}

  Vec3 command(const GuidanceSubStep& step, RunRandom& /*random*/) const override {
    return -kp_ * (step.estimate.head<3>() - step.reference_position) -
           kd_ * (step.estimate.tail<3>() - reference_velocity_);
  }

 private:
  double kp_;
  double kd_;
  Vec3 reference_velocity_;
};

class SimulatedWaypoint final : public SimulatedGuidance {
 public:
  explicit SimulatedWaypoint(const GuidanceParams& params)
      : kp_(params.kp), kd_(params.derivative_gain()) {}

  Result<std::unique_ptr<GuidanceLaw>> prepare(const GuidanceLeg& leg) const override {
    return std::unique_ptr<GuidanceLaw>(
        std::make_unique<WaypointLaw>(kp_, kd_, leg.reference_velocity));
  }

 private:
  double kp_;
  double kd_;
};

}  // namespace

std::unique_ptr<SimulatedGuidance> make_simulated_guidance(
    const GuidanceParams& guidance, const std::array<double, 3>& /*optical_flow_std*/) {
  return std::make_unique<SimulatedWaypoint>(guidance);
}

}  // namespace corridor::modes::waypoint
