#include "corridor/guidance/guidance_model.h"

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "corridor/guidance/execution_model.h"

// The two guidance laws of the paper's section IV as closed-loop matrices (see the header).
// Wall following is formed in the wall frame, where the paper writes it, and rotated once per
// edge to the world frame, where E is kept.

namespace corridor {
namespace {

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
    if (edge.wall == nullptr || !(edge.wall->distance > 0.0)) {
      // A broken precondition (availability only offers walls at positive distance): a bug.
      std::fprintf(stderr, "corridor: wall following needs a wall at a positive distance\n");
      std::abort();
    }
    const double h = edge.h;
    const double d = edge.wall->distance;
    const Mat3 to_wall = world_to_wall(edge.wall->normal);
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

std::unique_ptr<GuidanceModel> make_guidance_model(GuidanceMode mode,
                                                   const GuidanceParams& guidance,
                                                   const std::array<double, 3>& optical_flow_std) {
  switch (mode) {
    case GuidanceMode::kWaypoint:
      return std::make_unique<WaypointGuidance>(guidance);
    case GuidanceMode::kWallFollowing:
      return std::make_unique<WallFollowingGuidance>(guidance, optical_flow_std);
  }
  return std::make_unique<WaypointGuidance>(guidance);
}

}  // namespace corridor
