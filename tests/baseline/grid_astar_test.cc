#include "corridor/baseline/grid_astar.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace corridor::baseline {
namespace {

// The reference: a textbook Dijkstra over an explicit voxel array with a linear scan for the
// minimum (no heap, no heuristic, no padding), and the move rule spelled out voxel by voxel.
class BruteForce {
 public:
  BruteForce(const NodeIndex& size, std::vector<bool> blocked, const Vec3& resolution)
      : size_(size), blocked_(std::move(blocked)), resolution_(resolution) {}

  bool free(int x, int y, int z) const {
    if (x < 0 || y < 0 || z < 0 || x >= size_.i || y >= size_.j || z >= size_.k) return false;
    return !blocked_[index(x, y, z)];
  }

  // Every voxel of the box spanned by (x, y, z) and (x + dx, y + dy, z + dz) must be free.
  bool move_allowed(int x, int y, int z, int dx, int dy, int dz) const {
    for (int a = std::min(0, dx); a <= std::max(0, dx); ++a) {
      for (int b = std::min(0, dy); b <= std::max(0, dy); ++b) {
        for (int c = std::min(0, dz); c <= std::max(0, dz); ++c) {
          if (!free(x + a, y + b, z + c)) return false;
        }
      }
    }
    return true;
  }

  double distance(const NodeIndex& s, const NodeIndex& t) const {
    const std::size_t n = blocked_.size();
    std::vector<double> dist(n, kInf);
    std::vector<bool> done(n, false);
    dist[index(s.i, s.j, s.k)] = 0.0;
    for (;;) {
      std::size_t best = n;
      for (std::size_t v = 0; v < n; ++v) {
        if (!done[v] && dist[v] < kInf && (best == n || dist[v] < dist[best])) best = v;
      }
      if (best == n) return kInf;
      done[best] = true;
      const int x = int(best % std::size_t(size_.i));
      const int y = int(best / std::size_t(size_.i) % std::size_t(size_.j));
      const int z = int(best / std::size_t(size_.i) / std::size_t(size_.j));
      if (x == t.i && y == t.j && z == t.k) return dist[best];
      for (int dz = -1; dz <= 1; ++dz) {
        for (int dy = -1; dy <= 1; ++dy) {
          for (int dx = -1; dx <= 1; ++dx) {
            if ((dx == 0 && dy == 0 && dz == 0) || !move_allowed(x, y, z, dx, dy, dz)) continue;
            const double length =
                std::hypot(dx * resolution_.x(), dy * resolution_.y(), dz * resolution_.z());
            const std::size_t w = index(x + dx, y + dy, z + dz);
            dist[w] = std::min(dist[w], dist[best] + length);
          }
        }
      }
    }
  }

  static constexpr double kInf = std::numeric_limits<double>::infinity();

