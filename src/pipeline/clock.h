// The pipeline's one wall clock: milliseconds on the steady clock, for the set-up, search and
// replan times a plan reports (differences only; the epoch means nothing).
#pragma once

#include <chrono>

namespace corridor {

inline double now_ms() {
  return std::chrono::duration<double, std::milli>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

}  // namespace corridor
