// SessionOptions for tests that set only the threads and the stop condition (the injection
// points left at their defaults): one call instead of four assignments.
#pragma once

#include "corridor/core/stop.h"
#include "corridor/pipeline/planning_session.h"

namespace corridor::testing {

inline SessionOptions session_options(int threads, const StopCondition* stop = nullptr) {
  SessionOptions options;
  options.threads = threads;
  options.stop = stop;
  return options;
}

}  // namespace corridor::testing