 private:
  std::size_t index(int x, int y, int z) const {
    return (std::size_t(z) * std::size_t(size_.j) + std::size_t(y)) * std::size_t(size_.i) +
           std::size_t(x);
  }
  NodeIndex size_;
  std::vector<bool> blocked_;
  Vec3 resolution_;
};

VoxelGrid make_grid(const NodeIndex& size, const std::vector<bool>& blocked) {
  auto grid = VoxelGrid::create(size);
  EXPECT_TRUE(grid.ok());
  std::size_t v = 0;
  for (int z = 0; z < size.k; ++z) {
    for (int y = 0; y < size.j; ++y) {
      for (int x = 0; x < size.i; ++x, ++v) grid->set_blocked({x, y, z}, blocked[v]);
    }
  }
  return std::move(grid).value();
}

// Checks a returned path move by move with the reference's rule and sums its length.
double checked_length(const BruteForce& reference, const std::vector<NodeIndex>& path,
                      const Vec3& resolution) {
  double length = 0.0;
  for (std::size_t s = 1; s < path.size(); ++s) {
    const NodeIndex& a = path[s - 1];
    const NodeIndex& b = path[s];
    const int dx = b.i - a.i, dy = b.j - a.j, dz = b.k - a.k;
    EXPECT_TRUE(std::abs(dx) <= 1 && std::abs(dy) <= 1 && std::abs(dz) <= 1 &&
                (dx != 0 || dy != 0 || dz != 0));
    EXPECT_TRUE(reference.move_allowed(a.i, a.j, a.k, dx, dy, dz));
    length += std::hypot(dx * resolution.x(), dy * resolution.y(), dz * resolution.z());
  }
  return length;
}

struct RandomCase {
  NodeIndex size;
  double density;
  Vec3 resolution;
};

TEST(GridAStar, EqualsBruteForceDijkstraOnRandomGrids) {
  std::mt19937_64 rng(7);
  const RandomCase cases[] = {{{6, 5, 4}, 0.2, Vec3::Ones()},
                              {{9, 7, 5}, 0.35, Vec3::Ones()},
                              {{8, 8, 3}, 0.25, Vec3(2, 2, 3)},
                              {{7, 6, 6}, 0.3, Vec3(1, 0.5, 4)},
                              {{12, 1, 10}, 0.2, Vec3(1, 1, 1)},
                              {{10, 10, 2}, 0.45, Vec3(1, 1, 1)},
                              {{7, 7, 7}, 0.5, Vec3(3, 1, 1)},
                              // Sparse: most parents allow every move, so neighbours are pruned.
                              {{13, 12, 11}, 0.04, Vec3::Ones()},
                              {{12, 12, 8}, 0.08, Vec3(2, 2, 3)}};
  int found = 0, unreachable = 0;
  for (const RandomCase& c : cases) {
    const std::size_t n = std::size_t(c.size.i) * c.size.j * c.size.k;
    for (int trial = 0; trial < 8; ++trial) {
      std::bernoulli_distribution is_blocked(c.density);
      std::vector<bool> blocked(n);
      for (std::size_t v = 0; v < n; ++v) blocked[v] = is_blocked(rng);
      const BruteForce reference(c.size, blocked, c.resolution);
      GridAStar astar(make_grid(c.size, blocked), MoveCosts::euclidean(c.resolution));
      std::uniform_int_distribution<int> di(0, c.size.i - 1), dj(0, c.size.j - 1),
          dk(0, c.size.k - 1);
      for (int query = 0; query < 12; ++query) {
        const NodeIndex s{di(rng), dj(rng), dk(rng)}, t{di(rng), dj(rng), dk(rng)};
        const GridSearchResult result = astar.search(s, t);
        if (!reference.free(s.i, s.j, s.k) || !reference.free(t.i, t.j, t.k)) {
          EXPECT_EQ(result.status, GridSearchStatus::kInvalidEndpoint);
          continue;
        }
        const double expected = reference.distance(s, t);
        if (expected == BruteForce::kInf) {
          EXPECT_EQ(result.status, GridSearchStatus::kNoPath);
          ++unreachable;
          continue;
        }
        ASSERT_EQ(result.status, GridSearchStatus::kFound);
        EXPECT_NEAR(result.cost, expected, 1e-9);
        ASSERT_FALSE(result.path.empty());
        EXPECT_EQ(result.path.front(), s);
        EXPECT_EQ(result.path.back(), t);
        EXPECT_NEAR(checked_length(reference, result.path, c.resolution), expected, 1e-9);
        ++found;
      }
    }
  }
  // The densities were chosen so that both outcomes occur; otherwise the test proves less.
  EXPECT_GT(found, 100);
  EXPECT_GT(unreachable, 5);
}

TEST(MoveCosts, EmptyGridDistanceIsTheBruteForceDistance) {
  const NodeIndex size{7, 6, 5};
  for (const Vec3& resolution : {Vec3(1, 1, 1), Vec3(2, 2, 3), Vec3(0.5, 3, 1.5)}) {
    const MoveCosts costs = MoveCosts::euclidean(resolution);
    const BruteForce reference(size, std::vector<bool>(std::size_t(7 * 6 * 5), false), resolution);
    const NodeIndex s{1, 4, 2};
    for (const NodeIndex& t : {NodeIndex{6, 0, 4}, NodeIndex{1, 4, 2}, NodeIndex{0, 0, 0},
                               NodeIndex{5, 5, 0}, NodeIndex{3, 4, 4}, NodeIndex{6, 1, 2}}) {
      EXPECT_NEAR(costs.empty_grid_distance(s, t), reference.distance(s, t), 1e-12);
    }
  }
  const MoveCosts unit = MoveCosts::unit();
  // Sorted deltas 5, 3, 2: 2 sqrt 3 + 1 sqrt 2 + 2.
  EXPECT_DOUBLE_EQ(unit.empty_grid_distance({0, 0, 0}, {3, -5, 2}),
                   2 * std::sqrt(3.0) + std::sqrt(2.0) + 2.0);
}

TEST(MoveCosts, EmptyGridDistanceIsConsistent) {
  // h(a) <= cost(a -> b) + h(b) for every move: A* never needs to reopen a closed voxel.
  std::mt19937_64 rng(21);
  std::uniform_int_distribution<int> coordinate(-20, 20);
  for (const Vec3& resolution : {Vec3(1, 1, 1), Vec3(2, 2, 3), Vec3(0.3, 5, 1)}) {
    const MoveCosts costs = MoveCosts::euclidean(resolution);
    for (int trial = 0; trial < 500; ++trial) {
      const NodeIndex a{coordinate(rng), coordinate(rng), coordinate(rng)};
      const NodeIndex goal{coordinate(rng), coordinate(rng), coordinate(rng)};
      for (const Move& m : moves()) {
        const NodeIndex b{a.i + m.dx, a.j + m.dy, a.k + m.dz};
        const double step =
            std::hypot(m.dx * resolution.x(), m.dy * resolution.y(), m.dz * resolution.z());
        EXPECT_LE(costs.empty_grid_distance(a, goal),
                  step + costs.empty_grid_distance(b, goal) + 1e-12);
      }
    }
  }
}

TEST(GridAStar, FindsTheSameCostsWhenReusedAcrossManySearches) {
  // The generation counter must leave no state behind: a planner reused for many problems agrees
  // with a fresh planner per problem.
  std::mt19937_64 rng(11);
  const NodeIndex size{20, 18, 9};
  std::vector<bool> blocked(std::size_t(20 * 18 * 9));
  std::bernoulli_distribution is_blocked(0.3);
  for (std::size_t v = 0; v < blocked.size(); ++v) blocked[v] = is_blocked(rng);
  GridAStar reused(make_grid(size, blocked));
  std::uniform_int_distribution<int> di(0, 19), dj(0, 17), dk(0, 8);
  for (int query = 0; query < 200; ++query) {
    const NodeIndex s{di(rng), dj(rng), dk(rng)}, t{di(rng), dj(rng), dk(rng)};
    GridAStar fresh(make_grid(size, blocked));
    const GridSearchResult a = reused.search(s, t, {false, 0});
    const GridSearchResult b = fresh.search(s, t, {false, 0});
    EXPECT_EQ(a.status, b.status);
    EXPECT_EQ(a.cost, b.cost);
    EXPECT_EQ(a.expanded, b.expanded);
  }
}

TEST(GridAStar, CornerCuttingIsForbidden) {
  // Two blocked voxels touching at an edge: the diagonal between the free ones crosses that edge.
  auto grid = VoxelGrid::create({2, 2, 1});
  ASSERT_TRUE(grid.ok());
  grid->set_blocked({1, 0, 0}, true);
  GridAStar astar(std::move(grid).value());
  EXPECT_EQ(astar.search({0, 0, 0}, {1, 1, 0}).status, GridSearchStatus::kFound);
  EXPECT_DOUBLE_EQ(astar.search({0, 0, 0}, {1, 1, 0}).cost, 2.0);  // around, not sqrt 2
}

TEST(GridAStar, ReportsEnclosedGoalsAndBadEndpoints) {
  auto grid = VoxelGrid::create({5, 5, 5});
  ASSERT_TRUE(grid.ok());
  for (int x = 1; x <= 3; ++x) {
    for (int y = 1; y <= 3; ++y) {
      for (int z = 1; z <= 3; ++z) {
        if (x != 2 || y != 2 || z != 2) grid->set_blocked({x, y, z}, true);
      }
    }
  }
  GridAStar astar(std::move(grid).value());
  const GridSearchResult enclosed = astar.search({0, 0, 0}, {2, 2, 2});
  EXPECT_EQ(enclosed.status, GridSearchStatus::kNoPath);
  EXPECT_EQ(enclosed.expanded, 125u - 27u);  // every reachable voxel
  EXPECT_EQ(astar.search({1, 1, 1}, {0, 0, 0}).status, GridSearchStatus::kInvalidEndpoint);
  EXPECT_EQ(astar.search({0, 0, 0}, {5, 0, 0}).status, GridSearchStatus::kInvalidEndpoint);
  EXPECT_EQ(astar.search({-1, 0, 0}, {0, 0, 0}).status, GridSearchStatus::kInvalidEndpoint);
  const GridSearchResult same = astar.search({4, 4, 4}, {4, 4, 4});
  EXPECT_EQ(same.status, GridSearchStatus::kFound);
  EXPECT_EQ(same.cost, 0.0);
  EXPECT_EQ(same.path, (std::vector<NodeIndex>{NodeIndex{4, 4, 4}}));
  EXPECT_EQ(astar.search({0, 0, 0}, {4, 4, 0}, {true, 3}).status,
            GridSearchStatus::kBudgetExceeded);
}

TEST(GridAStar, ExpandsOnlyTheStraightLineOnAnEmptyGrid) {
  // With the exact empty-grid heuristic and ties toward larger g, nothing off one optimal path is
  // expanded: this is what makes the open MovingAI maps fast.
  auto grid = VoxelGrid::create({40, 40, 40});
  ASSERT_TRUE(grid.ok());
  GridAStar astar(std::move(grid).value());
  const GridSearchResult result = astar.search({1, 2, 3}, {38, 20, 30});
  ASSERT_EQ(result.status, GridSearchStatus::kFound);
  EXPECT_NEAR(result.cost, 18 * std::sqrt(3.0) + 9 * std::sqrt(2.0) + 10.0, 1e-9);
  EXPECT_EQ(result.expanded, 38u);  // 37 moves, 38 voxels
}

TEST(VoxelGrid, RefusesEmptyAndTooLargeGrids) {
  EXPECT_FALSE(VoxelGrid::create({0, 4, 4}).ok());
  EXPECT_FALSE(VoxelGrid::create({4, -1, 4}).ok());
  const auto large = VoxelGrid::create({2048, 1024, 1025});  // 2^31 + 2^21 voxels
  ASSERT_FALSE(large.ok());
  EXPECT_NE(large.error().message.find("larger than the limit"), std::string::npos);
  // Within the voxel limit, but the one-voxel margin would not number with 32 bits.
  EXPECT_FALSE(VoxelGrid::create({1, 1, 1 << 30}, std::uint64_t{1} << 40).ok());
  auto small = VoxelGrid::create({3, 4, 5});
  ASSERT_TRUE(small.ok());
  EXPECT_EQ(small->voxel_count(), 60u);
  EXPECT_EQ(small->blocked_count(), 0u);
  small->set_blocked({2, 3, 4}, true);
  EXPECT_TRUE(small->blocked({2, 3, 4}));
  EXPECT_TRUE(small->blocked({3, 0, 0}));  // outside
  EXPECT_EQ(small->blocked_count(), 1u);
  EXPECT_EQ(small->unpadded_index(small->padded_index({2, 1, 3})), (NodeIndex{2, 1, 3}));
}

TEST(LatticeAdapter, PlansLikeADirectGridInMetres) {
  // A lattice with a flat ground layer and two buildings; the direct grid is built from the same
  // obstacles in index space by hand.
  const LatticeGeometry geometry{Vec3(-10, -10, 0), Vec3(2, 2, 3), NodeIndex{12, 10, 6}};
  OccupancyMap map(geometry);
  apply_flat_terrain(map, 0.0);                                         // k = 0
  apply_box(map, {Vec3(-4, -10, 0), Vec3(0, 4, 9), Label::kBuilding});  // i 3..5, j 0..7, k 0..3
  apply_box(map, {Vec3(4, 0, 0), Vec3(6, 8, 12), Label::kOther});       // i 7..8, j 5..9, k 0..4
  std::vector<bool> blocked(geometry.node_count());
  std::size_t v = 0;
  for (int k = 0; k < 6; ++k) {
    for (int j = 0; j < 10; ++j) {
      for (int i = 0; i < 12; ++i, ++v) {
        blocked[v] = k == 0 || (i >= 3 && i <= 5 && j <= 7 && k <= 3) ||
                     (i >= 7 && i <= 8 && j >= 5 && k <= 4);
      }
    }
  }
  auto adapted = voxel_grid_from(map);
  ASSERT_TRUE(adapted.ok());
  EXPECT_EQ(adapted->blocked_count(), map.occupied_count());
  GridAStar on_lattice(std::move(adapted).value(), lattice_move_costs(geometry));
  GridAStar direct(make_grid(geometry.size, blocked), MoveCosts::euclidean(Vec3(2, 2, 3)));
  const BruteForce reference(geometry.size, blocked, Vec3(2, 2, 3));
  const NodeIndex pairs[][2] = {{{0, 0, 1}, {11, 9, 1}},
                                {{1, 8, 2}, {10, 2, 5}},
                                {{0, 9, 5}, {11, 0, 1}},
                                {{6, 0, 1}, {9, 9, 1}}};
  for (const auto& pair : pairs) {
    const GridSearchResult a = on_lattice.search(pair[0], pair[1]);
    const GridSearchResult b = direct.search(pair[0], pair[1]);
    ASSERT_EQ(a.status, GridSearchStatus::kFound);
    ASSERT_EQ(b.status, GridSearchStatus::kFound);
    EXPECT_EQ(a.cost, b.cost);
    EXPECT_EQ(a.path, b.path);
    EXPECT_NEAR(a.cost, reference.distance(pair[0], pair[1]), 1e-9);
  }
  // Straight along x over 11 nodes of 2 m at a free height.
  EXPECT_NEAR(on_lattice.search({0, 9, 5}, {11, 9, 5}).cost, 22.0, 1e-12);
}

}  // namespace
}  // namespace corridor::baseline
