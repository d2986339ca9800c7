// kApproxSessionBytesPerNode (problem/scenario.h) is what --max-nodes, --memory-limit and the
// refusal messages charge per lattice node for the set-up's tables. This test measures it: every
// allocation of this binary goes through a counting operator new, and the peak of the live heap
// while a PlanningSession builds its map, availability maps, distance field and cost-to-go on a
// block city like scripts/synthetic_city.py's (2 x 2 x 3 m, 50 m blocks on an 80 m pitch, 40
// layers as the 2000 x 2000 x 40 target) is divided by the nodes. The constant must cover the
// measurement and may not exceed it by more than a few bytes: a table made wider or a transient
// kept longer fails here instead of silently making the estimate wrong.
#include <gtest/gtest.h>
#include <malloc.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <new>
#include <string>

#include "corridor/io/scenario.h"
#include "corridor/pipeline/planning_session.h"
#include "corridor/problem/scenario.h"

namespace {

std::atomic<std::size_t> g_live{0};
std::atomic<std::size_t> g_peak{0};

void* counted(void* p) {
  if (p == nullptr) throw std::bad_alloc();
  const std::size_t live = g_live.fetch_add(malloc_usable_size(p)) + malloc_usable_size(p);
  std::size_t peak = g_peak.load();
  while (live > peak && !g_peak.compare_exchange_weak(peak, live)) {
  }
  return p;
}
void uncounted(void* p) {
  if (p == nullptr) return;
  g_live.fetch_sub(malloc_usable_size(p));
  std::free(p);
}

}  // namespace

void* operator new(std::size_t n) { return counted(std::malloc(n == 0 ? 1 : n)); }
void* operator new[](std::size_t n) { return counted(std::malloc(n == 0 ? 1 : n)); }
void* operator new(std::size_t n, std::align_val_t a) {
  return counted(std::aligned_alloc(std::size_t(a),
                                    (n + std::size_t(a) - 1) / std::size_t(a) * std::size_t(a)));
}
void* operator new[](std::size_t n, std::align_val_t a) { return operator new(n, a); }
void operator delete(void* p) noexcept { uncounted(p); }
void operator delete[](void* p) noexcept { uncounted(p); }
void operator delete(void* p, std::size_t) noexcept { uncounted(p); }
void operator delete[](void* p, std::size_t) noexcept { uncounted(p); }
void operator delete(void* p, std::align_val_t) noexcept { uncounted(p); }
void operator delete[](void* p, std::align_val_t) noexcept { uncounted(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { uncounted(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { uncounted(p); }

namespace corridor {
namespace {

// The block city of scripts/synthetic_city.py at ni x nj x nk (same pattern, fixed heights).
std::string block_city(int ni, int nj, int nk) {
  std::string yaml =
      "name: memory-per-node\nmap:\n  origin: [-20, -20, 0]\n"
      "  resolution: [2, 2, 3]\n  size: [" +
      std::to_string(ni) + ", " + std::to_string(nj) + ", " + std::to_string(nk) +
      "]\nterrain: {elevation: 0}\nobstacles:\n";
  const double x_max = -20.0 + (ni - 1) * 2.0, y_max = -20.0 + (nj - 1) * 2.0;
  int block = 0;
  for (double y = 10.0; y + 50.0 <= y_max - 10.0; y += 80.0) {
    for (double x = 10.0; x + 50.0 <= x_max - 10.0; x += 80.0) {
      const int h = 18 + 3 * (block++ * 7 % 10);
      yaml += "  - {box: {min: [" + std::to_string(x) + ", " + std::to_string(y) + ", 0], max: [" +
              std::to_string(x + 50.0) + ", " + std::to_string(y + 50.0) + ", " +
              std::to_string(h) + "]}, label: building}\n";
    }
  }
  yaml += "start: [0, 0, 12]\ngoal: [" + std::to_string(x_max - 4.0) + ", " +
          std::to_string(y_max - 4.0) + ", 12]\n";
  return yaml;
}

TEST(MemoryPerNode, SessionEstimateIsTheMeasuredPeak) {
  const int ni = 104, nj = 104, nk = 40;
  const std::string path = ::testing::TempDir() + "memory_per_node.yaml";
  std::ofstream(path) << block_city(ni, nj, nk);
  Result<Scenario> scenario = load_scenario(path);
  ASSERT_TRUE(scenario.ok()) << scenario.error().message;
  const double nodes = double(ni) * nj * nk;

  const std::size_t before = g_live.load();
  g_peak.store(before);
  const PlanningSession session(std::move(*scenario), SessionOptions{});
  ASSERT_TRUE(session.setup_status().ok());
  const double peak_per_node = double(g_peak.load() - before) / nodes;
  const double held_per_node = double(g_live.load() - before) / nodes;
  std::printf("set-up peak %.1f bytes a node, held %.1f (%.0f nodes)\n", peak_per_node,
              held_per_node, nodes);
  // The city has walls (faces are stored for the nodes near them) and the tables are real.
  EXPECT_GT(held_per_node, 12.0);
  EXPECT_LE(peak_per_node, double(kApproxSessionBytesPerNode));
  EXPECT_GE(peak_per_node, double(kApproxSessionBytesPerNode) - 4.0);
  EXPECT_EQ(kApproxBytesPerNode, kApproxSessionBytesPerNode + kApproxSearchBytesPerNode);
}

}  // namespace
}  // namespace corridor
