// StopCondition: the first cause is latched with its stage, seen by every later poll on any
// thread, and stated in one message; a condition without limits never stops.
#include "corridor/core/stop.h"

#include <gtest/gtest.h>

#include <atomic>
#include <thread>
#include <vector>

namespace corridor {
namespace {

TEST(StopCondition, WithoutLimitsNeverStops) {
  const StopCondition none;
  EXPECT_FALSE(none.should_stop("anything"));
  EXPECT_FALSE(none.stopped());
  EXPECT_EQ(none.cause(), StopCause::kNone);
  EXPECT_EQ(none.message(), "");
  EXPECT_EQ(none.remaining_s(), std::numeric_limits<double>::infinity());
  EXPECT_FALSE(stop_requested(nullptr, "anything"));
  EXPECT_FALSE(stop_requested(&none, "anything"));
}

TEST(StopCondition, CtrlCIsLatchedWithTheStageThatSawIt) {
  std::atomic<bool> cancel{false};
  const StopCondition stop(&cancel, 0.0);
  EXPECT_FALSE(stop.should_stop("distance field"));
  cancel = true;
  EXPECT_TRUE(stop.should_stop("cost-to-go table"));
  cancel = false;  // a later poll still stops: the cause is latched
  EXPECT_TRUE(stop.should_stop("search"));
  EXPECT_EQ(stop.cause(), StopCause::kInterrupted);
  EXPECT_EQ(stop.stage(), "cost-to-go table");
  EXPECT_EQ(stop.message().rfind("interrupted during the cost-to-go table, ", 0), 0u)
      << stop.message();
}

TEST(StopCondition, TimeLimitCountsFromTheGivenStart) {
  using Clock = StopCondition::Clock;
  const StopCondition fresh(nullptr, 60.0);
  EXPECT_FALSE(fresh.should_stop("availability maps"));
  EXPECT_GT(fresh.remaining_s(), 59.0);
  // Started 2 s ago with a 1.5 s limit: over by half a second.
  const StopCondition late(nullptr, 1.5, 0, Clock::now() - std::chrono::seconds(2));
  EXPECT_LT(late.remaining_s(), -0.49);
  EXPECT_TRUE(late.should_stop("availability maps (GPS sky view)"));
  EXPECT_EQ(late.cause(), StopCause::kTimeLimit);
  const std::string m = late.message();
  EXPECT_EQ(
      m.rfind("time limit of 1.500 s reached during the availability maps (GPS sky view), 2.", 0),
      0u)
      << m;
  EXPECT_NE(m.find(" s after the start"), std::string::npos) << m;
}

TEST(StopCondition, NonFiniteOrNegativeTimeLimitsMeanNone) {
  for (const double limit : {0.0, -1.0, std::numeric_limits<double>::quiet_NaN(),
                             std::numeric_limits<double>::infinity()}) {
    const StopCondition stop(nullptr, limit, 0,
                             StopCondition::Clock::now() - std::chrono::hours(1));
    EXPECT_FALSE(stop.should_stop("x")) << limit;
    EXPECT_EQ(stop.time_limit_s(), 0.0) << limit;
  }
}

TEST(StopCondition, MemoryLimitCountsWhatTheRunAdded) {
  ASSERT_GT(resident_memory_bytes(), 0u) << "/proc/self/statm unreadable";
  // 1 MiB more than at construction: touch 64 MiB and poll until the 20 ms throttle lets the
  // check through.
  const StopCondition stop(nullptr, 0.0, std::uint64_t(1) << 20);
  EXPECT_FALSE(stop.should_stop("before"));
  std::vector<char> block(std::size_t(64) << 20, 1);
  bool stopped = false;
  for (int i = 0; i < 200 && !stopped; ++i) {
    stopped = stop.should_stop("distance field");
    if (!stopped) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  EXPECT_TRUE(stopped);
  EXPECT_EQ(stop.cause(), StopCause::kMemoryLimit);
  EXPECT_NE(stop.message().find("memory limit of 1 MiB reached during the distance field"),
            std::string::npos)
      << stop.message();
  EXPECT_EQ(block[block.size() / 2], 1);
}

TEST(StopCondition, OneCauseForAllThreads) {
  std::atomic<bool> cancel{false};
  const StopCondition stop(&cancel, 0.0);
  std::atomic<int> saw{0};
  std::vector<std::thread> pool;
  for (int t = 0; t < 4; ++t) {
    pool.emplace_back([&, t] {
      const std::string stage = "stage " + std::to_string(t);
      while (!stop.should_stop(stage)) std::this_thread::yield();
      ++saw;
    });
  }
  cancel = true;
  for (std::thread& thread : pool) thread.join();
  EXPECT_EQ(saw.load(), 4);
  const std::string stage = stop.stage();
  EXPECT_EQ(stage.rfind("stage ", 0), 0u);
  EXPECT_NE(stop.message().find("during the " + stage + ","), std::string::npos);
}

}  // namespace
}  // namespace corridor
