#include "corridor/report/benchmark_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>
#include <utility>
#include <vector>

#include "corridor/core/files.h"
#include "corridor/core/text.h"
#include "corridor/pipeline/planning_session.h"
#include "corridor/report/figures.h"

namespace corridor {
namespace {

std::string fixed(double value, int decimals) { return fixed_decimals(value, decimals); }

const BenchmarkRow* find_row(const BenchmarkResult& result, const std::string& scenario,
                             const std::string& modes, ExecutionModelKind model) {
  for (const BenchmarkRow& row : result.rows) {
    if (row.scenario == scenario && row.modes == modes && row.execution_model == model) return &row;
  }
  return nullptr;
}

bool found(const BenchmarkRow* row) { return row && row->plan.status == PlanStatus::kFound; }

// Cost a is no higher than cost b, up to the last digits of the sums (relative 1e-9): the test of
// every "costs at most" claim of the report.
bool costs_at_most(double a, double b) { return a <= b * (1.0 + 1e-9); }

std::vector<std::string> scenarios_in_order(const BenchmarkResult& result) {
  std::vector<std::string> names;
  for (const BenchmarkRow& row : result.rows) {
    if (names.empty() || names.back() != row.scenario) names.push_back(row.scenario);
  }
  return names;
}

std::vector<ExecutionModelKind> models_in(const BenchmarkResult& result) {
  std::vector<ExecutionModelKind> models;
  for (const BenchmarkRow& row : result.rows) {
    if (std::find(models.begin(), models.end(), row.execution_model) == models.end()) {
      models.push_back(row.execution_model);
    }
  }
  return models;
}

std::string model_name(ExecutionModelKind model) { return std::string(to_string(model)); }

// A claim about `scenario` in words, its verdict and evidence still to find.
Finding claim(ClaimKind kind, std::string scenario, std::string what) {
  Finding f;
  f.kind = kind;
  f.scenario = std::move(scenario);
  f.claim = std::move(what);
  return f;
}

void nested_cost_findings(const BenchmarkResult& result, std::vector<Finding>& out) {
  for (const std::string& scenario : scenarios_in_order(result)) {
    for (ExecutionModelKind model : models_in(result)) {
      const BenchmarkRow* t1 = find_row(result, scenario, "TEST1", model);
      const BenchmarkRow* t4 = find_row(result, scenario, "TEST4", model);
      if (!t1 || !t4) continue;
      // The search's own result (raw path) and the reported plan (smoothed) are claims of their
      // own: the nesting argument covers the first; smoothing is a greedy pass over each raw path.
      for (const bool smoothed : {false, true}) {
        Finding f =
            claim(smoothed ? ClaimKind::kSmoothedNested : ClaimKind::kSearchNested, scenario,
                  std::string(smoothed ? "smoothed plan" : "search (raw path)") +
                      ": TEST4 costs at most TEST1 (" + model_name(model) + ")");
        if (!found(t1)) {
          f.holds = true;
          f.evidence = "TEST1 found no path; TEST4: " + std::string(to_string(t4->plan.status));
        } else if (!found(t4)) {
          f.evidence = "TEST1 found a path but TEST4 did not: " + t4->plan.message;
        } else {
          const PlanPath& p1 = smoothed ? t1->plan.smoothed : t1->plan.raw;
          const PlanPath& p4 = smoothed ? t4->plan.smoothed : t4->plan.raw;
          f.holds = costs_at_most(p4.cost_m3, p1.cost_m3);
          f.evidence = fixed(p4.cost_m3, 0) + " vs " + fixed(p1.cost_m3, 0) + " m^3 (" +
                       fixed(100.0 * (p4.cost_m3 / p1.cost_m3 - 1.0), 2) + " %)";
        }
        out.push_back(std::move(f));
      }
    }
  }
}

void canyon_findings(const BenchmarkResult& result, std::vector<Finding>& out) {
  for (ExecutionModelKind model : models_in(result)) {
    const BenchmarkRow* t[5] = {nullptr, find_row(result, "canyon", "TEST1", model),
                                find_row(result, "canyon", "TEST2", model),
                                find_row(result, "canyon", "TEST3", model),
                                find_row(result, "canyon", "TEST4", model)};
    for (int k = 1; k <= 2; ++k) {
      if (!t[k]) continue;
      Finding f = claim(ClaimKind::kCanyonNoGpsDenied, "canyon",
                        "TEST" + std::to_string(k) +
                            " does not fly the GPS-denied canyon at the flight level (" +
                            model_name(model) + ")");
      const double denied = t[k]->exposure.gps_denied_at_flight_level_m;
      f.holds = found(t[k]) ? denied < 2.0 : true;
      f.evidence = found(t[k]) ? fixed(denied, 1) + " m GPS-denied at the flight level, length " +
                                     fixed(t[k]->plan.smoothed.length_m, 1) + " m"
                               : std::string(to_string(t[k]->plan.status));
      out.push_back(std::move(f));
    }
    for (int k = 3; k <= 4; ++k) {
      if (!t[k]) continue;
      Finding f =
          claim(ClaimKind::kCanyonWallFollowing, "canyon",
                "TEST" + std::to_string(k) +
                    " flies the canyon at the flight level with wall following, on a shorter "
                    "path than TEST1 and TEST2 (" +
                    model_name(model) + ")");
      if (!found(t[k])) {
        f.evidence = std::string(to_string(t[k]->plan.status));
        out.push_back(std::move(f));
        continue;
      }
      const PathExposure& e = t[k]->exposure;
      const double length = t[k]->plan.smoothed.length_m;
      bool shorter = true;
      for (int j = 1; j <= 2; ++j) {
        if (found(t[j])) shorter = shorter && length < t[j]->plan.smoothed.length_m;
      }
      f.holds = e.gps_denied_at_flight_level_m >= 40.0 && e.wall_following_m >= 40.0 && shorter;
      f.evidence = fixed(e.gps_denied_at_flight_level_m, 1) +
                   " m GPS-denied at the flight level, " + fixed(e.wall_following_m, 1) +
                   " m wall following, length " + fixed(length, 1) + " m";
      out.push_back(std::move(f));
    }
  }
}

void field_findings(const BenchmarkResult& result, std::vector<Finding>& out) {
  for (ExecutionModelKind model : models_in(result)) {
    const BenchmarkRow* t4 = find_row(result, "field", "TEST4", model);
    if (!t4) continue;
    Finding f = claim(ClaimKind::kFieldLandmark, "field",
                      "TEST4 uses landmark navigation somewhere (" + model_name(model) + ")");
    const double share = t4->shares.navigation[std::size_t(NavigationMode::kLandmark)];
    f.holds = found(t4) && share > 0.0;
    f.evidence = found(t4) ? fixed(100.0 * share, 1) + " % of the path on landmark/INS"
                           : std::string(to_string(t4->plan.status));
    out.push_back(std::move(f));
  }
}

bool pareto_found(const BenchmarkRow* row) {
  return row && row->pareto && row->pareto->status == PlanStatus::kFound;
}

// The Pareto search's claims (docs/model.md 8a): the nesting of its raw costs over the mode sets,
// and that it never costs more than the single-label search with the same modes.
void pareto_findings(const BenchmarkResult& result, std::vector<Finding>& out) {
  for (const std::string& scenario : scenarios_in_order(result)) {
    for (ExecutionModelKind model : models_in(result)) {
      std::map<std::string, const BenchmarkRow*> rows;
      for (const char* modes : {"TEST1", "TEST2", "TEST3", "TEST4"}) {
        const BenchmarkRow* row = find_row(result, scenario, modes, model);
        if (row && row->pareto) rows[modes] = row;
      }
      if (rows.empty()) continue;
      // Every pair of nested mode sets present: (larger, smaller).
      const std::pair<const char*, const char*> nested[] = {{"TEST2", "TEST1"},
                                                            {"TEST3", "TEST1"},
                                                            {"TEST4", "TEST2"},
                                                            {"TEST4", "TEST3"},
                                                            {"TEST4", "TEST1"}};
      std::string evidence;
      bool holds = true, any = false;
      for (const auto& [larger, smaller] : nested) {
        const auto a = rows.find(larger), b = rows.find(smaller);
        if (a == rows.end() || b == rows.end() || !pareto_found(b->second)) continue;
        any = true;
        const std::string pair = std::string(larger) + " <= " + smaller;
        if (!pareto_found(a->second)) {
          holds = false;
          evidence += (evidence.empty() ? "" : "; ") + pair + ": " + larger + " " +
                      std::string(to_string(a->second->pareto->status));
          continue;
        }
        const double ca = a->second->pareto->raw.cost_m3, cb = b->second->pareto->raw.cost_m3;
        const bool ok = costs_at_most(ca, cb);
        holds = holds && ok;
        evidence += (evidence.empty() ? "" : "; ") + pair + ": " + fixed(ca, 0) + " vs " +
                    fixed(cb, 0) + (ok ? "" : " (**broken**)");
      }
      if (any) {
        Finding f = claim(ClaimKind::kParetoNested, scenario,
                          "Pareto search (raw path): the mode sets nest, TEST4 <= TEST2, TEST3 <= "
                          "TEST1 (" +
                              model_name(model) + ")");
        f.holds = holds;
        f.evidence = evidence + " m^3";
        out.push_back(std::move(f));
      }
      Finding f = claim(ClaimKind::kParetoNoCostlier, scenario,
                        "Pareto search (raw path) costs no more than the single-label search "
                        "with the same modes (" +
                            model_name(model) + ")");
      f.holds = true;
      double worst = -1e300;
      std::string worst_modes;
      for (const auto& [modes, row] : rows) {
        if (row->plan.status != PlanStatus::kFound) continue;
        if (!pareto_found(row)) {
          f.holds = false;
          f.evidence = modes + ": single-label found a path, Pareto " +
                       std::string(to_string(row->pareto->status));
          break;
        }
        const double change = row->pareto->raw.cost_m3 / row->plan.raw.cost_m3 - 1.0;
        f.holds = f.holds && costs_at_most(row->pareto->raw.cost_m3, row->plan.raw.cost_m3);
        if (change > worst) {
          worst = change;
          worst_modes = modes;
        }
      }
      if (f.evidence.empty()) {
        f.evidence = worst_modes.empty()
                         ? std::string("no single-label path found")
                         : "largest change " + fixed(100.0 * worst, 2) + " % (" + worst_modes + ")";
      }
      out.push_back(std::move(f));
    }
  }
}

// The two searches side by side, every run planned with both (issue 17).
std::string pareto_section(const BenchmarkResult& result) {
  std::string table;
  for (const BenchmarkRow& row : result.rows) {
    if (!row.pareto) continue;
    const Plan& s = row.plan;
    const Plan& p = *row.pareto;
    const bool both = s.status == PlanStatus::kFound && p.status == PlanStatus::kFound;
    const auto cost = [](const Plan& plan, const PlanPath& path) {
      return plan.status == PlanStatus::kFound ? fixed(path.cost_m3, 0)
                                               : std::string(to_string(plan.status));
    };
    const auto change = [&](double a, double b) {
      return both ? fixed(100.0 * (b / a - 1.0), 2) + " %" : std::string("-");
    };
    table += "| " + row.scenario + " | " + row.modes + " | " + model_name(row.execution_model) +
             " | " + cost(s, s.raw) + " | " + cost(p, p.raw) + " | " +
             change(s.raw.cost_m3, p.raw.cost_m3) + " | " + cost(s, s.smoothed) + " | " +
             cost(p, p.smoothed) + " | " + change(s.smoothed.cost_m3, p.smoothed.cost_m3) + " | " +
             std::to_string(s.stats.expanded) + " / " + std::to_string(p.stats.expanded) + " | " +
             fixed(s.stats.time_ms, 0) + " / " + fixed(p.stats.time_ms, 0) + " | " +
             (s.stats.time_ms > 0.0 ? fixed(p.stats.time_ms / s.stats.time_ms, 1) + " x"
                                    : std::string("-")) +
             " | " + std::to_string(p.stats.labels) + " | " +
             std::to_string(p.stats.max_labels_per_state) + " |\n";
  }
  if (table.empty()) return {};
  return "## Single-label against Pareto search\n\n"
         "Every run above planned a second time with the multi-label search (`--search pareto`, "
         "docs/model.md 8a: per state every label (cost, risk, joint covariance) no other "
         "dominates, at most `--pareto-max-labels` of them, the single-label search's label "
         "always kept). The single-label search is the paper's and the plans above; the Pareto "
         "plans are in `plans/*-pareto.json`. Costs in m^3; the change is Pareto over single; "
         "planning time is the search, re-evaluation and smoothing of one run (runs share the "
         "cores with `--jobs`); labels are those the Pareto search stored and the most one state "
         "held.\n\n"
         "| scenario | modes | model | single raw | Pareto raw | raw change | single smoothed | "
         "Pareto smoothed | smoothed change | expanded single / Pareto | planning ms single / "
         "Pareto | time ratio | labels | most per state |\n"
         "|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n" +
         table + "\n";
}

// Where a real city's plans are on the Earth (docs/formats.md "City maps and georeferenced
// scenarios"): the plan files carry the same object, and every node its lat_lon.
std::string georeference_line(const Georeference& g) {
  char text[512];
  std::snprintf(text, sizeof text,
                "Georeferenced: source CRS %s, local frame `%s` (%s), origin (%.3f, %.3f, %.3f) "
                "in %s = %.7f N, %.7f E; every height in %s. Plan files carry this as "
                "`georeference` and each node's WGS84 `lat_lon`.\n\n",
                g.crs.c_str(), std::string(to_string(g.local_frame)).c_str(),
                g.local_frame == LocalFrame::kCrs ? "the CRS's own axes, translated"
                                                  : "east-north-up at the origin",
                g.origin_crs.x(), g.origin_crs.y(), g.origin_crs.z(), g.crs.c_str(),
                g.origin_lat_lon_h.x(), g.origin_lat_lon_h.y(), g.height_datum.c_str());
  return text;
}

}  // namespace

std::vector<Finding> check_findings(const BenchmarkResult& result) {
  std::vector<Finding> findings;
  nested_cost_findings(result, findings);
  canyon_findings(result, findings);
  field_findings(result, findings);
  pareto_findings(result, findings);
  return findings;
}

std::string plan_figure_name(const std::string& scenario, ExecutionModelKind model) {
  return safe_file_name(scenario + "-" + model_name(model)) + ".png";
}

std::string availability_figure_name(const std::string& scenario) {
  return safe_file_name(scenario + "-availability") + ".png";
}

Status write_scenario_figures(const PlanningSession& session, std::span<const BenchmarkRow> rows,
                              const std::string& figures_dir) {
  std::error_code ec;
  std::filesystem::create_directories(figures_dir, ec);
  if (ec) return make_error(ErrorCode::kIo, figures_dir + ": cannot create: " + ec.message());
  std::set<ExecutionModelKind> models;
  for (const BenchmarkRow& row : rows) models.insert(row.execution_model);
  for (ExecutionModelKind model : models) {
    std::vector<PlanPanel> panels;
    for (const BenchmarkRow& row : rows) {
      if (row.execution_model == model) panels.push_back({row.modes, &row.plan});
    }
    const std::string path =
        (std::filesystem::path(figures_dir) / plan_figure_name(session.scenario().name, model))
            .string();
    if (Status s = render_plan_figure(session, panels, path); !s) return s;
  }
  const auto start = session.map().geometry().nearest(session.scenario().start);
  const std::string path =
      (std::filesystem::path(figures_dir) / availability_figure_name(session.scenario().name))
          .string();
  return render_availability_figure(session, start ? start->k : 0, path);
}

namespace {

std::string paper_versus_joint(const BenchmarkResult& result, const std::string& scenario) {
  const BenchmarkRow* pairs[2][5] = {};
  for (int k = 1; k <= 4; ++k) {
    pairs[0][k] =
        find_row(result, scenario, "TEST" + std::to_string(k), ExecutionModelKind::kPaper);
    pairs[1][k] =
        find_row(result, scenario, "TEST" + std::to_string(k), ExecutionModelKind::kJoint);
  }
  std::string text;
  for (int k = 1; k <= 4; ++k) {
    const BenchmarkRow* paper = pairs[0][k];
    const BenchmarkRow* joint = pairs[1][k];
    if (!paper || !joint) continue;
    text += "- TEST" + std::to_string(k) + ": ";
    if (!found(paper) || !found(joint)) {
      text += "paper " + std::string(to_string(paper->plan.status)) + ", joint " +
              std::string(to_string(joint->plan.status)) + ".\n";
      continue;
    }
    const double ratio = joint->plan.smoothed.cost_m3 / paper->plan.smoothed.cost_m3;
    const double ins_paper = paper->shares.navigation[0], ins_joint = joint->shares.navigation[0];
    text += "joint costs " + fixed(ratio, 3) + " x paper (" +
            fixed(joint->plan.smoothed.cost_m3, 0) + " vs " +
            fixed(paper->plan.smoothed.cost_m3, 0) + " m^3), length " +
            fixed(joint->plan.smoothed.length_m, 1) + " vs " +
            fixed(paper->plan.smoothed.length_m, 1) + " m, INS-only share " +
            fixed(100 * ins_joint, 0) + " % vs " + fixed(100 * ins_paper, 0) + " %.\n";
  }
  return text;
}

// Monte Carlo flights of the scenario's plans and of the uncertainty-blind baseline.
std::string collision_section(const BenchmarkResult& result, const std::string& scenario) {
  std::string md;
  const SimulationReport* any = nullptr;
  for (const BenchmarkRow& row : result.rows) {
    if (row.scenario != scenario || !row.simulation) continue;
    if (!any) {
      any = &*row.simulation;
      md += "Monte Carlo flight of each plan (" + std::to_string(any->runs) + " runs, seed " +
            std::to_string(any->seed) +
            ", `corridor simulate`): the share of runs whose safety "
            "ellipsoid S, centred on the true position, touched an occupied node, with its 95 % "
            "interval, and the mean NEES of the flown error against each model's E at the plan's "
            "nodes (consistent: within [" +
            fixed(any->expectations.nees_mean.low, 2) + ", " +
            fixed(any->expectations.nees_mean.high, 2) +
            "]). The baseline is a shortest path "
            "that ignores uncertainty (S only, GPS/INS assumed everywhere) flown under the real "
            "availability.\n\n"
            "| plan | collisions | 95 % interval | NEES joint (median node) | NEES paper (median "
            "node) |\n"
            "|---|---:|---|---:|---:|\n";
    }
    const FlightReport& f = row.simulation->plan;
    const auto median_nees = [&](bool joint) {
      std::vector<double> values;
      for (const NodeConsistency& n : f.nodes) {
        const ErrorConsistency& c = joint ? n.joint : n.paper;
        if (c.defined) values.push_back(c.nees_mean);
      }
      if (values.empty()) return std::string("-");
      std::nth_element(values.begin(), values.begin() + std::ptrdiff_t(values.size() / 2),
                       values.end());
      return fixed(values[values.size() / 2], 2);
    };
    md += "| " + row.modes + " (" + model_name(row.execution_model) + ") | " +
          fixed(100.0 * f.collision_rate, 1) + " % | [" + fixed(100.0 * f.collision_ci.low, 1) +
          ", " + fixed(100.0 * f.collision_ci.high, 1) + "] % | " + median_nees(true) + " | " +
          median_nees(false) + " |\n";
  }
  if (any && any->baseline) {
    const FlightReport& b = *any->baseline;
    md += "| baseline (uncertainty-blind shortest path) | " + fixed(100.0 * b.collision_rate, 1) +
          " % | [" + fixed(100.0 * b.collision_ci.low, 1) + ", " +
          fixed(100.0 * b.collision_ci.high, 1) + "] % | | |\n";
  }
  return md.empty() ? md : md + "\n";
}

// Joint's cost relative to paper's over every scenario and mode set both found, split by whether
// the joint plan flies any INS-only stretch.
std::string models_summary(const BenchmarkResult& result) {
  double lo = 0, hi = 0, sum = 0;
  int count = 0, with_ins = 0;
  for (const BenchmarkRow& joint : result.rows) {
    if (joint.execution_model != ExecutionModelKind::kJoint) continue;
    const BenchmarkRow* paper =
        find_row(result, joint.scenario, joint.modes, ExecutionModelKind::kPaper);
    if (!found(&joint) || !found(paper)) continue;
    const double ratio = joint.plan.smoothed.cost_m3 / paper->plan.smoothed.cost_m3;
    lo = count == 0 ? ratio : std::min(lo, ratio);
    hi = count == 0 ? ratio : std::max(hi, ratio);
    sum += ratio;
    ++count;
    with_ins += joint.shares.navigation[std::size_t(NavigationMode::kIns)] > 0 ? 1 : 0;
  }
  if (count == 0) return "No scenario was planned with both models.\n";
  return "Over the " + std::to_string(count) +
         " runs planned with both models, `joint`'s cost is " + fixed(lo, 3) + " to " +
         fixed(hi, 3) + " times `paper`'s (mean " + fixed(sum / count, 3) + "); " +
         std::to_string(with_ins) + " of the `joint` plans fly some stretch on INS alone.\n";
}

}  // namespace

std::string benchmark_report(const BenchmarkResult& result) {
  std::string md;
  md += "# corridor benchmark: the paper's experiment (section VI)\n\n";
  md +=
      "Every scenario of the suite planned with the four mode sets of the paper (TEST1: INS and "
      "GPS with waypoint tracking; TEST2: + optical flow; TEST3: TEST1 + wall following; TEST4: "
      "all four navigation and both guidance modes) and with both execution models of the "
      "flown-path covariance E (`paper`: the paper's equations 12 and 19; `joint`: the exact "
      "closed loop). Costs are the volume of the uncertainty corridor of the smoothed plan; "
      "shares are of the smoothed path's length. See docs/benchmark.md for how to rerun a row.\n\n";

  const std::vector<Finding> findings = check_findings(result);
  md +=
      "## What the experiment shows\n\n| scenario | claim | verdict | evidence "
      "|\n|---|---|---|---|\n";
  for (const Finding& f : findings) {
    md += "| " + f.scenario + " | " + f.claim + " | " + (f.holds ? "holds" : "**does not hold**") +
          " | " + f.evidence + " |\n";
  }
  bool raw_broken = false, smoothed_broken = false;
  for (const Finding& f : findings) {
    if (f.holds) continue;
    raw_broken = raw_broken || f.kind == ClaimKind::kSearchNested;
    smoothed_broken = smoothed_broken || f.kind == ClaimKind::kSmoothedNested;
  }
  if (raw_broken) {
    md +=
        "\nWhere the search's TEST4 path costs more than its TEST1 path the cause is the paper's "
        "search itself: it keeps one label (cost, P, E) per node and mode pair and closes a "
        "state when it is expanded. With more modes, a label that is cheaper so far but more "
        "uncertain can take a state first, and the more certain label from which the rest of "
        "TEST1's path was cheaper is never kept. Cost-to-come does not order beliefs, so A*'s "
        "optimality argument does not hold here; a search keeping every non-dominated label per "
        "state (docs/model.md section 8, the improvement beyond the paper) would never return a "
        "costlier TEST4 path.\n";
    const bool compared = std::any_of(result.rows.begin(), result.rows.end(),
                                      [](const BenchmarkRow& row) { return bool(row.pareto); });
    if (compared) {
      md +=
          "That search is corridor's `--search pareto`; its plans for the same runs, and whether "
          "they nest, are in \"Single-label against Pareto search\" below and in the Pareto rows "
          "of the table above.\n";
    }
  }
  if (smoothed_broken) {
    md +=
        "\nWhere only the smoothed TEST4 plan costs more, the search's TEST4 path was the "
        "cheaper one but smoothing shortened the TEST1 path more: the Theta*-like pass can "
        "only cut corners between nodes of its own raw path, and a raw path that detours "
        "through a vision-navigated stretch has fewer long straight shortcuts than one that "
        "stays on GPS.\n";
  }
  md += "\n## All runs\n\n" + benchmark_table(result) + "\n";
  md +=
      "Columns: cost of the smoothed plan (m^3), its length and flight time, the share of its "
      "length flown in each navigation and guidance mode, states expanded by A*, and planning "
      "time (search, re-evaluation and smoothing; one thread).\n\n";
  md += pareto_section(result);

  for (const std::string& scenario : scenarios_in_order(result)) {
    const BenchmarkRow* first = nullptr;
    for (const BenchmarkRow& row : result.rows) {
      if (row.scenario == scenario) {
        first = &row;
        break;
      }
    }
    md += "## " + scenario + "\n\n";
    if (first && !first->description.empty()) md += first->description + "\n\n";
    md += "Scenario file: `" + (first ? first->scenario_file : std::string()) + "`.\n\n";
    if (first && first->plan.georeference) md += georeference_line(*first->plan.georeference);
    for (ExecutionModelKind model : models_in(result)) {
      md += "![" + scenario + ", " + model_name(model) + " model](figures/" +
            plan_figure_name(scenario, model) + ")\n\n";
      md += "*" + scenario + ", `" + model_name(model) +
            "` execution model: one panel per mode set; top view above, vertical section through "
            "start and goal below. Lines are coloured by navigation mode and dashed under wall "
            "following; the shaded band is the 2-sigma execution corridor, its thin outline the "
            "augmented (safety) corridor; yellow marks GPS-denied nodes at the flight level.*\n\n";
    }
    md +=
        "![" + scenario + " availability](figures/" + availability_figure_name(scenario) + ")\n\n";
    md += "3D view of the TEST4 `joint` plan with 30 simulated flights: [viewer/";
    md += scenario;
    md += ".html](viewer/";
    md += scenario;
    md += ".html) (`make demo`; docs/viewer.md).\n\n";
    md += "*Where each mode is available at the flight level.*\n\n";
    md += collision_section(result, scenario);
    const std::string comparison = paper_versus_joint(result, scenario);
    if (!comparison.empty()) {
      md += "`paper` versus `joint`:\n\n" + comparison + "\n";
    }
  }
  md += "## Where `paper` and `joint` differ, and why\n\n" + models_summary(result) +
        "\nThe two models differ in how the localization error reaches the flown path. The "
        "paper's equation 12 adds the whole localization covariance P as a white noise at every "
        "sub-step (B~ P B~^T h), whatever time the estimation error takes to decorrelate; `joint` "
        "carries the cross-covariance of flown error and estimation error and is exact for the "
        "linear model. With GPS corrected every 0.5 s the estimation error decorrelates within "
        "about a second, faster than the guidance loop responds (natural frequency 0.32 rad/s), "
        "so the loop passes only part of it: `joint` predicts a narrower corridor than `paper` and "
        "lower costs. In INS-only flight the opposite holds: the estimation error is a random walk "
        "of a random walk, correlated over the whole flight, and the guidance law steers the "
        "vehicle along it; there `paper` is optimistic (about 6.4 m of position sigma after 10 s "
        "from the benchmark's initial covariance, where the closed loop and its Monte Carlo give "
        "about 16.4 m, docs/model.md), so `paper` accepts INS-only stretches that `joint` "
        "refuses. Under wall following neither reads P; `paper` integrates the wall sensors' "
        "error as a white noise of density R (B~ R B~^T h per sub-step) where `joint` takes it "
        "as each 0.1 s sample's own error (h^2 B~ R B~^T, docs/model.md section 5), so `joint`'s "
        "corridor along walls is narrower still.\n";
  return md;
}

}  // namespace corridor
