#include "corridor/simulation/simulation_report.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <utility>

#include "corridor/io/files.h"
#include "corridor/pipeline/replan.h"
#include "corridor/simulation/event_flight.h"
#include "corridor/simulation/shortest_safe_path.h"

namespace corridor {
namespace {

using Json = nlohmann::ordered_json;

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

Json number(double x) { return std::isfinite(x) ? Json(x) : Json(); }

Json vec_json(const Vec6& v) {
  Json a = Json::array();
  for (int k = 0; k < 6; ++k) a.push_back(number(v(k)));
  return a;
}

Json vec3_json(const Vec3& v) { return Json::array({number(v.x()), number(v.y()), number(v.z())}); }

Json matrix_json(const Mat6& m) {
  Json rows = Json::array();
  for (int r = 0; r < 6; ++r) {
    Json row = Json::array();
    for (int c = 0; c < 6; ++c) row.push_back(number(m(r, c)));
    rows.push_back(std::move(row));
  }
  return rows;
}

Json interval_json(const Interval& i) { return Json::array({number(i.low), number(i.high)}); }

Json consistency_json(const ErrorConsistency& c) {
  if (!c.defined) return Json();
  return {{"nees_mean", number(c.nees_mean)},
          {"nees_position_mean", number(c.nees_position_mean)},
          {"inside_2sigma", number(c.inside_2sigma)},
          {"inside_2sigma_ci", interval_json(c.inside_2sigma_ci)},
          {"position_sigma_ratio", number(c.position_sigma_ratio)}};
}

Json node_json(const NodeConsistency& n) {
  const NodePrediction& p = n.prediction;
  Json j;
  j["index"] = Json::array({p.index.i, p.index.j, p.index.k});
  j["position"] = vec3_json(p.position);
  j["t_s"] = p.t_s;
  j["navigation"] = p.navigation ? Json(std::string(to_string(*p.navigation))) : Json();
  j["guidance"] = p.guidance ? Json(std::string(to_string(*p.guidance))) : Json();
  j["first_contacts"] = n.first_contacts;
  j["mean_e"] = vec_json(n.mean_e);
  j["sample_cov_e"] = matrix_json(n.sample_cov_e);
  j["mean_xtilde"] = vec_json(n.mean_xtilde);
  j["sample_cov_xtilde"] = matrix_json(n.sample_cov_xtilde);
  j["paper"] = consistency_json(n.paper);
  j["joint"] = consistency_json(n.joint);
  j["localization"] = consistency_json(n.localization);
  j["predicted"] = {{"P", matrix_json(p.P)},
                    {"E_paper", matrix_json(p.E_paper)},
                    {"E_joint", matrix_json(p.E_joint)}};
  return j;
}

double millimetre(double x) { return std::round(x * 1000.0) / 1000.0 + 0.0; }

// The first `count` sampled trajectories: run, whether and where it first touched an obstacle,
// its true positions (the start and every sub-step) to the millimetre.
Json trajectories_json(const FlightReport& f, std::size_t count) {
  Json tracks = Json::array();
  for (std::size_t r = 0; r < std::min(count, f.trajectories.size()); ++r) {
    const std::vector<Vec3>& points = f.trajectories[r];
    Json positions = Json::array();
    for (const Vec3& p : points) {
      positions.push_back({millimetre(p.x()), millimetre(p.y()), millimetre(p.z())});
    }
    const bool collided = r < f.trajectory_collided.size() && f.trajectory_collided[r];
    const std::size_t sample =
        r < f.trajectory_collision_sample.size() ? f.trajectory_collision_sample[r] : 0;
    Json collision;
    if (collided && sample < points.size()) collision = positions[sample];
    tracks.push_back({{"run", r},
                      {"collided", collided},
                      {"collision", std::move(collision)},
                      {"positions", std::move(positions)}});
  }
  return tracks;
}

Json flight_json(const FlightReport& f, std::size_t json_trajectories) {
  Json nodes = Json::array();
  for (const NodeConsistency& n : f.nodes) nodes.push_back(node_json(n));
  Json j = {{"name", f.name},
            {"length_m", f.length_m},
            {"duration_s", f.duration_s},
            {"ins_only_s", f.ins_only_s},
            {"collisions", f.collisions},
            {"collision_rate", f.collision_rate},
            {"collision_ci", interval_json(f.collision_ci)},
            {"nodes", std::move(nodes)}};
  if (json_trajectories > 0) j["trajectories"] = trajectories_json(f, json_trajectories);
  return j;
}

// ----------------------------------------------------------------------------------------------
// Markdown.

std::string fixed(double x, int decimals) {
  if (!std::isfinite(x)) return "-";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, x);
  return buffer;
}

std::string percent(double share, int decimals = 1) {
  return fixed(100.0 * share, decimals) + " %";
}

std::string interval_percent(const Interval& i) {
  return "[" + fixed(100.0 * i.low, 1) + ", " + fixed(100.0 * i.high, 1) + "] %";
}

std::string modes_text(const NodePrediction& p) {
  if (!p.navigation || !p.guidance) return "start";
  std::string text(to_string(*p.navigation));
  text += p.guidance == GuidanceMode::kWallFollowing ? " / wall" : " / wp";
  return text;
}

// A value flagged when it lies outside the interval expected of a consistent model.
std::string flagged(double value, const Interval& expected, int decimals) {
  const std::string text = fixed(value, decimals);
  return expected.contains(value) ? text : "**" + text + "**";
}

double position_sigma(const Mat6& m) {
  return std::sqrt(std::max(0.0, m.topLeftCorner<3, 3>().trace()));
}

std::string consistency_table(const FlightReport& f, const ConsistencyExpectations& x) {
  std::string md =
      "| node | t (s) | modes | RMS pos. error MC (m) | joint (m) | paper (m) | NEES joint | "
      "NEES paper | in 2-sigma joint | in 2-sigma paper | loc. NEES | loc. in 2-sigma | first "
      "contacts |\n"
      "|---:|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (std::size_t k = 0; k < f.nodes.size(); ++k) {
    const NodeConsistency& n = f.nodes[k];
    const auto share = [&](const ErrorConsistency& c) {
      return c.defined
                 ? flagged(100.0 * c.inside_2sigma,
                           {100.0 * x.inside_2sigma_range.low, 100.0 * x.inside_2sigma_range.high},
                           1)
                 : std::string("-");
    };
    const auto nees = [&](const ErrorConsistency& c) {
      return c.defined ? flagged(c.nees_mean, x.nees_mean, 2) : std::string("-");
    };
    const Vec6 mean = n.mean_e;
    const double rms =
        std::sqrt(n.sample_cov_e.topLeftCorner<3, 3>().trace() + mean.head<3>().squaredNorm());
    md += "| " + std::to_string(k) + " | " + fixed(n.prediction.t_s, 1) + " | " +
          modes_text(n.prediction) + " | " + fixed(rms, 2) + " | " +
          fixed(position_sigma(n.prediction.E_joint), 2) + " | " +
          fixed(position_sigma(n.prediction.E_paper), 2) + " | " + nees(n.joint) + " | " +
          nees(n.paper) + " | " + share(n.joint) + " | " + share(n.paper) + " | " +
          nees(n.localization) + " | " + share(n.localization) + " | " +
          std::to_string(n.first_contacts) + " |\n";
  }
  return md;
}

