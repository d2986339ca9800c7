// corridor.Error and its subclasses; corridor.Scenario: loaded from a file, parsed from text or
// built from Python values, always through the scenario reader, so that a scenario built in
// Python is validated as a file is and refused with the same messages.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <array>
#include <string>

#include "bindings.h"
#include "corridor/io/scenario.h"
#include "corridor/problem/scenario.h"

namespace corridor::python {
namespace {

struct ExceptionClasses {
  PyObject* base = nullptr;
  PyObject* input = nullptr;
  PyObject* file = nullptr;
  PyObject* no_path = nullptr;
  PyObject* budget = nullptr;
  PyObject* internal = nullptr;
};

ExceptionClasses& exception_classes() {
  static ExceptionClasses classes;  // set once at import, alive as long as the module
  return classes;
}

PyObject* new_exception(py::module_& m, const char* name, PyObject* base, PyObject* builtin,
                        const char* doc) {
  const py::tuple bases = builtin == nullptr
                              ? py::make_tuple(py::handle(base))
                              : py::make_tuple(py::handle(base), py::handle(builtin));
  const std::string qualified = std::string("corridor.") + name;
  PyObject* type = PyErr_NewExceptionWithDoc(qualified.c_str(), doc, bases.ptr(), nullptr);
  if (type == nullptr) throw py::error_already_set();
  m.attr(name) = py::handle(type);
  return type;
}

PyObject* exception_for(ErrorCode code) {
  const ExceptionClasses& c = exception_classes();
  switch (code) {
    case ErrorCode::kInvalidInput:
    case ErrorCode::kNotPosable:
      return c.input;
    case ErrorCode::kIo:
      return c.file;
    case ErrorCode::kNoPath:
      return c.no_path;
    case ErrorCode::kBudgetExceeded:
      return c.budget;
    case ErrorCode::kInternal:
      return c.internal;
  }
  return c.internal;
}

// Python values to the scenario's YAML: JSON text (YAML's flow syntax), written by Python's json
// module; numpy arrays and scalars become lists and numbers first.
std::string to_scenario_text(const py::dict& fields) {
  const py::module_ json = py::module_::import("json");
  const py::cpp_function plain([](const py::object& value) -> py::object {
    if (py::hasattr(value, "tolist")) return value.attr("tolist")();
    throw py::type_error("corridor.Scenario: a value of type " +
                         std::string(py::str(value.get_type().attr("__name__"))) +
                         " is not a number, text, list or dict");
  });
  return py::str(json.attr("dumps")(fields, py::arg("indent") = 1, py::arg("default") = plain,
                                    py::arg("allow_nan") = true));
}

Scenario scenario_from_fields(const py::dict& fields, const std::string& source,
                              std::size_t max_nodes) {
  return value_or_throw(parse_scenario(to_scenario_text(fields), source, {max_nodes}));
}

py::list boxes_of(const Scenario& s) {
  py::list boxes;
  for (const BoxObstacle& b : s.boxes) {
    py::dict box;
    box["min"] = b.min;
    box["max"] = b.max;
    box["label"] = std::string(to_string(b.label));
    boxes.append(box);
  }
  return boxes;
}

}  // namespace

void bind_errors(py::module_& m) {
  ExceptionClasses& c = exception_classes();
  c.base = new_exception(m, "Error", PyExc_Exception, nullptr,
                         "Base of every corridor exception; the message is the library's.");
  c.input = new_exception(m, "InputError", c.base, PyExc_ValueError,
                          "A file, value or option that does not meet its contract.");
  c.file = new_exception(m, "FileError", c.base, PyExc_OSError,
                         "A file that cannot be opened, read or written.");
  c.no_path = new_exception(m, "NoPathError", c.base, nullptr,
                            "The search space is exhausted without reaching the goal.");
  c.budget = new_exception(m, "BudgetError", c.base, nullptr,
                           "A time, expansion or memory budget ran out.");
  c.internal = new_exception(m, "InternalError", c.base, PyExc_RuntimeError,
                             "A broken invariant: a bug, please report it.");
  py::register_exception_translator([](std::exception_ptr thrown) {
    try {
      if (thrown) std::rethrow_exception(thrown);
    } catch (const CorridorException& e) {
      PyErr_SetString(exception_for(e.error().code), e.error().message.c_str());
    }
  });
}

SessionPtr make_session(Scenario scenario, int threads) {
  // What the reader refuses is refused here too, whatever built the scenario (issue 15).
  throw_if_error(validate(scenario));
  const py::gil_scoped_release release;
  SessionOptions options;
  options.threads = threads;
  return std::make_shared<PlanningSession>(std::move(scenario), options);
}

void bind_scenario(py::module_& m) {
  m.def("default_max_nodes", &default_max_nodes,
        "The largest lattice accepted by default: what half this machine's memory holds.");

  py::class_<Scenario>(m, "Scenario",
                       "A planning problem: map, vehicle and every parameter (docs/formats.md). "
                       "Immutable; build one with load_scenario, parse_scenario or "
                       "Scenario(name=..., map=..., ...).")
      .def(py::init([](const py::kwargs& fields) {
             const std::size_t max_nodes = fields.contains("max_nodes")
                                               ? fields["max_nodes"].cast<std::size_t>()
                                               : default_max_nodes();
             py::dict keys;
             for (const auto& [key, value] : fields) {
               if (key.cast<std::string>() != "max_nodes") keys[key] = value;
             }
             return scenario_from_fields(keys, "<Scenario(...)>", max_nodes);
           }),
           "Scenario(name=..., map={'origin': [x, y, z], 'resolution': [...], 'size': [...]}, "
           "start=[...], goal=[...], obstacles=[{'box': {'min': [...], 'max': [...]}, 'label': "
           "'building'}], landmarks=[...], terrain=..., vehicle=..., noise=..., ...): the keys "
           "of a scenario file, checked as a file is (InputError naming the key). max_nodes "
           "bounds the lattice.")
      .def_static(
          "from_dict",
          [](const py::dict& fields, const std::string& source, std::size_t max_nodes) {
            return scenario_from_fields(fields, source, max_nodes);
          },
          py::arg("fields"), py::arg("source") = "<dict>",
          py::arg("max_nodes") = default_max_nodes(),
          "A scenario from a dict holding the keys of a scenario file.")
      .def_readonly("name", &Scenario::name)
      .def_readonly("description", &Scenario::description)
      .def_readonly("source", &Scenario::source)
      .def_property_readonly("origin", [](const Scenario& s) { return s.lattice.origin; })
      .def_property_readonly("resolution", [](const Scenario& s) { return s.lattice.resolution; })
      .def_property_readonly("size",
                             [](const Scenario& s) {
                               const NodeIndex& n = s.lattice.size;
                               return std::array<int, 3>{n.i, n.j, n.k};
                             })
      .def_property_readonly("node_count", [](const Scenario& s) { return s.lattice.node_count(); })
      .def_readonly("terrain_elevation", &Scenario::terrain_elevation)
      .def_property_readonly("boxes", &boxes_of)
      .def_property_readonly("landmarks", [](const Scenario& s) { return s.landmarks; })
      .def_readonly("start", &Scenario::start)
      .def_readonly("goal", &Scenario::goal)
      .def_property_readonly("modes", [](const Scenario& s) { return s.modes.name; })
      .def_property_readonly(
          "execution_model",
          [](const Scenario& s) { return std::string(to_string(s.guidance.execution_model)); })
      .def_property_readonly("speed", [](const Scenario& s) { return s.vehicle.speed; })
      .def_property_readonly("safety_distance",
                             [](const Scenario& s) { return s.vehicle.safety_distance; })
      .def("__repr__", [](const Scenario& s) {
        const NodeIndex& n = s.lattice.size;
        return "<corridor.Scenario '" + s.name + "': " + std::to_string(n.i) + " x " +
               std::to_string(n.j) + " x " + std::to_string(n.k) + " nodes, " +
               std::to_string(s.boxes.size()) + " boxes>";
      });

  m.def(
      "load_scenario",
      [](const std::string& path, std::size_t max_nodes) {
        return value_or_throw(load_scenario(path, {max_nodes}));
      },
      py::arg("path"), py::arg("max_nodes") = default_max_nodes(),
      "Reads and validates a scenario file (YAML, docs/formats.md). InputError for a bad file, "
      "FileError for one that cannot be read; the message is the CLI's.");
  m.def(
      "parse_scenario",
      [](const std::string& text, const std::string& source, std::size_t max_nodes) {
        return value_or_throw(parse_scenario(text, source, {max_nodes}));
      },
      py::arg("text"), py::arg("source") = "<string>", py::arg("max_nodes") = default_max_nodes(),
      "A scenario from YAML text; `source` names it in messages.");
}

}  // namespace corridor::python
