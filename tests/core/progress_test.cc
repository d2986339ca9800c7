// ProgressReporter: throttled, the final count always delivered, counts never decreasing, one
// call at a time from many threads.
#include "corridor/core/progress.h"

#include <gtest/gtest.h>

#include <atomic>
#include <thread>
#include <vector>

namespace corridor {
namespace {

using std::chrono::hours;
using std::chrono::milliseconds;

TEST(Progress, EstimatedTimeLeftByTheRateSoFar) {
  Progress p{"bench", 2, 10, 0, 4.0};
  EXPECT_DOUBLE_EQ(p.estimated_remaining_s(), 16.0);
  p.done = 0;
  EXPECT_LT(p.estimated_remaining_s(), 0.0);  // unknown before the first run
  p.done = 10;
  EXPECT_DOUBLE_EQ(p.estimated_remaining_s(), 0.0);
  const Progress search{"search", 0, 0, 4096, 1.0};
  EXPECT_LT(search.estimated_remaining_s(), 0.0);  // no known end
}

TEST(ProgressReporter, WithoutCallbackDoesNothing) {
  ProgressReporter reporter({});
  EXPECT_FALSE(reporter.active());
  reporter.report({"bench", 1, 2});
}

TEST(ProgressReporter, ThrottlesButAlwaysDeliversTheLastCount) {
  std::vector<Progress> seen;
  ProgressReporter reporter([&](const Progress& p) { seen.push_back(p); }, hours(1));
  reporter.report({"simulate", 1, 5});  // the first is shown at once
  reporter.report({"simulate", 2, 5});  // within the interval: dropped
  reporter.report({"simulate", 3, 5});
  reporter.report({"simulate", 5, 5});  // the last: always
  ASSERT_EQ(seen.size(), 2u);
  EXPECT_EQ(seen[0].done, 1u);
  EXPECT_EQ(seen[1].done, 5u);
  EXPECT_EQ(seen[1].total, 5u);
  EXPECT_GE(seen[1].elapsed_s, seen[0].elapsed_s);
  EXPECT_EQ(seen[0].stage, "simulate");
}

TEST(ProgressReporter, CountsNeverGoBack) {
  std::vector<Progress> seen;
  ProgressReporter reporter([&](const Progress& p) { seen.push_back(p); }, milliseconds(0));
  reporter.report({"bench", 4, 10, 9000});
  reporter.report({"bench", 3, 10, 8000});  // an older count from a slower thread
  ASSERT_EQ(seen.size(), 2u);
  EXPECT_EQ(seen[1].done, 4u);
  EXPECT_EQ(seen[1].expansions, 9000u);
}

TEST(ProgressReporter, OneCallAtATimeFromManyThreads) {
  std::atomic<int> inside{0};
  std::atomic<bool> overlapped{false};
  std::vector<Progress> seen;
  ProgressReporter reporter(
      [&](const Progress& p) {
        if (inside.fetch_add(1) != 0) overlapped = true;
        seen.push_back(p);
        inside.fetch_sub(1);
      },
      milliseconds(0));
  constexpr std::uint64_t kPerThread = 2000, kThreads = 4, kTotal = kPerThread * kThreads;
  std::atomic<std::uint64_t> done{0};
  std::vector<std::thread> threads;
  for (std::uint64_t t = 0; t < kThreads; ++t) {
    threads.emplace_back([&] {
      for (std::uint64_t i = 0; i < kPerThread; ++i) reporter.report({"bench", ++done, kTotal});
    });
  }
  for (std::thread& t : threads) t.join();
  EXPECT_FALSE(overlapped);
  ASSERT_FALSE(seen.empty());
  for (std::size_t i = 1; i < seen.size(); ++i) {
    EXPECT_GE(seen[i].done, seen[i - 1].done);
    EXPECT_GE(seen[i].elapsed_s, seen[i - 1].elapsed_s);
  }
  EXPECT_EQ(seen.back().done, kTotal);
}

}  // namespace
}  // namespace corridor
