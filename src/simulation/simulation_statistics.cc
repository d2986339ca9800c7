// The consistency statistics of a simulated flight (issue 5): NEES of E and P against the runs'
// errors, 2-sigma shares with their expected intervals, the runs' sample moments per node.
#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

#include "corridor/simulation/simulation_report.h"

namespace corridor {
namespace {

// e^T C^-1 e for every run at one node, through one Cholesky factor.
template <int D>
struct Whitener {
  Eigen::LLT<Eigen::Matrix<double, D, D>> llt;
  bool ok = false;
  explicit Whitener(const Eigen::Matrix<double, D, D>& covariance) : llt(covariance) {
    ok = llt.info() == Eigen::Success && covariance.allFinite();
  }
  double nees(const Eigen::Matrix<double, D, 1>& e) const {
    return llt.matrixL().solve(e).squaredNorm();
  }
};

// `select` picks the error (e or x~) of a run.
template <class Select>
ErrorConsistency consistency(const MonteCarloResult& mc, std::size_t node, const Mat6& predicted,
                             const Mat6& sample_cov, double confidence, Select select) {
  ErrorConsistency out;
  const Whitener<6> full(predicted);
  const Whitener<3> position(predicted.topLeftCorner<3, 3>());
  if (!full.ok || !position.ok) return out;
  out.defined = true;
  double nees_sum = 0.0;
  double position_sum = 0.0;
  std::size_t inside = 0;
  for (std::size_t r = 0; r < mc.runs; ++r) {
    const Vec6& e = select(mc.error(r, node));
    nees_sum += full.nees(e);
    const double q = position.nees(e.head<3>());
    position_sum += q;
    if (q <= kTwoSigmaSquared) ++inside;
  }
  const double runs = double(mc.runs);
  out.nees_mean = nees_sum / runs;
  out.nees_position_mean = position_sum / runs;
  out.inside_2sigma = double(inside) / runs;
  out.inside_2sigma_ci = wilson_interval(inside, mc.runs, confidence);
  out.position_sigma_ratio =
      std::sqrt(sample_cov.topLeftCorner<3, 3>().trace() / predicted.topLeftCorner<3, 3>().trace());
  return out;
}

template <class Select>
void sample_moments(const MonteCarloResult& mc, std::size_t node, Select select, Vec6& mean,
                    Mat6& cov) {
  mean.setZero();
  for (std::size_t r = 0; r < mc.runs; ++r) mean += select(mc.error(r, node));
  mean /= double(mc.runs);
  cov.setZero();
  for (std::size_t r = 0; r < mc.runs; ++r) {
    const Vec6 d = select(mc.error(r, node)) - mean;
    cov.noalias() += d * d.transpose();
  }
  cov /= double(mc.runs > 1 ? mc.runs - 1 : 1);
}

}  // namespace

FlightReport summarize_flight(const Flight& flight, const MonteCarloResult& mc, double confidence) {
  FlightReport report;
  report.name = flight.name;
  report.length_m = flight.length_m();
  report.duration_s = flight.duration_s();
  report.ins_only_s = flight.ins_only_time_s();
  report.collisions = mc.collisions();
  report.collision_rate = double(report.collisions) / double(mc.runs);
  report.collision_ci = wilson_interval(report.collisions, mc.runs, confidence);
  const auto flown = [](const NodeError& e) -> const Vec6& { return e.e; };
  const auto estimation = [](const NodeError& e) -> const Vec6& { return e.xtilde; };
  for (std::size_t k = 0; k < flight.nodes.size() && k < mc.node_count; ++k) {
    NodeConsistency n;
    n.prediction = flight.nodes[k];
    sample_moments(mc, k, flown, n.mean_e, n.sample_cov_e);
    sample_moments(mc, k, estimation, n.mean_xtilde, n.sample_cov_xtilde);
    n.paper = consistency(mc, k, n.prediction.E_paper, n.sample_cov_e, confidence, flown);
    n.joint = consistency(mc, k, n.prediction.E_joint, n.sample_cov_e, confidence, flown);
    n.localization =
        consistency(mc, k, n.prediction.P, n.sample_cov_xtilde, confidence, estimation);
    report.nodes.push_back(std::move(n));
  }
  for (const RunOutcome& o : mc.outcomes) {
    if (!o.collided) continue;
    const std::size_t node = o.collision_time_s > 0.0 ? o.collision_leg + 1 : 0;
    if (node < report.nodes.size()) ++report.nodes[node].first_contacts;
  }
  report.trajectories = mc.trajectories;
  for (std::size_t r = 0; r < mc.trajectories.size(); ++r) {
    report.trajectory_collided.push_back(mc.outcomes[r].collided);
    report.trajectory_collision_sample.push_back(mc.outcomes[r].collision_sample);
  }
  report.corridor = flight.corridor;
  report.legs = flight.legs;
  return report;
}

ConsistencyExpectations consistency_expectations(std::size_t runs, double confidence) {
  ConsistencyExpectations x;
  x.confidence = confidence;
  x.nees_mean = mean_nees_bounds(6, runs, confidence);
  x.nees_position_mean = mean_nees_bounds(3, runs, confidence);
  x.inside_2sigma = two_sigma_probability();
  // The share a consistent model gives falls in p0 +- z sqrt(p0 (1 - p0) / R) (normal
  // approximation of the binomial; R p0 (1 - p0) is in the hundreds here).
  const double z = normal_quantile(0.5 * (1.0 + confidence));
  const double half = z * std::sqrt(x.inside_2sigma * (1.0 - x.inside_2sigma) /
                                    double(std::max<std::size_t>(runs, 1)));
  x.inside_2sigma_range = {x.inside_2sigma - half, x.inside_2sigma + half};
  return x;
}

}  // namespace corridor
