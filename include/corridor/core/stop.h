// When a run must stop: Ctrl-C, a wall-clock deadline and a memory ceiling, shared by every long
// stage of one run (reading and voxelizing a city map, labelling the lattice, the availability
// maps, the distance field, the cost-to-go table, the search), so that one `--time-limit`, one
// Ctrl-C and one `--memory-limit` bound the whole run, set-up included (issue 12,
// docs/reliability.md "Limits that hold").
//
// A stage polls `should_stop(stage)` at a bounded interval (each stage says its interval in a
// comment; none is longer than a few milliseconds of work on the largest map the readers accept)
// and, when it returns true, ends at once with a result that is conservative but incomplete:
// the caller must check `stopped()` before using it. The first cause is latched together with
// the stage that saw it, so the message names both, and every later poll, on any thread,
// returns true at once: the other threads of a parallel stage stop within their own interval.
//
// A default-constructed condition never stops. Thread safety: every member may be called from
// several threads at once.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <mutex>
#include <string>
#include <string_view>

namespace corridor {

enum class StopCause : std::uint8_t { kNone, kInterrupted, kTimeLimit, kMemoryLimit };

class StopCondition {
 public:
  using Clock = std::chrono::steady_clock;

  StopCondition() = default;
  // `cancel`: set to true to stop (the SIGINT handler's flag); may be null. `time_limit_s`:
  // seconds from `start` (0: none). `memory_limit_bytes`: what the process's resident memory
  // has grown by since construction (the program itself is not the run's), read from
  // /proc/self/statm at most every 20 ms (0: none; never stops where it cannot be read).
  StopCondition(const std::atomic<bool>* cancel, double time_limit_s,
                std::uint64_t memory_limit_bytes = 0, Clock::time_point start = Clock::now());
  StopCondition(const StopCondition&) = delete;
  StopCondition& operator=(const StopCondition&) = delete;

  // True when the run must stop; the first time, records why and in which `stage` ("distance
  // field"). Costs one relaxed atomic load when nothing is limited, a clock read otherwise.
  bool should_stop(std::string_view stage) const;

  bool stopped() const { return cause_.load(std::memory_order_acquire) != StopCause::kNone; }
  StopCause cause() const { return cause_.load(std::memory_order_acquire); }
  // The stage that saw the cause first; empty while not stopped.
  std::string stage() const;
  // "time limit of 0.5 s reached during the distance field, 0.51 s after the start" (empty while
  // not stopped).
  std::string message() const;

  double time_limit_s() const { return time_limit_s_; }
  std::uint64_t memory_limit_bytes() const { return memory_limit_bytes_; }
  // Seconds since `start`.
  double elapsed_s() const;
  // What is left of the time limit (may be <= 0); +infinity without one.
  double remaining_s() const;

 private:
  void latch(StopCause cause, std::string_view stage, std::uint64_t resident_bytes) const;

  const std::atomic<bool>* cancel_ = nullptr;
  double time_limit_s_ = 0.0;
  std::uint64_t memory_limit_bytes_ = 0;
  std::uint64_t resident_at_start_ = 0;
  Clock::time_point start_ = Clock::now();
  Clock::time_point deadline_ = Clock::time_point::max();

  mutable std::atomic<StopCause> cause_{StopCause::kNone};
  mutable std::atomic<std::int64_t> next_memory_check_ns_{0};  // since start_
  mutable std::mutex mutex_;                                   // guards the three below
  mutable std::string stage_;
  mutable double stopped_after_s_ = 0.0;
  mutable std::uint64_t resident_bytes_ = 0;
};

// `stop != nullptr && stop->should_stop(stage)`: for stages whose condition is optional.
inline bool stop_requested(const StopCondition* stop, std::string_view stage) {
  return stop != nullptr && stop->should_stop(stage);
}

// Resident memory of this process in bytes, from /proc/self/statm (0 where it cannot be read).
// Under AddressSanitizer, whose shadow memory and quarantine make up most of the resident set,
// it is the heap the program holds instead (src/core/stop.cc says why).
std::uint64_t resident_memory_bytes();

}  // namespace corridor
