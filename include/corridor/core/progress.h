// Progress of a long computation (a search, a benchmark, a Monte Carlo), reported by the library
// through a callback so that a caller can show it; the library itself never prints.
//
// Callbacks are called rarely (the search every 4096 expansions; runs at most every
// ProgressReporter::interval, and once when the last one finishes), never change a result, and
// are never called from two threads at once (ProgressReporter serializes them). A callback must
// be quick and must not throw.
#pragma once

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <functional>
#include <mutex>
#include <string>
#include <utility>

namespace corridor {

struct Progress {
  std::string stage;             // "search", "bench", a flight's name: what is being counted
  std::uint64_t done = 0;        // units finished (runs); search: 0
  std::uint64_t total = 0;       // units in all; 0 when unknown (a search)
  std::uint64_t expansions = 0;  // A* states expanded so far (search, bench)
  double elapsed_s = 0.0;        // wall clock since the computation started

  // Seconds left by the rate so far, when it can be estimated (done > 0, total known).
  double estimated_remaining_s() const {
    if (done == 0 || total == 0 || done >= total) return done >= total && total > 0 ? 0.0 : -1.0;
    return elapsed_s * double(total - done) / double(done);
  }
};

using ProgressCallback = std::function<void(const Progress&)>;

// Forwards progress from any number of threads to one callback: at most once per `interval`
// (and always for the final count, done == total), one call at a time, with counts that never
// decrease. Elapsed time is counted
// from construction. A reporter without a callback does nothing and costs a branch.
class ProgressReporter {
 public:
  explicit ProgressReporter(ProgressCallback callback,
                            std::chrono::milliseconds interval = std::chrono::milliseconds(100))
      : callback_(std::move(callback)),
        interval_(interval),
        start_(std::chrono::steady_clock::now()),
        last_(start_ - interval) {}

  bool active() const { return static_cast<bool>(callback_); }

  // `progress.elapsed_s` is filled in here.
  void report(Progress progress) {
    if (!callback_) return;
    const bool final = progress.total > 0 && progress.done >= progress.total;
    std::unique_lock lock(mutex_, std::defer_lock);
    if (final) {
      lock.lock();
    } else if (!lock.try_lock()) {
      return;  // another thread is reporting
    }
    const auto now = std::chrono::steady_clock::now();
    if (!final && now - last_ < interval_) return;  // reported just now
    last_ = now;
    // Counts are read before the lock: a thread may bring an older one. Never go back.
    progress.done = done_ = std::max(done_, progress.done);
    progress.expansions = expansions_ = std::max(expansions_, progress.expansions);
    progress.elapsed_s = std::chrono::duration<double>(now - start_).count();
    callback_(progress);
  }

 private:
  ProgressCallback callback_;
  std::chrono::steady_clock::duration interval_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_;
  std::uint64_t done_ = 0;
  std::uint64_t expansions_ = 0;
  std::mutex mutex_;
};

}  // namespace corridor
