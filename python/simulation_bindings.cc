// corridor.simulate and Session.simulate: the Monte Carlo flight of a plan (simulation module,
// corridor-sim/1), with the GIL released; the report's per-node consistency as numbers and
// numpy arrays.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <string>
#include <utility>
#include <vector>

#include "bindings.h"
#include "corridor/simulation/simulation_report.h"

namespace corridor::python {
namespace {

py::tuple interval(const Interval& i) { return py::make_tuple(i.low, i.high); }

// One statistic of every node of a flight, as a numpy vector.
template <class Get>
Eigen::VectorXd per_node(const FlightReport& f, Get get) {
  Eigen::VectorXd values(Eigen::Index(f.nodes.size()));
  for (std::size_t n = 0; n < f.nodes.size(); ++n) values[Eigen::Index(n)] = get(f.nodes[n]);
  return values;
}

struct SimulateArguments {
  std::size_t runs;
  std::uint64_t seed;
  int threads;
  bool baseline;
  std::size_t trajectories;
  bool corner_feedforward;
  bool exact_truth;
  std::string filter;
  double time_limit_s;
  std::uint64_t memory_limit_mib;
};

SimulationReport simulate_with(const SessionPtr& session, const Plan& plan,
                               const SimulateArguments& args) {
  if (plan.scenario != session->scenario().name) {
    throw_input_error("simulate: the plan was planned for scenario '" + plan.scenario +
                      "', but the scenario is '" + session->scenario().name + "'");
  }
  if (args.filter != "nominal" && args.filter != "ekf") {
    throw_input_error("filter: expected nominal or ekf, got '" + args.filter + "'");
  }
  throw_if_error(check_endpoints(session->scenario(), session->map()));
  SimulatePlanOptions options;
  options.simulation.runs = args.runs;
  options.simulation.seed = args.seed;
  options.simulation.threads = checked_threads(args.threads);
  options.simulation.sample_trajectories = args.trajectories;
  options.simulation.corner_feedforward = args.corner_feedforward;
  options.simulation.exact_truth = args.exact_truth;
  options.simulation.filter_linearization =
      args.filter == "ekf" ? FilterLinearization::kEstimate : FilterLinearization::kNominal;
  options.simulation.time_limit_s = checked_time_limit(args.time_limit_s);
  options.simulation.memory_limit_bytes = memory_limit_bytes(args.memory_limit_mib);
  options.simulation.keep_partial = true;
  options.baseline = args.baseline;
  Result<SimulationReport> report = [&] {
    const py::gil_scoped_release release;
    return simulate_plan(*session, plan, options);
  }();
  if (!report) {
    throw CorridorException(make_error(report.error().code, "simulate: " + report.error().message));
  }
  return std::move(report).value();
}

const char* const kSimulateDoc =
    "Monte Carlo flight of the plan's smoothed path (its raw path when it has none) and of the "
    "uncertainty-blind baseline: `runs` runs from `seed` on `threads` threads (the same report "
    "for any count), filter 'nominal' or 'ekf'. Limits (0: none): time_limit_s, "
    "memory_limit_mib (run records); a limit keeps the runs flown (report.stop says why). "
    "Raises InputError for a plan of another scenario or an unusable start or goal, BudgetError "
    "when fewer than 2 runs flew. The GIL is released while flying.";

#define CORRIDOR_SIMULATE_ARGS                                                         \
  py::kw_only(), py::arg("runs") = 1000, py::arg("seed") = 1, py::arg("threads") = 1,  \
                 py::arg("baseline") = true, py::arg("trajectories") = 30,             \
                 py::arg("corner_feedforward") = true, py::arg("exact_truth") = false, \
                 py::arg("filter") = "nominal", py::arg("time_limit_s") = 0.0,         \
                 py::arg("memory_limit_mib") = 0

}  // namespace

void bind_simulation(py::module_& m) {
  py::class_<NodeConsistency>(m, "NodeConsistency",
                              "The prediction at a node and what the runs flew there.")
      .def_property_readonly("position",
                             [](const NodeConsistency& n) { return n.prediction.position; })
      .def_property_readonly("t_s", [](const NodeConsistency& n) { return n.prediction.t_s; })
      .def_property_readonly("P", [](const NodeConsistency& n) { return n.prediction.P; })
      .def_property_readonly("E_joint",
                             [](const NodeConsistency& n) { return n.prediction.E_joint; })
      .def_property_readonly("E_paper",
                             [](const NodeConsistency& n) { return n.prediction.E_paper; })
      .def_readonly("mean_e", &NodeConsistency::mean_e)
      .def_readonly("sample_cov_e", &NodeConsistency::sample_cov_e)
      .def_readonly("mean_xtilde", &NodeConsistency::mean_xtilde)
      .def_readonly("sample_cov_xtilde", &NodeConsistency::sample_cov_xtilde)
      .def_readonly("first_contacts", &NodeConsistency::first_contacts)
      .def_property_readonly("nees_joint",
                             [](const NodeConsistency& n) { return n.joint.nees_mean; })
      .def_property_readonly("nees_paper",
                             [](const NodeConsistency& n) { return n.paper.nees_mean; })
      .def_property_readonly("nees_localization",
                             [](const NodeConsistency& n) { return n.localization.nees_mean; });

  py::class_<FlightReport>(m, "FlightReport", "One flight's Monte Carlo statistics.")
      .def_readonly("name", &FlightReport::name)
      .def_readonly("length", &FlightReport::length_m)
      .def_readonly("duration", &FlightReport::duration_s)
      .def_readonly("ins_only", &FlightReport::ins_only_s, "seconds flown on INS alone")
      .def_readonly("collisions", &FlightReport::collisions)
      .def_readonly("collision_rate", &FlightReport::collision_rate)
      .def_property_readonly("collision_ci",
                             [](const FlightReport& f) { return interval(f.collision_ci); })
      .def_readonly("nodes", &FlightReport::nodes)
      .def_property_readonly(
          "nees_joint",
          [](const FlightReport& f) {
            return per_node(f, [](const NodeConsistency& n) { return n.joint.nees_mean; });
          },
          "mean 6-D NEES of e against E (joint model) per node, numpy vector")
      .def_property_readonly("nees_paper",
                             [](const FlightReport& f) {
                               return per_node(
                                   f, [](const NodeConsistency& n) { return n.paper.nees_mean; });
                             })
      .def_property_readonly(
          "nees_localization",
          [](const FlightReport& f) {
            return per_node(f, [](const NodeConsistency& n) { return n.localization.nees_mean; });
          })
      .def_property_readonly(
          "inside_2sigma_joint",
          [](const FlightReport& f) {
            return per_node(f, [](const NodeConsistency& n) { return n.joint.inside_2sigma; });
          },
          "share of runs inside the 2-sigma position ellipsoid of E (joint) per node")
      .def_readonly("trajectories", &FlightReport::trajectories,
                    "true positions of the sampled runs");

  py::class_<SimulationReport>(
      m, "SimulationReport", "The Monte Carlo report (corridor-sim/1) of a plan and its baseline.")
      .def_readonly("scenario", &SimulationReport::scenario)
      .def_readonly("runs", &SimulationReport::runs)
      .def_readonly("requested_runs", &SimulationReport::requested_runs)
      .def_readonly("seed", &SimulationReport::seed)
      .def_property_readonly(
          "stop", [](const SimulationReport& r) { return std::string(to_string(r.stop)); })
      .def_readonly("stop_message", &SimulationReport::stop_message)
      .def_readonly("plan", &SimulationReport::plan)
      .def_readonly("baseline", &SimulationReport::baseline)
      .def_readonly("baseline_problem", &SimulationReport::baseline_problem)
      .def_property_readonly(
          "expected_nees",
          [](const SimulationReport& r) { return interval(r.expectations.nees_mean); },
          "where the mean 6-D NEES falls for a consistent model")
      .def_property_readonly("expected_inside_2sigma",
                             [](const SimulationReport& r) { return r.expectations.inside_2sigma; })
      .def("to_json", &simulation_report_to_json, "The report's corridor-sim/1 JSON text.")
      .def(
          "to_markdown",
          [](const SimulationReport& r) { return simulation_report_to_markdown(r, ""); },
          "The report as Markdown (no figure).");

  py::class_<PlanningSession, SessionPtr> session =
      py::reinterpret_borrow<py::class_<PlanningSession, SessionPtr>>(m.attr("Session"));
  session.def(
      "simulate",
      [](const SessionPtr& s, const Plan& plan, std::size_t runs, std::uint64_t seed, int threads,
         bool baseline, std::size_t trajectories, bool corner_feedforward, bool exact_truth,
         const std::string& filter, double time_limit_s, std::uint64_t memory_limit_mib) {
        return simulate_with(s, plan,
                             {runs, seed, threads, baseline, trajectories, corner_feedforward,
                              exact_truth, filter, time_limit_s, memory_limit_mib});
      },
      py::arg("plan"), CORRIDOR_SIMULATE_ARGS, kSimulateDoc);
  m.def(
      "simulate",
      [](Scenario scenario, const Plan& plan, std::size_t runs, std::uint64_t seed, int threads,
         bool baseline, std::size_t trajectories, bool corner_feedforward, bool exact_truth,
         const std::string& filter, double time_limit_s, std::uint64_t memory_limit_mib) {
        const SessionPtr s = make_session(std::move(scenario), checked_threads(threads));
        return simulate_with(s, plan,
                             {runs, seed, threads, baseline, trajectories, corner_feedforward,
                              exact_truth, filter, time_limit_s, memory_limit_mib});
      },
      py::arg("scenario"), py::arg("plan"), CORRIDOR_SIMULATE_ARGS, kSimulateDoc);
}

}  // namespace corridor::python
