#include "corridor/core/stop.h"

#include <fcntl.h>
#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdio>
#include <limits>

// AddressSanitizer's resident set is mostly its own: shadow memory (an eighth of the heap and
// stack), redzones around every block and a quarantine of freed blocks (256 MB by default) that
// grows with every free. A ceiling on that would stop the sanitized runs of the tests long
// before the program's own memory reaches it, so under ASan the figure is the heap the program
// holds (what the allocator handed out and was not given back).
#if defined(__SANITIZE_ADDRESS__)
#define CORRIDOR_MEMORY_IS_HEAP_BYTES 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define CORRIDOR_MEMORY_IS_HEAP_BYTES 1
#endif
#endif
#if defined(CORRIDOR_MEMORY_IS_HEAP_BYTES)
// Declared here: clang ships <sanitizer/allocator_interface.h>, gcc 12 does not, and both
// runtimes export the function.
extern "C" std::size_t __sanitizer_get_current_allocated_bytes();
#endif

namespace corridor {
namespace {

// The resident set is read at most this often: a read of /proc costs a few microseconds, and
// memory grows by at most a few MB in 20 ms of any stage.
constexpr std::int64_t kMemoryCheckIntervalNs = 20'000'000;

std::string seconds_text(double s) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3f", s);
  return text;
}

std::string mib_text(std::uint64_t bytes) { return std::to_string(bytes >> 20); }

}  // namespace

std::uint64_t resident_memory_bytes() {
#if defined(CORRIDOR_MEMORY_IS_HEAP_BYTES)
  return std::uint64_t(__sanitizer_get_current_allocated_bytes());
#else
  const int fd = ::open("/proc/self/statm", O_RDONLY | O_CLOEXEC);
  if (fd < 0) return 0;
  char text[128];
  const ssize_t n = ::read(fd, text, sizeof text - 1);
  ::close(fd);
  if (n <= 0) return 0;
  text[n] = '\0';
  unsigned long long size_pages = 0;
  unsigned long long resident_pages = 0;
  if (std::sscanf(text, "%llu %llu", &size_pages, &resident_pages) != 2) return 0;
  const long page = ::sysconf(_SC_PAGESIZE);
  return page > 0 ? std::uint64_t(resident_pages) * std::uint64_t(page) : 0;
#endif
}

StopCondition::StopCondition(const std::atomic<bool>* cancel, double time_limit_s,
                             std::uint64_t memory_limit_bytes, Clock::time_point start)
    : cancel_(cancel),
      time_limit_s_(std::isfinite(time_limit_s) && time_limit_s > 0.0 ? time_limit_s : 0.0),
      memory_limit_bytes_(memory_limit_bytes),
      resident_at_start_(memory_limit_bytes > 0 ? resident_memory_bytes() : 0),
      start_(start) {
  if (time_limit_s_ > 0.0) {
    deadline_ = start_ + std::chrono::duration_cast<Clock::duration>(
                             std::chrono::duration<double>(time_limit_s_));
  }
}

bool StopCondition::should_stop(std::string_view stage) const {
  if (cause_.load(std::memory_order_relaxed) != StopCause::kNone) return true;
  if (cancel_ != nullptr && cancel_->load(std::memory_order_relaxed)) {
    latch(StopCause::kInterrupted, stage, 0);
    return true;
  }
  if (time_limit_s_ == 0.0 && memory_limit_bytes_ == 0) return false;
  const Clock::time_point now = Clock::now();
  if (now > deadline_) {
    latch(StopCause::kTimeLimit, stage, 0);
    return true;
  }
  if (memory_limit_bytes_ > 0) {
    const std::int64_t since_start_ns =
        std::chrono::duration_cast<std::chrono::nanoseconds>(now - start_).count();
    std::int64_t due = next_memory_check_ns_.load(std::memory_order_relaxed);
    // One thread reads /proc per interval; the others go on.
    if (since_start_ns >= due &&
        next_memory_check_ns_.compare_exchange_strong(due, since_start_ns + kMemoryCheckIntervalNs,
                                                      std::memory_order_relaxed)) {
      const std::uint64_t resident = resident_memory_bytes();
      if (resident > resident_at_start_ && resident - resident_at_start_ > memory_limit_bytes_) {
        latch(StopCause::kMemoryLimit, stage, resident);
        return true;
      }
    }
  }
  return false;
}

void StopCondition::latch(StopCause cause, std::string_view stage,
                          std::uint64_t resident_bytes) const {
  const std::lock_guard lock(mutex_);
  if (cause_.load(std::memory_order_relaxed) != StopCause::kNone) return;  // another was first
  stage_ = std::string(stage);
  stopped_after_s_ = elapsed_s();
  resident_bytes_ = resident_bytes;
  cause_.store(cause, std::memory_order_release);
}

std::string StopCondition::stage() const {
  const std::lock_guard lock(mutex_);
  return stage_;
}

std::string StopCondition::message() const {
  const std::lock_guard lock(mutex_);
  const std::string when =
      " during the " + stage_ + ", " + seconds_text(stopped_after_s_) + " s after the start";
  switch (cause_.load(std::memory_order_acquire)) {
    case StopCause::kNone:
      return {};
    case StopCause::kInterrupted:
      return "interrupted" + when;
    case StopCause::kTimeLimit:
      return "time limit of " + seconds_text(time_limit_s_) + " s reached" + when;
    case StopCause::kMemoryLimit:
      return "memory limit of " + mib_text(memory_limit_bytes_) + " MiB reached" + when +
             " (resident " + mib_text(resident_bytes_) + " MiB, " +
             mib_text(resident_bytes_ - resident_at_start_) + " MiB more than at the start)";
  }
  return {};
}

double StopCondition::elapsed_s() const {
  return std::chrono::duration<double>(Clock::now() - start_).count();
}

double StopCondition::remaining_s() const {
  if (time_limit_s_ == 0.0) return std::numeric_limits<double>::infinity();
  return time_limit_s_ - elapsed_s();
}

}  // namespace corridor
