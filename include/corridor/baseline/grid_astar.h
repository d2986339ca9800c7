// The plain baseline planner: 26-connected A* over a `VoxelGrid` with distance cost and no
// uncertainty, the MovingAI 3D benchmark's rules (see voxel_grid.h).
//
// Built for throughput (millions of expansions per second on one thread):
// - the per-voxel state is one flat array of 16-byte records built with the planner: the moves
//   the voxel allows (every voxel of the move's box free, precomputed once per grid), its state
//   in this search (new, open and by which move, closed), g and its slot in the open list; a
//   search resets only the records the previous search touched (a generation counter's effect
//   without its stamp);
// - the open list is an indexed 4-ary heap (decrease-key, no duplicates) on f quantized to 2^-30
//   of the cheapest move, ties broken toward larger g (costs are sums of 1, sqrt 2, sqrt 3, so
//   ties are common and this walks straight down a plateau instead of widening it);
// - neighbours are fixed offsets into the padded grid (no bounds checks), classified without
//   branches; those of the parent are skipped when the parent allowed every move (they cannot
//   get cheaper through this voxel: the same search, less work); the heuristic is the exact cost
//   on an empty grid (MoveCosts::empty_grid_distance).
//
// Memory: 16 bytes per padded voxel plus the grid's 1 (about 2.2 GB at 128 M voxels).
#pragma once

#include <cstdint>
#include <vector>

#include "corridor/baseline/voxel_grid.h"

namespace corridor::baseline {

enum class GridSearchStatus {
  kFound,
  kNoPath,           // every voxel reachable from the start was expanded
  kInvalidEndpoint,  // start or goal outside the grid or blocked
  kBudgetExceeded,   // max_expansions reached
};

struct GridSearchOptions {
  bool record_path = true;           // fill GridSearchResult::path
  std::uint64_t max_expansions = 0;  // 0: no limit
};

struct GridSearchResult {
  GridSearchStatus status = GridSearchStatus::kNoPath;
  double cost = 0.0;            // sum of the move costs of the path (when found)
  std::uint64_t expanded = 0;   // voxels taken off the open list and expanded (goal included)
  std::uint64_t generated = 0;  // voxels put on the open list
  std::vector<NodeIndex> path;  // start .. goal, when found and record_path
};

class GridAStar {
 public:
  // The planner owns its grid. Its state (16 bytes per padded voxel, the moves each voxel allows
  // and the search's marks and costs) is built here, in time linear in the voxels, and reused:
  // a search unmarks only the voxels the previous one touched.
  explicit GridAStar(VoxelGrid grid, const MoveCosts& costs = MoveCosts::unit());

  const VoxelGrid& grid() const { return grid_; }
  const MoveCosts& costs() const { return costs_; }

  // A cheapest path from `start` to `goal`. Not thread-safe (the search state is reused); use
  // one GridAStar per thread.
  GridSearchResult search(const NodeIndex& start, const NodeIndex& goal,
                          const GridSearchOptions& options = {});

 private:
  // A voxel's mark: bits 0..25 the moves allowed from it (every voxel of the move's box free),
  // computed once per grid; bits 26..30 its state in this search: 0 new, 1 + d open and last
  // reached by move d, kOpenAtStart (the start, reached by no move), kClosedState.
  static constexpr std::uint32_t kMoveBits = (std::uint32_t{1} << kMoveCount) - 1;
  static constexpr int kStateShift = 26;
  static constexpr std::uint32_t kOpenAtStart = 27, kClosedState = 31;
  // One record per voxel so that a neighbour's mark and cost share a cache line.
  struct NodeState {
    double g;            // cost from the start, valid when open or closed
    std::uint32_t mark;  // see above
    std::uint32_t slot;  // while open: its entry's index in the open list
  };
  struct OpenEntry {
    double key;  // f quantized, so that equal costs reached by different sums compare equal
    float g;     // tie-break only: larger g first
    std::uint32_t node;
  };

  void push(const OpenEntry& entry);
  void sift_up(std::size_t hole, const OpenEntry& entry);
  std::uint32_t pop();  // the voxel of the top entry
  void begin_search();
  void reconstruct_path(std::uint32_t start_node, std::uint32_t goal_node,
                        std::vector<NodeIndex>& path) const;

  VoxelGrid grid_;
  MoveCosts costs_;
  std::array<std::int64_t, kMoveCount> offsets_{};     // padded index delta per move
  std::array<std::uint32_t, kMoveCount> box_masks_{};  // moves whose targets lie in the box
  std::array<double, kMoveCount> move_costs_{};
  // Per move d: the moves from the voxel it reaches to the voxel it left or to that voxel's
  // neighbours (see the search for why they can be skipped).
  std::array<std::uint32_t, kMoveCount> covered_by_parent_{};
  double key_scale_ = 1.0;
  std::vector<NodeState> state_;        // per padded voxel
  std::vector<std::uint32_t> touched_;  // voxels marked by the last search, to unmark
  std::vector<OpenEntry> open_;
};

}  // namespace corridor::baseline
