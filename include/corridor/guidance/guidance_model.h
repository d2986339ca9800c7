// Guidance modes as closed-loop matrices: the extension point for a new guidance law
// (paper section IV, docs/model.md section 5).
//
// A guidance law closes the loop on the flown error e = [X - X*; V - V*] (world frame, m and
// m/s, position block first). Over one sub-step of length h, linearized on the edge's nominal
// state, every law in this planner has the form
//
//   e_next = transition e + coupling x~[X; V] + (zero-mean noise independent of e and x~),
//
// x~ = x-hat - x the navigation estimation error. `GuidanceModel` supplies those matrices for one
// edge; both execution models (ExecutionModelKind) consume them:
//  - kPaper, the paper's Euler step of a Lyapunov equation (eqs 12 and 19):
//      E <- E + (transition - I) E + E (transition - I)^T
//             + h feedback P feedback^T + paper_noise,
//  - kJoint, the exact discrete closed loop: the equation above applied to the joint covariance
//    of [e; x~], with joint_noise as the noise covariance.
// Waypoint tracking reads the estimate (feedback = B~, coupling = -h B~); wall following reads
// range and optical flow of the wall instead (feedback = coupling = 0) and its measurement error
// is the noise.
//
// Thread safety: implementations are immutable after construction; `closed_loop` may be called
// concurrently.
#pragma once

#include <array>
#include <memory>

#include "corridor/core/guidance_reference.h"
#include "corridor/core/modes.h"
#include "corridor/core/types.h"

namespace corridor {

struct GuidanceParams;

// What is constant over one edge, as a guidance law needs it.
struct GuidanceEdge {
  double h = 0.1;                        // sub-step length, s (> 0)
  Vec3 nominal_velocity = Vec3::Zero();  // V* = V0 u, world frame, m/s
  // The edge's reference (the followed wall under wall following, core/wall.h); null for a mode
  // without one (GuidanceModeDescriptor::needs_edge_reference).
  const GuidanceReference* reference = nullptr;
};

// The closed-loop matrices of one guidance law over one sub-step of an edge; world frame,
// state order [X; V]. Computed once per edge.
//
// Invariant (relied on by EdgePropagator, which multiplies by blocks): a guidance law acts only
// through the commanded acceleration, so the kinematic rows are fixed:
// transition = [I hI; G_e] and coupling = [0; G_x], feedback = [0; F], with G_e, G_x, F 3 x 6.
// Both noise matrices are exactly symmetric (the execution models symmetrize only the block
// their own products can make asymmetric).
struct ClosedLoopStep {
  double h = 0.0;                      // sub-step length, s
  Mat6 transition = Mat6::Identity();  // I + h A~, A~ = [0 I; -Kp -Kd]
  Mat6 feedback = Mat6::Zero();        // B~ = [0 0; Kp Kd] (1/s^2, 1/s) on the estimate, or zero
  Mat6 coupling = Mat6::Zero();        // -h B~, acting on x~[X; V]
  bool reads_estimate = false;         // feedback != 0
  // Set when every 3 x 3 block of G_e, G_x and F is a multiple of the identity (waypoint
  // tracking): G_e = [ge_x I, ge_v I], G_x = [gx_x I, gx_v I], F = [f_x I, f_v I]. The execution
  // models then multiply by these scalars instead of by the matrices, with the same result.
  bool isotropic = false;
  double ge_x = 0.0, ge_v = 0.0, gx_x = 0.0, gx_v = 0.0, f_x = 0.0, f_v = 0.0;
  Mat6 paper_noise = Mat6::Zero();  // added to E per sub-step by kPaper, m^2, m^2/s, m^2/s^2
  Mat6 joint_noise = Mat6::Zero();  // added to E per sub-step by kJoint
};

class GuidanceModel {
 public:
  virtual ~GuidanceModel() = default;
  // The matrices of one sub-step of the edge described by `edge`.
  // Precondition: edge.h > 0; for a mode with a reference, edge.reference is one of that mode's
  // (wall following: its normal is a horizontal unit vector and its distance is > 0;
  // availability guarantees all three).
  virtual ClosedLoopStep closed_loop(const GuidanceEdge& edge) const = 0;
};

// Waypoint tracking (paper eqs 9-12): a = -Kp (X-hat - X*) - Kd (V-hat - V*), Kp = kp I,
// Kd = kd I. Noise: B Qg B^T h in both execution models.
//
// Wall following (paper eqs 13-19), in the wall frame W (x along the wall, y toward the wall so
// that the vehicle sits at y = -d, z up): Kp = diag(0, kp, 0), Kd = kd I, and the guidance reads
// zeta = [Y~; V~] = H [d~; v~_OF], H = [-1 0; V_W/d  d I3], Cov = R = H diag(r_d, R_OF_W) H^T,
// with R_OF_W = diag(of_x^2, of_z^2, of_y^2) of NavigationParams::optical_flow_std (its third
// component is along the optical axis, here the wall normal). B~_W = [0; [kp e2, Kd]] (6 x 4).
// Noise: h (B~ R B~^T + B Qg B^T) for kPaper (zeta white with density R, the paper's eq 19);
// h^2 B~ R B~^T + h B Qg B^T for kJoint (zeta a fresh sample of covariance R each sub-step).
// Every matrix is rotated to the world frame, A_world = T^T A_W T, T = blkdiag(L, L), L the
// world-to-wall rotation.
// The model of any registered mode: modes::<name>::make_guidance_model of
// src/modes/<name>/closed_loop.cc, which a new guidance mode defines with this signature
// (without the mode).
std::unique_ptr<GuidanceModel> make_guidance_model(GuidanceMode mode,
                                                   const GuidanceParams& guidance,
                                                   const std::array<double, 3>& optical_flow_std);

// Building blocks of a law: I + h A~ with A~ = [0 I; -Kp -Kd], and the disturbance noise
// B Qg B^T h, Qg = process_std^2 I (GuidanceParams::process_std), on the velocity error.
Mat6 closed_loop_transition(double h, const Mat3& kp, const Mat3& kd);
Mat6 disturbance_noise(double h, double process_std);

// World-to-wall rotation L (rows: wall x, y, z axes in the world frame) of a wall with outward
// normal `normal`: y = -normal, z up, x = y x z.
Mat3 world_to_wall(const Vec3& normal);

}  // namespace corridor
