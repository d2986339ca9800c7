// corridor.Session, corridor.plan and corridor.Plan: planning with the GIL released, the plan's
// paths and nodes (P and E as numpy 6 x 6 arrays), plan files (corridor-plan/1).
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <array>
#include <optional>
#include <string>

#include "bindings.h"
#include "corridor/core/wall.h"
#include "corridor/io/plan_io.h"

namespace corridor::python {
namespace {

std::optional<std::string> name_of(const std::optional<NavigationMode>& mode) {
  if (!mode) return std::nullopt;
  return std::string(to_string(*mode));
}
std::optional<std::string> name_of(const std::optional<GuidanceMode>& mode) {
  if (!mode) return std::nullopt;
  return std::string(to_string(*mode));
}

py::object wall_of(const PlanNode& node) {
  const std::optional<Wall> followed = followed_wall(node.guidance_reference);
  if (!followed) return py::none();
  py::dict wall;
  wall["normal"] = followed->normal;
  wall["distance"] = followed->distance;
  wall["face_centre"] = followed->face_centre;
  return wall;
}

// The path a plan is flown on: the smoothed one, or the raw one when there is none (a partial
// plan of a budget stop has only a raw path).
const PlanPath& flown_path(const Plan& plan) {
  return plan.smoothed.empty() ? plan.raw : plan.smoothed;
}

struct PlanArguments {
  std::string modes;
  std::optional<std::string> execution_model;
  std::uint64_t max_expansions;
  double time_limit_s;
  std::uint64_t memory_limit_mib;
  bool smooth;
};

PlannerOptions planner_options(const Scenario& scenario, const PlanArguments& args) {
  Result<ModeSet> modes = parse_mode_set(args.modes);
  if (!modes) throw_input_error("modes: " + modes.error().message);
  PlannerOptions options;
  options.modes = *modes;
  options.execution_model = scenario.guidance.execution_model;
  if (args.execution_model) {
    const auto kind = parse_execution_model(*args.execution_model);
    if (!kind) {
      throw_input_error("execution_model: expected paper or joint, got '" + *args.execution_model +
                        "'");
    }
    options.execution_model = *kind;
  }
  options.max_expansions = args.max_expansions;
  options.time_limit_s = checked_time_limit(args.time_limit_s);
  options.memory_limit_bytes = memory_limit_bytes(args.memory_limit_mib);
  options.smooth = args.smooth;
  return options;
}

Plan plan_with(const SessionPtr& session, const PlanArguments& args) {
  const PlannerOptions options = planner_options(session->scenario(), args);
  const py::gil_scoped_release release;
  return session->plan(options);
}

const char* const kPlanDoc =
    "Plans with a mode set ('TEST1'..'TEST4' or 'nav=ins,gps;guid=waypoint') and an execution "
    "model ('joint' or 'paper'; default: the scenario's). Limits (0: none): max_expansions, "
    "time_limit_s (wall clock of the search), memory_limit_mib (the search's labels and open "
    "list). Returns a Plan whose status is 'found', 'no_path' or 'budget_exceeded' (with the "
    "reason in message), as `corridor plan` does; raises InputError for bad options. The GIL is "
    "released while planning.";

}  // namespace

void bind_plan(py::module_& m) {
  py::class_<PlanNode>(m, "PlanNode", "A node of a plan's path and the uncertainty there.")
      .def_property_readonly("index",
                             [](const PlanNode& n) {
                               return std::array<int, 3>{n.index.i, n.index.j, n.index.k};
                             })
      .def_readonly("position", &PlanNode::position, "m, map frame")
      .def_readonly("t_s", &PlanNode::t_s, "nominal time of arrival, s")
      .def_property_readonly(
          "navigation", [](const PlanNode& n) { return name_of(n.navigation); },
          "navigation mode of the edge into this node; None at the start")
      .def_property_readonly(
          "guidance", [](const PlanNode& n) { return name_of(n.guidance); },
          "guidance mode of the edge into this node; None at the start")
      .def_readonly("P", &PlanNode::P, "localization covariance, 6 x 6, state [X, V]")
      .def_readonly("E", &PlanNode::E, "flown-path error covariance, 6 x 6, state [X, V]")
      .def_property_readonly("wall", &wall_of,
                             "the followed wall (normal, distance, face_centre) or None")
      .def_readonly("lat_lon", &PlanNode::lat_lon, "WGS84 degrees when georeferenced, or None")
      .def("__repr__", [](const PlanNode& n) {
        return "<corridor.PlanNode (" + std::to_string(n.index.i) + ", " +
               std::to_string(n.index.j) + ", " + std::to_string(n.index.k) + ") " +
               name_of(n.navigation).value_or("start") + "/" +
               name_of(n.guidance).value_or("start") + ">";
      });

  py::class_<PlanPath>(m, "PlanPath", "A path of a plan: its cost, length and nodes.")
      .def_readonly("cost", &PlanPath::cost_m3, "uncertainty tube volume, m^3")
      .def_readonly("length", &PlanPath::length_m, "m")
      .def_property_readonly("flight_time", &PlanPath::flight_time_s, "s")
      .def_readonly("nodes", &PlanPath::nodes)
      .def("__len__", [](const PlanPath& p) { return p.nodes.size(); });

  py::class_<Plan>(m, "Plan",
                   "A plan (docs/formats.md, corridor-plan/1). cost, length, flight_time and "
                   "nodes are those of the smoothed path (the raw path when it has none).")
      .def_readonly("scenario", &Plan::scenario)
      .def_readonly("modes", &Plan::modes)
      .def_property_readonly(
          "execution_model",
          [](const Plan& p) { return std::string(to_string(p.execution_model)); })
      .def_property_readonly(
          "reason", [](const Plan& p) { return std::string(to_string(p.reason)); },
          "Why the search ended: 'reached_goal', 'search_exhausted', 'time_limit', "
          "'memory_limit', ... ('unknown' for a plan read from a file).")
      .def_property_readonly("status",
                             [](const Plan& p) { return std::string(to_string(p.status)); })
      .def_property_readonly("found", [](const Plan& p) { return p.status == PlanStatus::kFound; })
      .def_readonly("message", &Plan::message)
      .def_readonly("raw", &Plan::raw)
      .def_readonly("smoothed", &Plan::smoothed)
      .def_property_readonly("cost", [](const Plan& p) { return flown_path(p).cost_m3; })
      .def_property_readonly("length", [](const Plan& p) { return flown_path(p).length_m; })
      .def_property_readonly("flight_time",
                             [](const Plan& p) { return flown_path(p).flight_time_s(); })
      .def_property_readonly("nodes", [](const Plan& p) { return flown_path(p).nodes; })
      .def_property_readonly("stats",
                             [](const Plan& p) {
                               py::dict stats;
                               stats["expanded"] = p.stats.expanded;
                               stats["generated"] = p.stats.generated;
                               stats["edges_evaluated"] = p.stats.edges_evaluated;
                               stats["time_ms"] = p.stats.time_ms;
                               stats["peak_bytes"] = p.stats.peak_bytes;
                               return stats;
                             })
      .def(
          "to_json",
          [](const Plan& p, bool record_time) {
            return plan_to_json(p, {.record_time = record_time});
          },
          py::kw_only(), py::arg("record_time") = false,
          "The plan file's text (byte-identical to `corridor plan -o`).")
      .def("__repr__", [](const Plan& p) {
        return "<corridor.Plan " + p.scenario + " " + p.modes + " " +
               std::string(to_string(p.execution_model)) + ": " + std::string(to_string(p.status)) +
               ", cost " + std::to_string(flown_path(p).cost_m3) + " m^3>";
      });

  py::class_<PlanningSession, SessionPtr> session(
      m, "Session",
      "A scenario with its maps (labels, availability, distance field, cost-to-go), built "
      "once for several plans and simulations. The GIL is released while it is built.");
  session
      .def(py::init([](Scenario scenario, int threads) {
             return make_session(std::move(scenario), checked_threads(threads));
           }),
           py::arg("scenario"), py::kw_only(), py::arg("threads") = 1)
      .def_property_readonly("scenario", &PlanningSession::scenario)
      .def_property_readonly("setup_ms", &PlanningSession::setup_ms)
      .def(
          "check_endpoints",
          [](const PlanningSession& s) { throw_if_error(check_endpoints(s.scenario(), s.map())); },
          "Raises InputError when the start or goal is outside the lattice or occupied.")
      .def(
          "plan",
          [](const SessionPtr& s, const std::string& modes,
             const std::optional<std::string>& execution_model, std::uint64_t max_expansions,
             double time_limit_s, std::uint64_t memory_limit_mib, bool smooth) {
            return plan_with(s, {modes, execution_model, max_expansions, time_limit_s,
                                 memory_limit_mib, smooth});
          },
          py::kw_only(), py::arg("modes") = "TEST4", py::arg("execution_model") = py::none(),
          py::arg("max_expansions") = 0, py::arg("time_limit_s") = 0.0,
          py::arg("memory_limit_mib") = 0, py::arg("smooth") = true, kPlanDoc);
  m.def(
      "plan",
      [](Scenario scenario, const std::string& modes,
         const std::optional<std::string>& execution_model, std::uint64_t max_expansions,
         double time_limit_s, std::uint64_t memory_limit_mib, bool smooth, int threads) {
        const SessionPtr s = make_session(std::move(scenario), checked_threads(threads));
        return plan_with(
            s, {modes, execution_model, max_expansions, time_limit_s, memory_limit_mib, smooth});
      },
      py::arg("scenario"), py::kw_only(), py::arg("modes") = "TEST4",
      py::arg("execution_model") = py::none(), py::arg("max_expansions") = 0,
      py::arg("time_limit_s") = 0.0, py::arg("memory_limit_mib") = 0, py::arg("smooth") = true,
      py::arg("threads") = 1, kPlanDoc);

  m.def(
      "read_plan", [](const std::string& path) { return value_or_throw(read_plan(path)); },
      py::arg("path"), "Reads and checks a plan file (corridor-plan/1).");
  m.def(
      "parse_plan",
      [](const std::string& text, const std::string& source) {
        return value_or_throw(parse_plan(text, source));
      },
      py::arg("text"), py::arg("source") = "<string>");
  m.def(
      "write_plan",
      [](const Plan& plan, const std::string& path, bool record_time) {
        throw_if_error(write_plan(plan, path, {.record_time = record_time}));
      },
      py::arg("plan"), py::arg("path"), py::kw_only(), py::arg("record_time") = false,
      "Writes the plan file (the bytes `corridor plan -o` writes).");
}

}  // namespace corridor::python
