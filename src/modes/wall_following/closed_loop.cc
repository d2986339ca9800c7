// Wall following's closed loop (paper eqs 13-19; guidance/guidance_model.h), formed in the wall
// frame, where the paper writes it, and rotated once per edge to the world frame, where E is
// kept. The wall is the edge's reference (core/wall.h).
#include <cstdio>
#include <cstdlib>
#include <memory>

#include "corridor/core/wall.h"
#include "corridor/guidance/execution_model.h"
#include "corridor/guidance/guidance_model.h"

namespace corridor::modes::wall_following {
namespace {

class WallFollowingGuidance final : public GuidanceModel {
 public:
  WallFollowingGuidance(const GuidanceParams& params, const std::array<double, 3>& optical_flow_std)
      : kp_(params.kp),
        kd_(params.derivative_gain()),
        process_std_(params.process_std),
        range_variance_(params.range_std * params.range_std),
        // The wall camera's optical axis is the wall normal (wall y), so the third component of
        // the optical-flow noise goes there and the first two along the wall and vertically.
        flow_variance_wall_(optical_flow_std[0] * optical_flow_std[0],
                            optical_flow_std[2] * optical_flow_std[2],
                            optical_flow_std[1] * optical_flow_std[1]) {}

  ClosedLoopStep closed_loop(const GuidanceEdge& edge) const override {
    if (edge.reference == nullptr || edge.reference->mode() != GuidanceMode::kWallFollowing ||
        !(wall_of(*edge.reference).distance > 0.0)) {
      // A broken precondition (availability only offers walls at positive distance): a bug.
      std::fprintf(stderr, "corridor: wall following needs a wall at a positive distance\n");
      std::abort();
    }
    const Wall wall = wall_of(*edge.reference);
    const double h = edge.h;
    const double d = wall.distance;
    const Mat3 to_wall = world_to_wall(wall.normal);
    const Mat3 to_world = to_wall.transpose();

    // Only the distance to the wall (wall y) is measured, so only it has position feedback.
    const Mat3 kp_wall = Vec3(0.0, kp_, 0.0).asDiagonal();
    const Mat3 kd = kd_ * Mat3::Identity();  // isotropic: the same in both frames

    // zeta = [Y~; V~] = H [d~; v~_OF]: Y~ = -d~, V~ = d v~ + d~ v, v = V_W / d (paper eq 15-16).
    const Vec3 velocity_wall = to_wall * edge.nominal_velocity;
    Eigen::Matrix4d h_matrix = Eigen::Matrix4d::Zero();
    h_matrix(0, 0) = -1.0;
    h_matrix.block<3, 1>(1, 0) = velocity_wall / d;
    h_matrix.block<3, 3>(1, 1) = d * Mat3::Identity();
    const Eigen::Vector4d sensor_variance(range_variance_, flow_variance_wall_.x(),
                                          flow_variance_wall_.y(), flow_variance_wall_.z());
    const Eigen::Matrix4d r = h_matrix * sensor_variance.asDiagonal() * h_matrix.transpose();

    // B~_W = [0; [kp e2, Kd]]; its world-frame form is T^T B~_W, T = blkdiag(L, L).
    Eigen::Matrix<double, 3, 4> gain_wall = Eigen::Matrix<double, 3, 4>::Zero();
    gain_wall(1, 0) = kp_;
    gain_wall.block<3, 3>(0, 1) = kd;
    Eigen::Matrix<double, 6, 4> b_tilde = Eigen::Matrix<double, 6, 4>::Zero();
    b_tilde.bottomRows<3>() = to_world * gain_wall;
    Mat6 measurement_noise_density = b_tilde * r * b_tilde.transpose();
    // Exactly symmetric, as the contract of ClosedLoopStep asks (the products are only up to
    // rounding).
    measurement_noise_density =
        (0.5 * (measurement_noise_density + measurement_noise_density.transpose())).eval();

    ClosedLoopStep step;
    step.h = h;
    step.transition = closed_loop_transition(h, to_world * kp_wall * to_wall, kd);
    step.reads_estimate = false;
    const Mat6 disturbance = disturbance_noise(h, process_std_);
    step.paper_noise = h * measurement_noise_density + disturbance;
    step.joint_noise = (h * h) * measurement_noise_density + disturbance;
    return step;
  }

 private:
  double kp_;
  double kd_;
  double process_std_;
  double range_variance_;
  Vec3 flow_variance_wall_;  // along the wall, along the normal, vertical
};

}  // namespace

std::unique_ptr<GuidanceModel> make_guidance_model(const GuidanceParams& guidance,
                                                   const std::array<double, 3>& optical_flow_std) {
  return std::make_unique<WallFollowingGuidance>(guidance, optical_flow_std);
}

}  // namespace corridor::modes::wall_following
