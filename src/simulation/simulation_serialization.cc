// The simulation report as files (docs/simulation.md): JSON (corridor-simulation/1) and
// Markdown; the figures are corridor::report's (report/simulation_figure.h).
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

#include "corridor/core/files.h"
#include "corridor/core/mode_descriptor.h"
#include "corridor/core/text.h"
#include "corridor/simulation/simulation_report.h"

namespace corridor {
namespace {

using Json = nlohmann::ordered_json;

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
  return std::isfinite(x) ? fixed_decimals(x, decimals) : "-";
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
  text += " / ";
  text += descriptor(*p.guidance).short_label;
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