std::string collision_row(const FlightReport& f) {
  return "| " + f.name + " | " + fixed(f.length_m, 1) + " | " + fixed(f.duration_s, 1) + " | " +
         fixed(f.ins_only_s, 1) + " | " + std::to_string(f.collisions) + " | " +
         percent(f.collision_rate) + " | " + interval_percent(f.collision_ci) + " |\n";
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

Result<SimulationReport> simulate_plan(const PlanningSession& session, const Plan& plan,
                                       const SimulatePlanOptions& options) {
  if (plan.status != PlanStatus::kFound) {
    return make_error(ErrorCode::kInvalidInput, "the plan's status is " +
                                                    std::string(to_string(plan.status)) +
                                                    ": there is no path to fly");
  }
  if (!plan.scenario.empty() && plan.scenario != session.scenario().name) {
    return make_error(ErrorCode::kInvalidInput, "the plan was made for scenario '" + plan.scenario +
                                                    "', not '" + session.scenario().name + "'");
  }
  if (options.simulation.runs < 2) {
    return make_error(ErrorCode::kInvalidInput, "at least 2 runs are needed for a covariance");
  }
  const auto plan_model = plan.execution_model.empty()
                              ? std::optional<ExecutionModelKind>(ExecutionModelKind::kJoint)
                              : parse_execution_model(plan.execution_model);
  if (!plan_model) {
    return make_error(ErrorCode::kInvalidInput,
                      "unknown execution model '" + plan.execution_model + "' in the plan");
  }
  const auto started = std::chrono::steady_clock::now();
  const PlanPath& path = plan.smoothed.empty() ? plan.raw : plan.smoothed;
  // A plan made in flight starts from its own belief, in the world its observations describe.
  const std::optional<StartState> start = start_state_of(plan);
  Result<Flight> flight =
      flight_from_plan(session, path, *plan_model, "plan", start ? &*start : nullptr);
  if (!flight) return flight.error();
  if (plan.replan) {
    Result<std::vector<Observation>> seen = ReplanSession::observations_of(plan);
    if (!seen) return seen.error();
    if (Status applied = apply_to_flight(session, *seen, *flight, start ? &*start : nullptr);
        !applied) {
      return applied.error();
    }
  }

  SimulationReport report;
  std::optional<Flight> baseline;
  if (options.baseline) {
    Result<ShortestPath> shortest = shortest_safe_path(session.context());
    if (!shortest) {
      report.baseline_problem = shortest.error().message;
    } else {
      const std::vector<PathStep> steps = baseline_steps(session.context(), shortest->nodes);
      Result<Flight> made = flight_from_steps(session, steps, "baseline");
      if (!made) return made.error();
      baseline = std::move(*made);
    }
  }

  SimulationOptions simulation = options.simulation;
  const std::size_t requested = simulation.runs;
  SimulationStop stop = SimulationStop::kNone;
  const auto stop_message = [&](std::size_t flown) {
    std::string why;
    switch (stop) {
      case SimulationStop::kTimeLimit:
        why = "time limit of " + fixed(options.simulation.time_limit_s, 3) + " s reached";
        break;
      case SimulationStop::kMemoryLimit:
        why = "memory limit of " +
              fixed(double(options.simulation.memory_limit_bytes) / double(std::uint64_t{1} << 20),
                    1) +
              " MiB for the run records reached";
        break;
      case SimulationStop::kCancelled:
        why = "interrupted";
        break;
      case SimulationStop::kNone:
        break;
    }
    return why + " after " + std::to_string(flown) + " of " + std::to_string(requested) + " runs";
  };
  // Both flights' records share the memory budget: cap the runs once, for both.
  if (simulation.memory_limit_bytes > 0) {
    const std::size_t sampled = std::min(simulation.sample_trajectories, simulation.runs);
    SimulationRecordBytes bytes = simulation_record_bytes(*flight, sampled);
    if (baseline) {
      const SimulationRecordBytes more = simulation_record_bytes(*baseline, sampled);
      bytes.per_run += more.per_run;
      bytes.fixed += more.fixed;
    }
    const std::uint64_t limit = simulation.memory_limit_bytes;
    const std::uint64_t fit = limit > bytes.fixed ? (limit - bytes.fixed) / bytes.per_run : 0;
    if (fit < simulation.runs) {
      simulation.runs = std::size_t(fit);
      stop = SimulationStop::kMemoryLimit;
    }
    simulation.memory_limit_bytes = 0;
  }
  const auto refuse_partial = [&](std::size_t flown) -> Error {
    return make_error(ErrorCode::kBudgetExceeded,
                      stop_message(flown) + (options.simulation.keep_partial
                                                 ? ": at least 2 runs are needed for a covariance"
                                                 : ""));
  };
  if (stop != SimulationStop::kNone && (!simulation.keep_partial || simulation.runs < 2)) {
    return refuse_partial(simulation.runs);
  }

  Result<MonteCarloResult> mc = simulate_flight(session.context(), *flight, simulation);
  if (!mc) return mc.error();
  if (mc->stop != SimulationStop::kNone && mc->stop != SimulationStop::kMemoryLimit) {
    stop = mc->stop;
    if (mc->runs < 2) return refuse_partial(mc->runs);
  }

  std::optional<MonteCarloResult> flown;
  if (baseline && stop != SimulationStop::kNone && stop != SimulationStop::kMemoryLimit) {
    report.baseline_problem =
        "not flown: the plan's flight stopped (" + stop_message(mc->runs) + ")";
  } else if (baseline) {
    SimulationOptions second = simulation;
    if (second.time_limit_s > 0.0) {
      const double spent =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
      second.time_limit_s = std::max(second.time_limit_s - spent, 1e-9);
    }
    Result<MonteCarloResult> result = simulate_flight(session.context(), *baseline, second);
    if (!result) return result.error();
    if (result->stop != SimulationStop::kNone) {
      stop = result->stop;
      if (result->runs >= 2) {
        mc->keep_first(result->runs);  // both flights over the same first runs
        flown = std::move(*result);
      } else {
        report.baseline_problem = "not flown: " + stop_message(result->runs);
      }
    } else {
      flown = std::move(*result);
    }
  }

  report.scenario = session.scenario().name;
  report.plan_modes = plan.modes;
  report.plan_execution_model = std::string(to_string(*plan_model));
  report.runs = mc->runs;
  report.seed = options.simulation.seed;
  report.json_trajectories = options.json_trajectories;
  report.requested_runs = requested;
  report.stop = stop;
  if (stop != SimulationStop::kNone) report.stop_message = stop_message(mc->runs);
  report.corner_feedforward = options.simulation.corner_feedforward;
  report.exact_truth = options.simulation.exact_truth;
  report.filter_linearization = options.simulation.filter_linearization;
  report.expectations = consistency_expectations(report.runs, options.confidence);
  report.plan = summarize_flight(*flight, *mc, options.confidence);
  if (flown) report.baseline = summarize_flight(*baseline, *flown, options.confidence);
  return report;
}

std::string simulation_report_to_json(const SimulationReport& report) {
  const ConsistencyExpectations& x = report.expectations;
  Json j;
  j["format"] = kSimulationReportFormat;
  j["scenario"] = report.scenario;
  j["plan_modes"] = report.plan_modes;
  j["plan_execution_model"] = report.plan_execution_model;
  j["runs"] = report.runs;
  if (report.stop != SimulationStop::kNone) {
    j["requested_runs"] = report.requested_runs;
    j["stopped"] = report.stop_message;
  }
  j["seed"] = report.seed;
  j["confidence"] = x.confidence;
  j["corner_feedforward"] = report.corner_feedforward;
  j["exact_truth"] = report.exact_truth;
  j["filter_linearization"] = std::string(to_string(report.filter_linearization));
  j["collision_rate"] = report.plan.collision_rate;
  j["collision_ci"] = interval_json(report.plan.collision_ci);
  j["expectations"] = {{"nees_mean", 6},
                       {"nees_mean_bounds", interval_json(x.nees_mean)},
                       {"nees_position_mean", 3},
                       {"nees_position_bounds", interval_json(x.nees_position_mean)},
                       {"inside_2sigma", x.inside_2sigma},
                       {"inside_2sigma_range", interval_json(x.inside_2sigma_range)}};
  j["plan"] = flight_json(report.plan, report.json_trajectories);
  j["baseline"] =
      report.baseline ? flight_json(*report.baseline, report.json_trajectories) : Json();
  if (!report.baseline) j["baseline_problem"] = report.baseline_problem;
  return j.dump(2) + "\n";
}

std::string simulation_report_to_markdown(const SimulationReport& report,
                                          const std::string& figure_file) {
  const ConsistencyExpectations& x = report.expectations;
  std::string md = "# Monte Carlo flight: " + report.scenario + ", plan " + report.plan_modes +
                   " (" + report.plan_execution_model + " model)\n\n";
  md += std::to_string(report.runs) + " runs, seed " + std::to_string(report.seed) +
        ": the closed loop (true motion, simulated sensors, navigation filter, guidance law) "
        "flown along the plan's segments with its modes" +
        (report.corner_feedforward ? ", corners flown with the nominal velocity change as "
                                     "feedforward"
                                   : ", no corner feedforward") +
        (report.exact_truth ? ", exact truth integration" : "") + ", filter linearized " +
        (report.filter_linearization == FilterLinearization::kNominal ? "on the reference"
                                                                      : "at its estimate (EKF)") +
        ".\n\n";
  if (report.stop != SimulationStop::kNone) {
    md += "**Partial result**: " + report.stop_message +
          "; every statistic below is over runs 0 to " +
          std::to_string(report.runs > 0 ? report.runs - 1 : 0) + ".\n\n";
  }
  md +=
      "## Collisions\n\nShare of runs whose safety ellipsoid S, centred on the true position, "
      "touched an occupied node (Wilson " +
      fixed(100.0 * x.confidence, 0) +
      " % interval). The baseline is the shortest lattice "
      "path for S alone, flown on GPS/INS where GPS is available and INS-only elsewhere.\n\n";
  md +=
      "| flight | length (m) | time (s) | INS-only (s) | collisions | rate | interval |\n"
      "|---|---:|---:|---:|---:|---:|---|\n";
  md += collision_row(report.plan);
  if (report.baseline) {
    md += collision_row(*report.baseline);
  } else if (!report.baseline_problem.empty()) {
    md += "\nNo baseline: " + report.baseline_problem + "\n";
  }
  md += "\n## Consistency of the predicted covariances\n\n";
  md +=
      "Per node: the RMS position error of the runs and the position sigma sqrt(tr E_X) of "
      "each execution model; the mean NEES of the flown error e against E (6-D, expected 6, "
      "consistent in [" +
      fixed(x.nees_mean.low, 2) + ", " + fixed(x.nees_mean.high, 2) +
      "]) and the share of runs inside the 2-sigma position ellipsoid (expected " +
      percent(x.inside_2sigma) + ", consistent in [" + fixed(100.0 * x.inside_2sigma_range.low, 1) +
      ", " + fixed(100.0 * x.inside_2sigma_range.high, 1) +
      "] %); the same for the estimation error x~ against P (loc.); the runs whose first "
      "contact with an obstacle was on the leg into the node. Bold: outside the consistent "
      "range.\n\n";
  md += "### Plan\n\n" + consistency_table(report.plan, x);
  if (report.baseline) md += "\n### Baseline\n\n" + consistency_table(*report.baseline, x);
  if (!figure_file.empty()) {
    md += "\n![True paths of sampled runs over the predicted 2-sigma corridors](" + figure_file +
          ")\n";
  }
  return md;
}

std::string collision_comparison_table(std::span<const SimulationReport> reports) {
  std::string md =
      "| scenario | plan | plan length (m) | plan collisions | baseline length (m) | "
      "baseline INS-only (s) | baseline collisions |\n"
      "|---|---|---:|---|---:|---:|---|\n";
  for (const SimulationReport& r : reports) {
    md += "| " + r.scenario + " | " + r.plan_modes + " | " + fixed(r.plan.length_m, 1) + " | " +
          percent(r.plan.collision_rate) + " " + interval_percent(r.plan.collision_ci) + " | ";
    if (r.baseline) {
      md += fixed(r.baseline->length_m, 1) + " | " + fixed(r.baseline->ins_only_s, 1) + " | " +
            percent(r.baseline->collision_rate) + " " + interval_percent(r.baseline->collision_ci) +
            " |\n";
    } else {
      md += "- | - | none: " + r.baseline_problem + " |\n";
    }
  }
  return md;
}

ReportFiles report_files(const std::string& output) {
  std::string stem = output;
  if (stem.size() > 5 && stem.compare(stem.size() - 5, 5, ".json") == 0) {
    stem.resize(stem.size() - 5);
  }
  return {stem + ".json", stem + ".md", stem + ".png"};
}

Status write_text_file(const std::string& path, const std::string& text) {
  return write_file_atomically(path, text);
}

}  // namespace corridor
