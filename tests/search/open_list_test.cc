// The bucketed open list against one binary heap: the same entries must leave in the same order.
#include "search/open_list.h"

#include <gtest/gtest.h>

#include <limits>
#include <queue>
#include <random>
#include <vector>

namespace corridor::internal {
namespace {

using Reference = std::priority_queue<OpenEntry, std::vector<OpenEntry>, LowerPriority>;

void expect_same_entry(const OpenEntry& a, const OpenEntry& b, int step) {
  ASSERT_EQ(a.f, b.f) << "pop " << step;
  ASSERT_EQ(a.h, b.h) << "pop " << step;
  ASSERT_EQ(a.state, b.state) << "pop " << step;
  ASSERT_EQ(a.move, b.move) << "pop " << step;
  ASSERT_EQ(a.label, b.label) << "pop " << step;
}

// A search-like sequence: each pop pushes a few entries at or a little above its key, some far
// above (beyond the ring), some an ulp below (a cost rounded under its floor), with ties in f
// broken by the other fields.
void run_sequence(double width, unsigned seed, double far = 0.0) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> step(0.0, 3.0);
  std::uniform_int_distribution<int> kind(0, 19);
  std::uniform_int_distribution<int> small(0, 3);
  OpenList list(width);
  Reference reference;
  const auto push = [&](const OpenEntry& e) {
    list.push(e);
    reference.push(e);
  };
  push({0.0, 5.0, 0.0, 0, 0, -1});
  std::int32_t next_label = 1;
  for (int pops = 0; !reference.empty(); ++pops) {
    ASSERT_FALSE(list.empty());
    ASSERT_EQ(list.size(), reference.size());
    const OpenEntry expected = reference.top();
    reference.pop();
    const OpenEntry got = list.pop();
    expect_same_entry(got, expected, pops);
    if (pops > 20000) continue;  // drain
    const int children = small(rng) + 1;
    for (int c = 0; c < children; ++c) {
      OpenEntry e{};
      switch (kind(rng)) {
        case 0:  // far ahead, beyond the ring
          e.f = got.f + (far > 0.0 ? far : width * 5000.0) * (1.0 + step(rng));
          break;
        case 1:  // rounded below its parent's key
          e.f = std::nextafter(got.f, 0.0);
          break;
        case 2:  // the same key: ties
          e.f = got.f;
          break;
        default:
          e.f = got.f + step(rng);
          break;
      }
      e.h = double(small(rng));
      e.g = e.f - e.h;
      e.state = StateId(small(rng));
      e.move = std::int8_t(small(rng) - 1);
      e.label = next_label++;
      push(e);
    }
  }
  EXPECT_TRUE(list.empty());
}

TEST(OpenList, PopsInTheOrderOfOneHeap) {
  for (const double width : {0.01, 0.4, 1.0, 50.0}) {
    for (unsigned seed = 1; seed <= 3; ++seed) {
      SCOPED_TRACE("width " + std::to_string(width) + " seed " + std::to_string(seed));
      run_sequence(width, seed);
    }
  }
}

TEST(OpenList, HugeAndNonFiniteKeysGoLastInHeapOrder) {
  OpenList list(1.0);
  Reference reference;
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<OpenEntry> entries = {{inf, 0, 0, 1, 1, -1},  {1e300, 0, 0, 2, 2, -1},
                                          {3.0, 1, 0, 3, 3, -1},  {1e19, 0, 0, 4, 4, -1},
                                          {-0.0, 0, 0, 5, 5, -1}, {3.0, 0, 0, 6, 6, 2},
                                          {inf, 0, 0, 0, 7, -1}};
  for (const OpenEntry& e : entries) {
    list.push(e);
    reference.push(e);
  }
  for (int k = 0; !reference.empty(); ++k) {
    expect_same_entry(list.pop(), reference.top(), k);
    reference.pop();
  }
  EXPECT_TRUE(list.empty());
}

// A bad width (zero, negative, not finite) falls back to a valid one instead of dividing by it.
TEST(OpenList, AnyWidthKeepsTheOrder) {
  for (const double width : {0.0, -1.0, std::numeric_limits<double>::infinity(),
                             std::numeric_limits<double>::quiet_NaN()}) {
    SCOPED_TRACE("width " + std::to_string(width));
    run_sequence(width, 7, 5000.0);
  }
}

}  // namespace
}  // namespace corridor::internal
