// The hook for exports: corridor.exports holds the writers of the files other programs read
// (docs/formats.md). An export format added to the library (the `mission` module behind
// `corridor export`) is bound here, one m.def per format, with the same messages as its command.
#include "bindings.h"
#include "corridor/io/plan_io.h"
#include "corridor/simulation/simulation_report.h"

namespace corridor::python {

void bind_exports(py::module_& m) {
  py::module_ exports = m.def_submodule(
      "exports", "Writers of the files other programs read (docs/formats.md), by format.");
  exports.attr("PLAN_FORMAT") = kPlanFormat;
  exports.attr("SIMULATION_FORMAT") = kSimulationReportFormat;
  exports.def(
      "plan_json",
      [](const Plan& plan, bool record_time) {
        return plan_to_json(plan, {.record_time = record_time});
      },
      py::arg("plan"), py::kw_only(), py::arg("record_time") = false,
      "corridor-plan/1 text of the plan.");
  exports.def("simulation_json", &simulation_report_to_json, py::arg("report"),
              "corridor-sim/1 text of a simulation report.");
}

}  // namespace corridor::python
