// PYBIND11_MODULE(corridor): the module's entry point; each concept binds itself.
#include "bindings.h"

PYBIND11_MODULE(corridor, m) {
  m.doc() =
      "corridor: navigation and guidance strategy planning for a UAV in a city.\n\n"
      "Load or build a Scenario, plan it (corridor.plan or a Session for several runs on the\n"
      "same maps), read the Plan (nodes, modes, P and E as numpy arrays), read and write plan\n"
      "files, simulate a plan (Monte Carlo). See docs/python.md.";
  m.attr("__version__") = CORRIDOR_VERSION;
  corridor::python::bind_errors(m);
  corridor::python::bind_scenario(m);
  corridor::python::bind_plan(m);
  corridor::python::bind_simulation(m);
  corridor::python::bind_exports(m);
}
