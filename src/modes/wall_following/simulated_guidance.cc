// Wall following as the simulated vehicle flies it (paper eqs 13-16, simulator.h step 1): the
// guidance reads a range to the followed wall's plane and the optical flow of a camera looking at
// the wall, both at the true state with their noise, and ignores the navigation estimate. In the
// wall frame W (x along the wall, y toward it, z up; guidance/guidance_model.h world_to_wall):
// d_m = d + N(0, range_std^2), f = L V / d + N(0, R_OF_W), V_m = d_m f, Y_m = -d_m, and
// a_W = -diag(0, kp, 0) (Y_m - Y*) - kd (V_m - V*_W), Y* the reference's -d; a = L^T a_W.
// The wall is the leg's reference (core/wall.h): the infinite plane of the followed face, which
// lies `distance` behind the leg's end node along the normal.
#include "corridor/simulation/simulated_guidance.h"

#include <algorithm>
#include <memory>
#include <string>

#include "corridor/core/wall.h"
#include "corridor/guidance/guidance_model.h"

namespace corridor::modes::wall_following {
namespace {

// Within a metre of the wall's plane (or beyond it) the vehicle has long collided (S reaches
// several metres); sensing it as if at 1 m keeps the readings, and the run, finite.
constexpr double kMinimumWallDistance = 1.0;  // m

struct Gains {
  double kp = 0.0;
  double kd = 0.0;
  double range_std = 0.0;
  std::array<double, 3> flow_std{};  // the wall camera's optical flow
};

class WallFollowingLaw final : public GuidanceLaw {
 public:
  WallFollowingLaw(const Gains& gains, const Wall& wall, const GuidanceLeg& leg)
      : gains_(gains),
        to_wall_(world_to_wall(wall.normal)),
        normal_(wall.normal),
        // The distance to the wall is n . X - plane_offset.
        plane_offset_(wall.normal.dot(leg.to) - wall.distance),
        reference_velocity_wall_(to_wall_ * leg.reference_velocity) {}

  // Range and optical flow of the wall, read at the start of the sub-step.
  Vec3 command(const GuidanceSubStep& step, RunRandom& random) const override {
    const double distance =
        std::max(normal_.dot(step.truth.head<3>()) - plane_offset_, kMinimumWallDistance);
    const double range_reading = distance + gains_.range_std * random.normal();
    // The wall camera's optical axis is the wall normal (wall y): its third noise component
    // goes there, the first two along the wall and vertically. The draws are sequenced (the
    // vertical, the normal, then the along-wall component: the order the simulator has always
    // drawn them in) so that no compiler's argument order can change a run.
    const double vertical_draw = random.normal();
    const double normal_draw = random.normal();
    const double along_draw = random.normal();
    const Vec3 flow_noise(gains_.flow_std[0] * along_draw, gains_.flow_std[2] * normal_draw,
                          gains_.flow_std[1] * vertical_draw);
    const Vec3 flow_reading = to_wall_ * step.truth.tail<3>() / distance + flow_noise;
    const Vec3 velocity_reading = range_reading * flow_reading;  // wall frame
    const double reference_y = -(normal_.dot(step.reference_position) - plane_offset_);
    Vec3 command_wall = -gains_.kd * (velocity_reading - reference_velocity_wall_);
    command_wall.y() -= gains_.kp * (-range_reading - reference_y);
    return to_wall_.transpose() * command_wall;
  }

 private:
  Gains gains_;
  Mat3 to_wall_;  // world to wall (rows: along the wall, toward it, up)
  Vec3 normal_;   // the wall's outward normal
  double plane_offset_;
  Vec3 reference_velocity_wall_;  // V*_W
};

class SimulatedWallFollowing final : public SimulatedGuidance {
 public:
  explicit SimulatedWallFollowing(const Gains& gains) : gains_(gains) {}

  Result<std::unique_ptr<GuidanceLaw>> prepare(const GuidanceLeg& leg) const override {
    const Wall wall = wall_of(*leg.reference);
    if (!(wall.distance > 0.0)) {
      return make_error(ErrorCode::kInvalidInput, "its wall lies at distance " +
                                                      std::to_string(wall.distance) +
                                                      " m; wall following needs a distance > 0");
    }
    return std::unique_ptr<GuidanceLaw>(std::make_unique<WallFollowingLaw>(gains_, wall, leg));
  }

 private:
  Gains gains_;
};

}  // namespace

std::unique_ptr<SimulatedGuidance> make_simulated_guidance(
    const GuidanceParams& guidance, const std::array<double, 3>& optical_flow_std) {
  return std::make_unique<SimulatedWallFollowing>(
      Gains{guidance.kp, guidance.derivative_gain(), guidance.range_std, optical_flow_std});
}

}  // namespace corridor::modes::wall_following
