// Private to the search module: the budget every search loop polls between expansions
// (expansions, Ctrl-C, wall-clock time, memory; PlannerOptions), in one place for the
// single-label search of planner.cc and the label searches of label_search.cc.
#pragma once

#include <chrono>
#include <cstdint>
#include <optional>

#include "corridor/search/planner.h"

namespace corridor::internal {

// Why the search must stop before its next expansion, if it must. The expansion limit is
// exact; the other limits are polled every 64 expansions (a clock read and the bytes in use,
// `bytes()`, cost more than an expansion's bookkeeping).
template <class BytesInUse>
std::optional<PlanReason> search_budget_exceeded(const PlannerOptions& options,
                                                 std::uint64_t expansions,
                                                 std::chrono::steady_clock::time_point t0,
                                                 const BytesInUse& bytes) {
  if (options.max_expansions > 0 && expansions >= options.max_expansions) {
    return PlanReason::kExpansionLimit;
  }
  if ((expansions & 63) != 0) return std::nullopt;
  if (options.cancel != nullptr && options.cancel->load(std::memory_order_relaxed)) {
    return PlanReason::kInterrupted;
  }
  if (options.time_limit_s > 0.0) {
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (elapsed > options.time_limit_s) return PlanReason::kTimeLimit;
  }
  if (options.memory_limit_bytes > 0 && bytes() > options.memory_limit_bytes) {
    return PlanReason::kMemoryLimit;
  }
  return std::nullopt;
}

}  // namespace corridor::internal
