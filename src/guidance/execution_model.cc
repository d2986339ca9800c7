#include "corridor/guidance/execution_model.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <bit>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "corridor/core/mode_descriptor.h"
#include "corridor/core/symmetrize.h"
#include "corridor/map/lattice.h"

// The two execution models of docs/model.md section 5 over the sub-steps of an edge.

namespace corridor {
namespace {

// The paper's Euler step of the Lyapunov equation (eqs 12 and 19) is
// (I + hA) E (I + hA)^T - h^2 A E A^T + ..., which is not positive semi-definite once E is
// anisotropic enough for the h^2 term to exceed its smallest eigenvalues (extreme but valid
// noise: accel_std 1e-6, optical_flow_std 1e6; tests/guidance/covariance_robustness_test.cc).
// An indefinite E has no ellipsoid, and its augmented shape could be smaller than S in some
// direction, so the safety test would no longer be conservative. At the end of every paper
// edge E is therefore replaced, when (and only when) it is not positive definite, by its nearest
// positive semi-definite matrix in the Frobenius norm: negative eigenvalues set to zero. With
// the benchmark's noise this never triggers, so the paper model is unchanged there
// (core/symmetrize.h: nearest_psd, at the end of EdgePropagator::propagate).

// Whether m is (blocks kron I3) exactly, filling `blocks` when it is.
template <int C>
bool kronecker_blocks(const Eigen::Matrix<double, 6, C>& m,
                      Eigen::Matrix<double, 2, C / 3>& blocks) {
  for (int r = 0; r < 2; ++r) {
    for (int b = 0; b < C / 3; ++b) {
      const Mat3 block = m.template block<3, 3>(3 * r, 3 * b);
      const double s = block(0, 0);
      if (block != s * Mat3::Identity()) return false;
      blocks(r, b) = s;
    }
  }
  return true;
}

// With a = (a_blocks kron I3), a X is a sum of scalar multiples of X's 3-row blocks and
// X a^T one of its 3-column blocks.
template <int R, int C, int B>
void add_block_rows(const Eigen::Matrix<double, 2, B>& a, const Eigen::Matrix<double, R, C>& x,
                    Eigen::Matrix<double, 6, C>& out) {
  for (int r = 0; r < 2; ++r) {
    for (int b = 0; b < B; ++b) {
      out.template middleRows<3>(Eigen::Index{3} * r) +=
          a(r, b) * x.template middleRows<3>(Eigen::Index{3} * b);
    }
  }
}
template <int C, int B>
void add_block_cols(const Eigen::Matrix<double, 2, B>& a, const Eigen::Matrix<double, 6, C>& x,
                    Mat6& out) {
  for (int c = 0; c < 2; ++c) {
    for (int b = 0; b < B; ++b) {
      out.template middleCols<3>(Eigen::Index{3} * c) +=
          a(c, b) * x.template middleCols<3>(Eigen::Index{3} * b);
    }
  }
}

// For k = 1..n, the transition a^k and the summed noise of k steps of x <- a x + w, Cov(w) =
// noise, passed in order of k to visit(power, sum): the run transfers of both guidance modes.
template <int D, class Visit>
void for_each_run(const Eigen::Matrix<double, D, D>& a, const Eigen::Matrix<double, D, D>& noise,
                  int n, Visit visit) {
  using Matrix = Eigen::Matrix<double, D, D>;
  Matrix power = Matrix::Identity();
  Matrix sum = Matrix::Zero();
  for (int k = 1; k <= n; ++k) {
    power = (a * power).eval();
    sum = (a * sum * a.transpose()).eval() + noise;
    symmetrize(sum);
    visit(power, sum);
  }
}

// The nominal velocity of an edge's sub-steps; every path through `propagate` forms it here, so
// the guidance-run cache's key is the velocity the closed loop sees.
Vec3 nominal_velocity(const EdgeSpec& edge) {
  const Vec3 delta = edge.to - edge.from;
  return (edge.speed / delta.norm()) * delta;
}

}  // namespace

std::string_view to_string(ExecutionModelKind kind) {
  return kind == ExecutionModelKind::kPaper ? "paper" : "joint";
}

std::optional<ExecutionModelKind> parse_execution_model(std::string_view name) {
  if (name == "paper") return ExecutionModelKind::kPaper;
  if (name == "joint") return ExecutionModelKind::kJoint;
  return std::nullopt;
}

int substep_count(double duration_s, double max_substep_s) {
  if (!(duration_s > 0.0) || !(max_substep_s > 0.0)) return 1;
  const double ratio = duration_s / max_substep_s;
  if (!(ratio < double(INT_MAX / 2))) return INT_MAX / 2;
  const double n = std::ceil(ratio * (1.0 - 1e-9));
  return n < 1.0 ? 1 : int(n);
}

template <int N>
EdgePropagator<N>::EdgePropagator(const NavigationParams& navigation,
                                  const GuidanceParams& guidance, ExecutionModelKind kind)
    : filter_(navigation), guidance_(guidance), kind_(kind) {
  for (int m = 0; m < kNavigationModeCount; ++m) {
    reads_height_[std::size_t(m)] = descriptor(NavigationMode(m)).reads_height_above_terrain;
  }
  for (int g = 0; g < kGuidanceModeCount; ++g) {
    guidance_models_[std::size_t(g)] =
        make_guidance_model(GuidanceMode(g), guidance_, navigation.optical_flow_std);
    const GuidanceModeDescriptor& d = descriptor(GuidanceMode(g));
    cached_runs_[std::size_t(g)] = d.needs_edge_reference && !d.reads_estimate;
    loop_values_[std::size_t(g)] =
        std::min(d.loop_value_count, std::uint8_t(GuidanceReference::kCapacity));
  }
}

template <int N>
Belief<N> EdgePropagator<N>::initial_belief(const Vec3& position_std,
                                            const Vec3& velocity_std) const {
  Belief<N> belief;
  belief.P = filter_.initial_covariance(position_std, velocity_std);
  belief.E = belief.P.template topLeftCorner<6, 6>();
  if (kind_ == ExecutionModelKind::kJoint) belief.C = -belief.P.template topRows<6>();
  return belief;
}

template <int N>
void EdgePropagator<N>::propagate(const EdgeSpec& edge, const OccupancyMap& terrain,
                                  Belief<N>& belief, std::vector<ScalarMeasurement>& scratch,
                                  std::vector<Belief<N>>* trace,
                                  GuidanceRunCache<N>* guidance_runs) const {
  const Vec3 delta = edge.to - edge.from;
  const double length = delta.norm();
  if (!(length > 0.0) || !(edge.speed > 0.0)) return;
  const double duration = length / edge.speed;
  const int n = substep_count(duration, filter_.params().substep_s);
  const double h = duration / double(n);
  if (trace == nullptr && kind_ == ExecutionModelKind::kJoint) {
    if (const RunTable* table = find_runs(n, h)) {
      if (edge.guidance == GuidanceMode::kWaypoint) {
        const auto apply = [table](int k, Belief<N>& b) {
          apply_run(table->runs[std::size_t(k - 1)], b);
        };
        propagate_with_runs(edge, terrain, table->loop, n, h, apply, belief, scratch,
                            guidance_runs != nullptr ? &guidance_runs->filter_ : nullptr);
        return;
      }
      // Without a reference the loop below reports the broken precondition.
      if (guidance_runs != nullptr && edge.reference && cached_runs_[std::size_t(edge.guidance)]) {
        const typename GuidanceRunCache<N>::Table& runs =
            reference_table(edge, n, h, *guidance_runs);
        const auto apply = [table, &runs](int k, Belief<N>& b) {
          apply_reference_run(runs.runs[std::size_t(k - 1)], table->runs[std::size_t(k - 1)], b);
        };
        propagate_with_runs(edge, terrain, runs.loop, n, h, apply, belief, scratch,
                            &guidance_runs->filter_);
        return;
      }
    }
  }

  SubStep s;
  s.h = h;
  s.velocity = nominal_velocity(edge);
  s.landmarks = edge.landmarks;

  GuidanceEdge guidance_edge;
  guidance_edge.h = h;
  guidance_edge.nominal_velocity = s.velocity;
  guidance_edge.reference = edge.reference ? &*edge.reference : nullptr;
  const ClosedLoopStep loop =
      guidance_models_[std::size_t(edge.guidance)]->closed_loop(guidance_edge);
  const Mat6 drift = loop.transition - Mat6::Identity();  // h A~

  const bool needs_height = reads_height_[std::size_t(edge.navigation)];
  for (int i = 1; i <= n; ++i) {
    s.index = i;
    s.position = edge.from + (double(i) / double(n)) * delta;
    if (needs_height) s.height_above_terrain = terrain.height_above_terrain(s.position);
    if (kind_ == ExecutionModelKind::kPaper) {
      paper_substep(loop, drift, edge.navigation, s, belief, scratch);
    } else {
      joint_substep(loop, edge.navigation, s, belief, scratch);
    }
    if (trace != nullptr) trace->push_back(belief);
  }
  if (kind_ == ExecutionModelKind::kPaper && nearest_psd(belief.E) && trace != nullptr) {
    trace->back().E = belief.E;
  }
}

// Both models exploit the kinematic structure every guidance law shares (guidance_model.h):
// transition = [I hI; G_e] and coupling = [0; G_x], with G_e and G_x their 3 x 6 bottom rows (the
// law acts on the acceleration only). So for any matrix M with six rows,
//   transition M = [M_X + h M_V; G_e M],   coupling M = [0; G_x M],
// which halves the work of dense 6 x 6 products.

// E <- E + h (A~ E + E A~^T + B~ P B~^T) + noise with P from the start of the sub-step (paper
// eqs 12 and 19), then the filter's own step. With M = h A~ E = [h E_V,:; D_r E], D_r the bottom
// rows of h A~, and W = E D_r^T = (D_r E)^T (E symmetric), E + M + M^T is
//   [E_XX + h (E_XV + E_VX), E_XV + h E_VV + W_X; ..., E_VV + W_V + W_V^T].
template <int N>
void EdgePropagator<N>::paper_substep(const ClosedLoopStep& loop, const Mat6& drift,
                                      NavigationMode navigation, const SubStep& s,
                                      Belief<N>& belief,
                                      std::vector<ScalarMeasurement>& scratch) const {
  const double h = loop.h;
  const Mat6& e = belief.E;
  Eigen::Matrix<double, 6, 3> w;
  if (loop.isotropic) {
    // drift's bottom rows are [ge_x I, (ge_v - 1) I].
    w = loop.ge_x * e.template leftCols<3>() + (loop.ge_v - 1.0) * e.template rightCols<3>();
  } else {
    w.noalias() = e * drift.template bottomRows<3>().transpose();
  }

  Mat6 next = loop.paper_noise;
  next.template topLeftCorner<3, 3>() +=
      e.template topLeftCorner<3, 3>() +
      h * (e.template topRightCorner<3, 3>() + e.template bottomLeftCorner<3, 3>());
  const Mat3 top_right = e.template topRightCorner<3, 3>() +
                         h * e.template bottomRightCorner<3, 3>() + w.template topRows<3>();
  next.template topRightCorner<3, 3>() += top_right;
  next.template bottomLeftCorner<3, 3>() += top_right.transpose();
  next.template bottomRightCorner<3, 3>() += e.template bottomRightCorner<3, 3>() +
                                             w.template bottomRows<3>() +
                                             w.template bottomRows<3>().transpose();
  if (loop.reads_estimate) {
    // h B~ P B~^T has only a velocity block: h F P_xv F^T, F the 3 x 6 bottom rows of B~.
    const auto feedback = loop.feedback.template bottomRows<3>();
    Eigen::Matrix<double, 6, 3> p_ft;
    if (loop.isotropic) {
      const auto& p = belief.P;
      p_ft = loop.f_x * p.template block<6, 3>(0, 0) + loop.f_v * p.template block<6, 3>(0, 3);
      next.template bottomRightCorner<3, 3>() +=
          h * (loop.f_x * p_ft.template topRows<3>() + loop.f_v * p_ft.template bottomRows<3>());
    } else {
      p_ft.noalias() = belief.P.template topLeftCorner<6, 6>() * feedback.transpose();
      next.template bottomRightCorner<3, 3>().noalias() += h * (feedback * p_ft);
    }
  }
  symmetrize(next);
  belief.E = next;
  filter_.step(navigation, s, belief.P, scratch);
}

// The joint covariance of [e; x~] through e <- Ad e + D x~ + noise (Ad = [T1; G_e] with
// T1 = [I hI], D = [0; G_x]), then x~ <- transition x~ + noise from the filter.
// With W = E G_e^T + C_xv G_x^T (6 x 3) and V = C^T G_e^T + P_:,xv G_x^T (N x 3):
//   E_next = [T1 E T1^T, T1 W; W^T T1^T, G_e W + G_x V_xv] + noise,
//   C_next (before the filter) = [T1 C; V^T].
// Every product then has 6- or N-row columns, which vectorize better than 3-row blocks.
template <int N>
void EdgePropagator<N>::joint_substep(const ClosedLoopStep& loop, NavigationMode navigation,
                                      const SubStep& s, Belief<N>& belief,
                                      std::vector<ScalarMeasurement>& scratch) const {
  Eigen::Matrix<double, 6, N> cross;
  joint_guidance_step(loop, belief, cross);
  // The filter's noises (acceleration, measurement) are independent of e_next, so the
  // cross-covariance only sees the filter's transition.
  FilterTransfer<N> transfer;
  transfer.track_transition = false;
  transfer.cross = &cross;
  filter_.step(navigation, s, belief.P, scratch, &transfer);
  belief.C = cross;
}

template <int N>
void EdgePropagator<N>::joint_guidance_step(const ClosedLoopStep& loop, Belief<N>& belief,
                                            Eigen::Matrix<double, 6, N>& cross) const {
  const double h = loop.h;
  const Eigen::Matrix<double, 6, 3> g_e_t = loop.transition.template bottomRows<3>().transpose();
  const Mat6& e = belief.E;
  const Eigen::Matrix<double, 6, N>& c = belief.C;

  Eigen::Matrix<double, 6, 3> w;
  Eigen::Matrix<double, N, 3> v;
  if (loop.isotropic) {
    // Waypoint tracking: every block of G_e and G_x is a scalar times I3.
    const auto& p = belief.P;
    w = loop.ge_x * e.template leftCols<3>() + loop.ge_v * e.template rightCols<3>();
    w += loop.gx_x * c.template leftCols<3>() + loop.gx_v * c.template middleCols<3>(3);
    v = (loop.ge_x * c.template topRows<3>() + loop.ge_v * c.template bottomRows<3>()).transpose();
    v += loop.gx_x * p.template leftCols<3>() + loop.gx_v * p.template middleCols<3>(3);
  } else {
    w.noalias() = e * g_e_t;
    v.noalias() = c.transpose() * g_e_t;
  }
  if (loop.reads_estimate && !loop.isotropic) {
    const Eigen::Matrix<double, 6, 3> g_x_t = loop.coupling.template bottomRows<3>().transpose();
    w.noalias() += c.template leftCols<6>() * g_x_t;
    v.noalias() += belief.P.template leftCols<6>() * g_x_t;  // P symmetric: P_:,xv = P_xv,:^T
  }

  Mat6 next = loop.joint_noise;
  next.template topLeftCorner<3, 3>() +=
      e.template topLeftCorner<3, 3>() +
      h * (e.template topRightCorner<3, 3>() + e.template bottomLeftCorner<3, 3>()) +
      (h * h) * e.template bottomRightCorner<3, 3>();
  const Mat3 top_right = w.template topRows<3>() + h * w.template bottomRows<3>();
  next.template topRightCorner<3, 3>() += top_right;
  next.template bottomLeftCorner<3, 3>() += top_right.transpose();
  if (loop.isotropic) {
    next.template bottomRightCorner<3, 3>() +=
        loop.ge_x * w.template topRows<3>() + loop.ge_v * w.template bottomRows<3>();
    next.template bottomRightCorner<3, 3>() +=
        loop.gx_x * v.template topRows<3>() + loop.gx_v * v.template middleRows<3>(3);
  } else {
    next.template bottomRightCorner<3, 3>().noalias() += g_e_t.transpose() * w;
    if (loop.reads_estimate) {
      next.template bottomRightCorner<3, 3>().noalias() +=
          loop.coupling.template bottomRows<3>() * v.template topRows<6>();
    }
  }
  // Every block but the velocity one is symmetric by construction (top-right and bottom-left
  // are set as transposes; the noise is symmetrized by the guidance law).
  symmetrize(next, 3);
  belief.E = next;

  cross.template topRows<3>() = c.template topRows<3>() + h * c.template bottomRows<3>();
  cross.template bottomRows<3>() = v.transpose();
}

template <int N>
void EdgePropagator<N>::precompute_runs(std::span<const double> edge_durations_s) {
  if (kind_ != ExecutionModelKind::kJoint) return;
  constexpr int D = 6 + N;
  using JointMatrix = Eigen::Matrix<double, D, D>;
  for (const double duration : edge_durations_s) {
    if (!(duration > 0.0) || !std::isfinite(duration)) continue;
    const int n = substep_count(duration, filter_.params().substep_s);
    const double h = duration / double(n);
    if (n > 1000 || find_runs(n, h) != nullptr) continue;  // long edges: the loop is as good
    RunTable table;
    table.h = h;
    table.substeps = n;
    GuidanceEdge guidance_edge;
    guidance_edge.h = h;
    table.loop = guidance_models_[std::size_t(GuidanceMode::kWaypoint)]->closed_loop(guidance_edge);

    // One sub-step: e <- transition e + coupling x~[X; V], then the filter's prediction of x~.
    JointMatrix step = JointMatrix::Zero();
    step.template topLeftCorner<6, 6>() = table.loop.transition;
    step.template block<6, 6>(0, 6) = table.loop.coupling;
    NavMatrix<N> phi = NavMatrix<N>::Identity();
    NavMatrix<N> qp = NavMatrix<N>::Zero();
    filter_.predict(h, qp);  // Q of one prediction (from P = 0)
    FilterTransfer<N> transfer;
    NavMatrix<N> scratch_p = NavMatrix<N>::Zero();
    filter_.predict(h, scratch_p, &transfer);
    phi = transfer.transition;
    step.template bottomRightCorner<N, N>() = phi;
    JointMatrix noise = JointMatrix::Zero();
    noise.template topLeftCorner<6, 6>() = table.loop.joint_noise;
    noise.template bottomRightCorner<N, N>() = qp;

    for_each_run(step, noise, n, [&](const JointMatrix& power, const JointMatrix& sum) {
      RunTransfer run;
      run.a11 = power.template topLeftCorner<6, 6>();
      run.a12 = power.template topRightCorner<6, N>();
      run.phi = power.template bottomRightCorner<N, N>();
      run.qe = sum.template topLeftCorner<6, 6>();
      run.qc = sum.template topRightCorner<6, N>();
      run.qp = sum.template bottomRightCorner<N, N>();
      run.isotropic =
          kronecker_blocks(run.a11, run.a11_blocks) && kronecker_blocks(run.a12, run.a12_blocks);
      table.runs.push_back(run);
    });
    run_tables_.push_back(std::move(table));
  }
}

template <int N>
bool EdgePropagator<N>::has_runs_for(double edge_duration_s) const {
  const int n = substep_count(edge_duration_s, filter_.params().substep_s);
  return find_runs(n, edge_duration_s / double(n)) != nullptr;
}

template <int N>
const typename EdgePropagator<N>::RunTable* EdgePropagator<N>::find_runs(int substeps,
                                                                         double h) const {
  for (const RunTable& table : run_tables_) {
    if (table.substeps == substeps && std::abs(table.h - h) <= 1e-12 * h) return &table;
  }
  return nullptr;
}

// The congruence of the joint covariance by [a11 a12; 0 phi], in blocks:
//   U = [a11 a12] [E C; C^T P] = [U_E U_C],  E' = U_E a11^T + U_C a12^T + qe,
//   C' = U_C phi^T + qc,  P' = phi P phi^T + qp.
template <int N>
void EdgePropagator<N>::apply_run(const RunTransfer& run, Belief<N>& belief) {
  Mat6 u_e;
  Eigen::Matrix<double, 6, N> u_c;
  Mat6 e = run.qe;
  if (run.isotropic) {
    const Eigen::Matrix<double, N, 6> c_t = belief.C.transpose();
    u_e.setZero();
    add_block_rows(run.a11_blocks, belief.E, u_e);
    add_block_rows(run.a12_blocks, c_t, u_e);
    u_c.setZero();
    add_block_rows(run.a11_blocks, belief.C, u_c);
    add_block_rows(run.a12_blocks, belief.P, u_c);
    add_block_cols(run.a11_blocks, u_e, e);
    add_block_cols(run.a12_blocks, u_c, e);
  } else {
    u_e.noalias() = run.a11 * belief.E;
    u_e.noalias() += run.a12 * belief.C.transpose();
    u_c.noalias() = run.a11 * belief.C;
    u_c.noalias() += run.a12 * belief.P;
    e.noalias() += u_e * run.a11.transpose();
    e.noalias() += u_c * run.a12.transpose();
  }
  symmetrize(e);
  belief.E = e;
  apply_filter_run(run, u_c, belief);
  belief.C += run.qc;
}

template <int N>
void EdgePropagator<N>::apply_filter_run(const RunTransfer& run,
                                         const Eigen::Matrix<double, 6, N>& c, Belief<N>& belief) {
  if constexpr (N == 6) {
    // phi = [I tI; 0 I], t = k h: C' = c phi^T and phi P phi^T in blocks, as the filter's
    // prediction forms them (exactly symmetric).
    const double t = run.phi(0, 3);
    belief.C = c;
    belief.C.template leftCols<3>() += t * c.template rightCols<3>();
    NavMatrix<N>& P = belief.P;
    const Mat3 xv = P.template block<3, 3>(0, 3);
    const Mat3 vv = P.template block<3, 3>(3, 3);
    P.template block<3, 3>(0, 0) += t * (xv + xv.transpose()) + (t * t) * vv;
    P.template block<3, 3>(0, 3) = xv + t * vv;
    P.template block<3, 3>(3, 0) = P.template block<3, 3>(0, 3).transpose();
    P += run.qp;
  } else {
    belief.C.noalias() = c * run.phi.transpose();
    NavMatrix<N> phi_p;
    phi_p.noalias() = run.phi * belief.P;
    NavMatrix<N> p = run.qp;
    p.noalias() += phi_p * run.phi.transpose();
    belief.P = 0.5 * (p + p.transpose());
  }
}

// A referenced mode that does not read the estimate (wall following): E evolves on its own
// (coupling zero, no feedback from x~), so its run is a congruence of E alone and a left factor on
// C; the filter's phi and qp are the waypoint table's (they do not depend on the guidance), and qc
// is zero (the noises of e and x~ are independent and nothing mixes them).
template <int N>
void EdgePropagator<N>::apply_reference_run(const typename GuidanceRunCache<N>::Run& run,
                                            const RunTransfer& filter, Belief<N>& belief) {
  Mat6 u;
  u.noalias() = run.a * belief.E;
  Mat6 e = run.q;
  e.noalias() += u * run.a.transpose();
  symmetrize(e);
  belief.E = e;
  Eigen::Matrix<double, 6, N> c;
  c.noalias() = run.a * belief.C;
  apply_filter_run(filter, c, belief);
}

template <int N>
const typename GuidanceRunCache<N>::Table& EdgePropagator<N>::reference_table(
    const EdgeSpec& edge, int substeps, double h, GuidanceRunCache<N>& cache) const {
  const Vec3 velocity = nominal_velocity(edge);
  const GuidanceReference& reference = *edge.reference;
  typename GuidanceRunCache<N>::Key key{{}, substeps, edge.guidance};
  const std::size_t loop_values = loop_values_[std::size_t(edge.guidance)];
  for (std::size_t i = 0; i < loop_values; ++i) key.values[i] = reference.value(i);
  key.values[loop_values] = velocity.x();
  key.values[loop_values + 1] = velocity.y();
  key.values[loop_values + 2] = velocity.z();
  key.values[loop_values + 3] = h;
  if (const auto it = cache.tables_.find(key); it != cache.tables_.end()) return it->second;

  typename GuidanceRunCache<N>::Table table;
  GuidanceEdge guidance_edge;
  guidance_edge.h = h;
  guidance_edge.nominal_velocity = velocity;
  guidance_edge.reference = &reference;
  table.loop = guidance_models_[std::size_t(edge.guidance)]->closed_loop(guidance_edge);
  table.runs.reserve(std::size_t(substeps));
  for_each_run(table.loop.transition, table.loop.joint_noise, substeps,
               [&](const Mat6& power, const Mat6& sum) {
                 table.runs.push_back({power, sum});
               });
  if (cache.tables_.size() < cache.capacity_) {
    // Node, key, table and its runs; the bucket array adds a pointer per table.
    cache.bytes_ +=
        48 + sizeof(key) + sizeof(table) + table.runs.capacity() * sizeof(table.runs[0]);
    return cache.tables_.emplace(key, std::move(table)).first->second;
  }
  cache.spare_ = std::move(table);
  return cache.spare_;
}

// The sub-step loop of `propagate` with every run of measurement-free sub-steps folded into one
// transfer; a sub-step with measurements ends its run and is then updated. The filter's part of
// each update (P and its gains) is recorded into `memo`, or replayed from it when it holds this
// edge's filter: then P is set to the recorded value after each update and only the
// cross-covariance is updated, by the same operations as in `NavigationFilter::update`.
template <int N>
template <class ApplyRun>
void EdgePropagator<N>::propagate_with_runs(const EdgeSpec& edge, const OccupancyMap& terrain,
                                            const ClosedLoopStep& loop, int n, double h,
                                            ApplyRun apply, Belief<N>& belief,
                                            std::vector<ScalarMeasurement>& scratch,
                                            typename GuidanceRunCache<N>::FilterMemo* memo) const {
  const bool replay = memo != nullptr && memo->matches(edge, terrain, belief.P);
  // An edge without measurements (INS, GPS between fixes) has no filter update worth sharing:
  // the record starts at its first measurement, while P is still the start's (nothing has
  // been applied before it), and the memo keeps the last edge that had one.
  bool record = false;
  const Vec3 delta = edge.to - edge.from;
  SubStep s;
  s.h = h;
  s.velocity = nominal_velocity(edge);
  s.landmarks = edge.landmarks;
  const bool needs_height = reads_height_[std::size_t(edge.navigation)];
  const MeasurementModel& model = filter_.model(edge.navigation);
  std::size_t offset = 0;  // of this sub-step's measurements in the memo
  std::size_t update = 0;  // the memo's filter updates used so far
  FilterTransfer<N> transfer;
  transfer.track_transition = false;
  // The filter at a sub-step with `measurements`: predicted first when `predict` (a lone
  // sub-step), then updated, P and the cross-covariance `cross`.
  const auto filter_step = [&](bool predict, std::span<const ScalarMeasurement> measurements,
                               Eigen::Matrix<double, 6, N>& cross) {
    if (replay) {
      const auto gains = std::span<const FilterGain<N>>(memo->gains).subspan(offset);
      if (predict) filter_.predict_cross(h, cross);
      filter_.update_cross(measurements, gains, cross);
      belief.P = memo->p_after[update++];
      return;
    }
    transfer.cross = &cross;
    transfer.gains = record ? &memo->gains : nullptr;
    if (predict) filter_.predict(h, belief.P, &transfer);
    filter_.update(measurements, belief.P, &transfer);
    if (record) memo->p_after.push_back(belief.P);
  };
  int run = 0;
  for (int i = 1; i <= n; ++i) {
    std::span<const ScalarMeasurement> measurements;
    if (replay) {
      const std::size_t count = std::size_t(memo->counts[std::size_t(i - 1)]);
      measurements = std::span<const ScalarMeasurement>(memo->measurements).subspan(offset, count);
    } else {
      s.index = i;
      s.position = edge.from + (double(i) / double(n)) * delta;
      if (needs_height) s.height_above_terrain = terrain.height_above_terrain(s.position);
      scratch.clear();
      model.append_measurements(s, scratch);
      measurements = scratch;
      if (memo != nullptr && !record && !scratch.empty()) {
        memo->start(edge, terrain, belief.P);
        memo->counts.assign(std::size_t(i - 1), 0);
        record = true;
      }
      if (record) {
        memo->counts.push_back(int(scratch.size()));
        offset = memo->measurements.size();
        memo->measurements.insert(memo->measurements.end(), scratch.begin(), scratch.end());
      }
    }
    ++run;
    if (measurements.empty() && i < n) {
      if (replay) offset += measurements.size();
      continue;
    }
    if (run == 1) {
      // A lone sub-step: the structured closed-loop step is cheaper than the dense transfer.
      Eigen::Matrix<double, 6, N> cross;
      joint_guidance_step(loop, belief, cross);
      // The filter's noises (acceleration, measurement) are independent of e_next, so the
      // cross-covariance only sees the filter's transition.
      filter_step(true, measurements, cross);
      belief.C = cross;
    } else {
      apply(run, belief);
      if (!measurements.empty()) filter_step(false, measurements, belief.C);
    }
    if (replay) offset += measurements.size();
    run = 0;
  }
  if (replay) ++memo->replays;
  if (record) memo->valid = true;
}

template <int N>
bool GuidanceRunCache<N>::FilterMemo::matches(const EdgeSpec& edge, const OccupancyMap& map,
                                          const NavMatrix<N>& p) const {
  const auto same = [](const auto& a, const auto& b) {
    return std::memcmp(a.data(), b.data(), sizeof(double) * std::size_t(a.size())) == 0;
  };
  if (!valid || edge.navigation != navigation || &map != terrain ||
      std::bit_cast<std::uint64_t>(edge.speed) != std::bit_cast<std::uint64_t>(speed) ||
      !same(edge.from, from) || !same(edge.to, to) || !same(p, p_start) ||
      edge.landmarks.size() != landmarks.size()) {
    return false;
  }
  for (std::size_t l = 0; l < landmarks.size(); ++l) {
    if (!same(edge.landmarks[l], landmarks[l])) return false;
  }
  return true;
}

template <int N>
void GuidanceRunCache<N>::FilterMemo::start(const EdgeSpec& edge, const OccupancyMap& map,
                                        const NavMatrix<N>& p) {
  valid = false;
  p_start = p;
  from = edge.from;
  to = edge.to;
  speed = edge.speed;
  navigation = edge.navigation;
  terrain = &map;
  landmarks.assign(edge.landmarks.begin(), edge.landmarks.end());
  counts.clear();
  measurements.clear();
  gains.clear();
  p_after.clear();
}

template <int N>
std::size_t GuidanceRunCache<N>::KeyHash::operator()(const Key& key) const {
  // FNV-1a over the bits: the key is compared exactly, so hashing the bits is consistent.
  std::uint64_t hash = 1469598103934665603ull;
  const auto mix = [&hash](std::uint64_t bits) {
    for (int b = 0; b < 8; ++b) {
      hash ^= (bits >> (8 * b)) & 0xffu;
      hash *= 1099511628211ull;
    }
  };
  for (const double v : key.values) mix(std::bit_cast<std::uint64_t>(v));
  mix(std::uint64_t(std::uint32_t(key.substeps)));
  mix(std::uint64_t(key.mode));
  return std::size_t(hash);
}

template class GuidanceRunCache<6>;
template class GuidanceRunCache<9>;
template class EdgePropagator<6>;
template class EdgePropagator<9>;

}  // namespace corridor
