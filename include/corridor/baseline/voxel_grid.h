// The plain baseline's world: a box of voxels, each free or blocked, and the cost of each move.
//
// The baseline is the MovingAI 3D benchmark's problem (Brewer and Sturtevant, 2018): 26-connected
// moves between voxel centres; a move is allowed only when every voxel of the axis-aligned box
// spanned by its two voxels is free (no corner cutting), and everything outside the grid is
// blocked. The same rules are applied to the project's lattice (an `OccupancyMap`, its occupied
// nodes blocked) so that the strategy planner can be compared with a distance-only A* on the
// same map.
//
// Storage is padded by one blocked voxel on every side, so that the search reads the 26
// neighbours of any in-grid voxel without bounds checks; one byte per voxel (a byte load is
// cheaper than a bit extraction in the inner loop, and the search state is 16 bytes per voxel
// anyway).
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdlib>
#include <utility>
#include <vector>

#include "corridor/core/result.h"
#include "corridor/core/types.h"
#include "corridor/map/lattice.h"

namespace corridor::baseline {

// Grids larger than this are refused whatever the memory: the search numbers padded voxels with
// 32 bits.
inline constexpr std::uint64_t kMaxVoxels = std::uint64_t{1} << 31;
// Memory per (padded) voxel of a grid with its search: the grid's byte and GridAStar's 16-byte
// NodeState (grid_astar.h). The open and touched lists grow with the voxels a search reaches (up
// to 20 bytes more per voxel reached).
inline constexpr std::uint64_t kApproxBytesPerVoxel = 17;
// The default voxel limit (movingai --max-voxels): what fills half this machine's memory at
// kApproxBytesPerVoxel, at most kMaxVoxels.
std::uint64_t default_max_voxels();

class VoxelGrid {
 public:
  // A grid of `size` voxels (all > 0), every voxel free. Refuses more than `max_voxels` voxels,
  // and grids whose padded storage cannot be numbered with 32 bits.
  static Result<VoxelGrid> create(const NodeIndex& size, std::uint64_t max_voxels = kMaxVoxels);

  const NodeIndex& size() const { return size_; }
  std::uint64_t voxel_count() const { return std::uint64_t(size_.i) * size_.j * size_.k; }
  bool contains(const NodeIndex& v) const {
    return v.i >= 0 && v.j >= 0 && v.k >= 0 && v.i < size_.i && v.j < size_.j && v.k < size_.k;
  }
  // Outside the grid everything is blocked.
  bool blocked(const NodeIndex& v) const { return !contains(v) || cells_[padded_index(v)] != 0; }
  // Precondition: contains(v).
  void set_blocked(const NodeIndex& v, bool blocked) { cells_[padded_index(v)] = blocked ? 1 : 0; }
  std::uint64_t blocked_count() const;

  // The padded layout, for the search: x fastest, then y, then z, one voxel of margin per side.
  std::uint32_t padded_index(const NodeIndex& v) const {
    return std::uint32_t((std::uint64_t(v.k + 1) * padded_.j + std::uint64_t(v.j + 1)) * padded_.i +
                         std::uint64_t(v.i + 1));
  }
  NodeIndex unpadded_index(std::uint32_t padded) const {
    const std::uint32_t row = padded / std::uint32_t(padded_.i);
    return {int(padded - row * std::uint32_t(padded_.i)) - 1,
            int(row % std::uint32_t(padded_.j)) - 1, int(row / std::uint32_t(padded_.j)) - 1};
  }
  const NodeIndex& padded_size() const { return padded_; }
  std::uint64_t padded_count() const { return std::uint64_t(padded_.i) * padded_.j * padded_.k; }
  // 0 free, 1 blocked; padded_count() bytes.
  const std::uint8_t* padded_cells() const { return cells_.data(); }

 private:
  VoxelGrid(const NodeIndex& size, std::vector<std::uint8_t> cells);

  NodeIndex size_;
  NodeIndex padded_;
  std::vector<std::uint8_t> cells_;
};

// The 26 moves: integer steps (-1, 0, 1 per axis, not all 0), in a fixed order.
inline constexpr int kMoveCount = 26;
struct Move {
  int dx, dy, dz;
  std::uint8_t axes;  // bit 0 x, bit 1 y, bit 2 z: the axes the move changes
};
const std::array<Move, kMoveCount>& moves();

// Cost of a move by the set of axes it changes: the Euclidean length of the step, in metres for
// the project's lattice (|delta| with the lattice resolution), in voxel units for MovingAI
// (1, sqrt 2, sqrt 3). Only Euclidean tables exist, because the A* heuristic (the exact cost on
// an empty grid) relies on it.
class MoveCosts {
 public:
  static MoveCosts unit() { return euclidean(Vec3::Ones()); }
  // Precondition: every component of `resolution` > 0 and finite.
  static MoveCosts euclidean(const Vec3& resolution);

  // By axis mask (bit 0 x, bit 1 y, bit 2 z); index 0 is unused (0).
  double by_axes(std::uint8_t axes) const { return by_axes_[axes & 7u]; }
  double of(const Move& move) const { return by_axes_[move.axes & 7u]; }
  double smallest() const;
  // The cheapest path from `a` to `b` on an empty (unbounded) grid: with the per-axis step
  // counts sorted n1 >= n2 >= n3, n3 moves along all three axes, n2 - n3 along the two most
  // travelled axes and n1 - n2 along the most travelled one. An admissible and consistent A*
  // heuristic, exact without obstacles.
  double empty_grid_distance(const NodeIndex& a, const NodeIndex& b) const {
    return empty_grid_distance_of_steps(std::uint32_t(std::abs(a.i - b.i)),
                                        std::uint32_t(std::abs(a.j - b.j)),
                                        std::uint32_t(std::abs(a.k - b.k)));
  }
  // The same from the step counts per axis.
  double empty_grid_distance_of_steps(std::uint32_t nx, std::uint32_t ny, std::uint32_t nz) const {
    // Sorted by a sorting network on (count, axis bit) packed in one integer, with min and max
    // written as masks: A* calls this for every voxel it opens, and the order of the three
    // counts is close to random, so branches would mispredict.
    const auto min_max = [](std::uint64_t& low, std::uint64_t& high) {
      const std::uint64_t swap = (low ^ high) & (std::uint64_t{0} - std::uint64_t(high < low));
      low ^= swap;
      high ^= swap;
    };
    std::uint64_t a = std::uint64_t(nx) << 3 | 1u, b = std::uint64_t(ny) << 3 | 2u,
                  c = std::uint64_t(nz) << 3 | 4u;
    min_max(a, b);
    min_max(b, c);  // c: largest
    min_max(a, b);  // a: smallest, b: middle
    const auto n1 = std::int64_t(c >> 3), n2 = std::int64_t(b >> 3), n3 = std::int64_t(a >> 3);
    return double(n3) * by_axes_[7] + double(n2 - n3) * by_axes_[(c | b) & 7u] +
           double(n1 - n2) * by_axes_[c & 7u];
  }

 private:
  std::array<double, 8> by_axes_{};
};

// The project's lattice as a baseline grid: occupied nodes blocked, same (i, j, k) numbering.
Result<VoxelGrid> voxel_grid_from(const OccupancyMap& map);
// Resolution-scaled move costs of the lattice (metres).
inline MoveCosts lattice_move_costs(const LatticeGeometry& geometry) {
  return MoveCosts::euclidean(geometry.resolution);
}

}  // namespace corridor::baseline
