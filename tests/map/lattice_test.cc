#include "corridor/map/lattice.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <set>
#include <tuple>

#include "corridor/map/lattice_moves.h"

namespace corridor {
namespace {

LatticeGeometry benchmark_geometry() {
  return {Vec3(-100, -50, 0), Vec3(2, 2, 3), NodeIndex{101, 101, 14}};
}

TEST(LatticeGeometry, PositionsFollowOriginAndResolution) {
  const LatticeGeometry g = benchmark_geometry();
  EXPECT_EQ(g.node_count(), 101u * 101u * 14u);
  EXPECT_TRUE(g.position(NodeIndex{0, 0, 0}).isApprox(Vec3(-100, -50, 0)));
  EXPECT_TRUE(g.position(NodeIndex{100, 100, 13}).isApprox(Vec3(100, 150, 39)));
  EXPECT_TRUE(g.position(NodeIndex{50, 25, 4}).isApprox(Vec3(0, 0, 12)));
}

TEST(LatticeGeometry, IdAndIndexAreInverse) {
  const LatticeGeometry g = benchmark_geometry();
  for (NodeId id : {0u, 1u, 100u, 101u, 10200u, 10201u, 142813u}) {
    EXPECT_EQ(g.id(g.index(id)), id);
  }
  EXPECT_EQ(g.id(NodeIndex{1, 0, 0}), 1u);
  EXPECT_EQ(g.id(NodeIndex{0, 1, 0}), 101u);
  EXPECT_EQ(g.id(NodeIndex{0, 0, 1}), 101u * 101u);
}

TEST(LatticeGeometry, NearestSnapsAndRefusesOutside) {
  const LatticeGeometry g = benchmark_geometry();
  const auto n = g.nearest(Vec3(0.9, 100.2, 10.0));
  ASSERT_TRUE(n.has_value());
  EXPECT_EQ(*n, (NodeIndex{50, 75, 3}));
  EXPECT_FALSE(g.nearest(Vec3(-101.1, 0, 10)).has_value());
  EXPECT_FALSE(g.nearest(Vec3(0, 0, 41)).has_value());
  EXPECT_FALSE(g.nearest(Vec3(1e300, 0, 0)).has_value());
}

TEST(OccupancyMap, FlatTerrainMakesTheBottomLayerGround) {
  OccupancyMap map(benchmark_geometry());
  apply_flat_terrain(map, 0.0);
  EXPECT_EQ(map.label(NodeIndex{3, 4, 0}), Label::kGround);
  EXPECT_EQ(map.label(NodeIndex{3, 4, 1}), Label::kFree);
  EXPECT_EQ(map.occupied_count(), 101u * 101u);
  EXPECT_DOUBLE_EQ(map.height_above_terrain(Vec3(0, 0, 12)), 12.0);
}

TEST(OccupancyMap, BoxIncludesItsBoundaryNodes) {
  OccupancyMap map(benchmark_geometry());
  // x in [-10, 10] -> i 45..55 (11 nodes), y in [20, 40] -> j 35..45, z in [0, 39] -> all 14.
  apply_box(map, {Vec3(-10, 20, 0), Vec3(10, 40, 39), Label::kBuilding});
  EXPECT_EQ(map.occupied_count(), 11u * 11u * 14u);
  EXPECT_EQ(map.label(NodeIndex{45, 35, 0}), Label::kBuilding);
  EXPECT_EQ(map.label(NodeIndex{55, 45, 13}), Label::kBuilding);
  EXPECT_EQ(map.label(NodeIndex{44, 35, 0}), Label::kFree);
  EXPECT_EQ(map.label(NodeIndex{56, 45, 0}), Label::kFree);
}

TEST(OccupancyMap, OutsideTheLatticeIsFree) {
  OccupancyMap map(benchmark_geometry());
  apply_flat_terrain(map, 0.0);
  EXPECT_FALSE(map.occupied(NodeIndex{-1, 0, 0}));
  EXPECT_FALSE(map.occupied(NodeIndex{0, 0, -1}));
  EXPECT_FALSE(map.occupied(NodeIndex{101, 0, 0}));
}

}  // namespace
}  // namespace corridor

namespace corridor {
namespace {

// The one table of the 26 moves: every neighbour once, none twice, the node itself never, in
// the order the planner's ties depend on (k slowest, then j, then i).
TEST(LatticeMoves, EveryNeighbourOnceInTheFixedOrder) {
  std::set<std::tuple<int, int, int>> seen;
  for (const NodeIndex& d : kLatticeMoveOffsets) {
    EXPECT_TRUE(std::abs(d.i) <= 1 && std::abs(d.j) <= 1 && std::abs(d.k) <= 1);
    EXPECT_FALSE(d.i == 0 && d.j == 0 && d.k == 0);
    seen.insert({d.i, d.j, d.k});
  }
  EXPECT_EQ(seen.size(), kLatticeMoveCount);
  EXPECT_EQ(kLatticeMoveOffsets.front(), (NodeIndex{-1, -1, -1}));
  EXPECT_EQ(kLatticeMoveOffsets[1], (NodeIndex{0, -1, -1}));
  EXPECT_EQ(kLatticeMoveOffsets[3], (NodeIndex{-1, 0, -1}));
  EXPECT_EQ(kLatticeMoveOffsets[12], (NodeIndex{-1, 0, 0}));
  EXPECT_EQ(kLatticeMoveOffsets[13], (NodeIndex{1, 0, 0}));
  EXPECT_EQ(kLatticeMoveOffsets.back(), (NodeIndex{1, 1, 1}));

  LatticeGeometry g;
  g.resolution = Vec3(2.0, 3.0, 5.0);
  EXPECT_EQ(move_displacement_m(g, {-1, 1, 1}), Vec3(-2.0, 3.0, 5.0));
  EXPECT_EQ(moved({4, 5, 6}, {-1, 0, 1}), (NodeIndex{3, 5, 7}));
}

}  // namespace
}  // namespace corridor
