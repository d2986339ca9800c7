// The Python module `corridor` (pybind11): shared pieces of its binding files.
//
// The module is a thin edge over the library, like the command line: it converts arguments,
// releases the GIL around the long calls (session set-up, planning, simulation) and turns an
// `Error` into a Python exception carrying the library's message unchanged (the CLI's message):
//   corridor.Error                 base of every corridor exception
//   corridor.InputError            (Error, ValueError)   ErrorCode::kInvalidInput, kNotPosable
//   corridor.FileError             (Error, OSError)      ErrorCode::kIo
//   corridor.NoPathError           (Error)               ErrorCode::kNoPath
//   corridor.BudgetError           (Error)               ErrorCode::kBudgetExceeded
//   corridor.InternalError         (Error, RuntimeError) ErrorCode::kInternal
#pragma once

#include <pybind11/pybind11.h>

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>

#include "corridor/core/result.h"
#include "corridor/pipeline/planning_session.h"

namespace corridor::python {

namespace py = pybind11;

// Thrown by the bindings, translated into the corridor.* exception of its code.
class CorridorException : public std::runtime_error {
 public:
  explicit CorridorException(Error error)
      : std::runtime_error(error.message), error_(std::move(error)) {}
  const Error& error() const { return error_; }

 private:
  Error error_;
};

template <class T>
T value_or_throw(Result<T> result) {
  if (!result) throw CorridorException(result.error());
  return std::move(result).value();
}
inline void throw_if_error(const Status& status) {
  if (!status) throw CorridorException(status.error());
}
[[noreturn]] inline void throw_input_error(std::string message) {
  throw CorridorException(make_error(ErrorCode::kInvalidInput, std::move(message)));
}

// Checks of the options shared by planning and simulation, with the CLI's wording.
inline int checked_threads(int threads) {
  if (threads < 1) {
    throw_input_error("threads: expected an integer >= 1, got " + std::to_string(threads));
  }
  return threads;
}
inline double checked_time_limit(double seconds) {
  if (!(seconds >= 0.0)) {  // NaN too
    throw_input_error("time_limit_s: expected a number >= 0 (0: no limit), got " +
                      std::to_string(seconds));
  }
  return seconds;
}
inline std::uint64_t memory_limit_bytes(std::uint64_t mib) {
  if (mib > (std::uint64_t{1} << 40)) {
    throw_input_error("memory_limit_mib: expected at most 2^40 (0: no limit), got " +
                      std::to_string(mib));
  }
  return mib << 20;
}

// The scenario with the maps derived from it (PlanningSession), shared by the Python objects
// that refer to it.
using SessionPtr = std::shared_ptr<PlanningSession>;
// Builds the session with the GIL released (the maps take most of a small plan's time).
SessionPtr make_session(Scenario scenario, int threads);

void bind_errors(py::module_& m);
void bind_scenario(py::module_& m);
void bind_plan(py::module_& m);
void bind_simulation(py::module_& m);
// The hook for exports: corridor.exports, the files other programs read (docs/formats.md). Whoever
// adds an export format (the `mission` module's `corridor export`) binds it in export_bindings.cc.
void bind_exports(py::module_& m);

}  // namespace corridor::python
