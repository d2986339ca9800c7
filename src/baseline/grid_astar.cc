#include "corridor/baseline/grid_astar.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <utility>

namespace corridor::baseline {
namespace {

// Rounds x >= 0 to an integer (exactly below 2^52, monotonically above): adding and removing 2^52
// leaves no fraction bits, and IEEE arithmetic (no -ffast-math) keeps the compiler from folding
// it. Cheaper than std::nearbyint without SSE4.1, and non-decreasing in x, which is all the open
// list's order needs.
inline double round_key(double x) {
  constexpr double kShift = 0x1p52;
  return (x + kShift) - kShift;
}

}  // namespace

GridAStar::GridAStar(VoxelGrid grid, const MoveCosts& costs)
    : grid_(std::move(grid)), costs_(costs) {
  const NodeIndex& padded = grid_.padded_size();
  const std::int64_t stride_y = padded.i;
  const std::int64_t stride_z = std::int64_t(padded.i) * padded.j;
  const auto& table = moves();
  for (int d = 0; d < kMoveCount; ++d) {
    const Move& move = table[std::size_t(d)];
    offsets_[std::size_t(d)] = move.dx + move.dy * stride_y + move.dz * stride_z;
    move_costs_[std::size_t(d)] = costs_.of(move);
    // The box spanned by the move's two voxels holds exactly the targets of the moves that take,
    // on every axis, either no step or the same step.
    std::uint32_t mask = 0;
    for (int m = 0; m < kMoveCount; ++m) {
      const Move& other = table[std::size_t(m)];
      const bool inside = (other.dx == 0 || other.dx == move.dx) &&
                          (other.dy == 0 || other.dy == move.dy) &&
                          (other.dz == 0 || other.dz == move.dz);
      if (inside) mask |= std::uint32_t{1} << m;
    }
    box_masks_[std::size_t(d)] = mask;
    std::uint32_t covered = 0;
    for (int e = 0; e < kMoveCount; ++e) {
      const Move& next = table[std::size_t(e)];
      const int sx = move.dx + next.dx, sy = move.dy + next.dy, sz = move.dz + next.dz;
      if (std::abs(sx) <= 1 && std::abs(sy) <= 1 && std::abs(sz) <= 1) {
        covered |= std::uint32_t{1} << e;  // the parent itself when the sum is 0
      }
    }
    covered_by_parent_[std::size_t(d)] = covered;
  }
  // Keys resolve f to 2^-30 of the cheapest move: far below any difference between two distinct
  // path costs that matters, far above the rounding noise of sums of move costs.
  key_scale_ = std::ldexp(1.0, 30) / costs_.smallest();

  // Which moves each voxel allows is a property of the grid: computed once, not per expansion.
  const std::uint64_t count = grid_.padded_count();
  state_.assign(count, NodeState{0.0, 0, 0});
  const std::uint8_t* cells = grid_.padded_cells();
  const NodeIndex& size = grid_.size();
  for (int k = 0; k < size.k; ++k) {
    for (int j = 0; j < size.j; ++j) {
      for (int i = 0; i < size.i; ++i) {
        const std::uint32_t node = grid_.padded_index({i, j, k});
        if (cells[node] != 0) continue;  // blocked: no moves, never opened
        std::uint32_t free_mask = 0;
        for (int d = 0; d < kMoveCount; ++d) {
          free_mask |= std::uint32_t(cells[std::int64_t(node) + offsets_[std::size_t(d)]] == 0)
                       << d;
        }
        std::uint32_t allowed = kMoveBits;  // in open space, the common case, all moves are
        if (free_mask != kMoveBits) {
          allowed = 0;
          for (int d = 0; d < kMoveCount; ++d) {
            const std::uint32_t box = box_masks_[std::size_t(d)];
            allowed |= std::uint32_t((free_mask & box) == box) << d;
          }
        }
        state_[node].mark = allowed;
      }
    }
  }
}

void GridAStar::begin_search() {
  for (std::uint32_t node : touched_) state_[node].mark &= kMoveBits;
  touched_.clear();
  open_.clear();
}

// The open list is an indexed 4-ary min-heap on (key, -g): the entry to expand first at the top,
// each open voxel once (its slot in the voxel's record), so that a cheaper way to an open voxel
// moves its entry up instead of adding a duplicate (on 26-connected grids that halves the pops).
// Four children per node halve the depth; which child is best is close to a coin flip, so it is
// chosen by a branch-free tournament, and a pop first moves the hole to the bottom along the best
// children and then lifts the last entry from there (Floyd's variant: the lift is short because
// the last entry is a large one).
namespace {
constexpr std::size_t kArity = 4;
template <class Entry>
inline bool before(const Entry& a, const Entry& b) {
  return (a.key < b.key) | ((a.key == b.key) & (a.g > b.g));
}
}  // namespace

void GridAStar::push(const OpenEntry& entry) {
  open_.emplace_back();
  sift_up(open_.size() - 1, entry);
}

void GridAStar::sift_up(std::size_t hole, const OpenEntry& entry) {
  OpenEntry* heap = open_.data();
  NodeState* state = state_.data();
  while (hole > 0) {
    const std::size_t parent = (hole - 1) / kArity;
    if (!before(entry, heap[parent])) break;
    heap[hole] = heap[parent];
    state[heap[hole].node].slot = std::uint32_t(hole);
    hole = parent;
  }
  heap[hole] = entry;
  state[entry.node].slot = std::uint32_t(hole);
}

std::uint32_t GridAStar::pop() {
  OpenEntry* heap = open_.data();
  NodeState* state = state_.data();
  const std::uint32_t top = heap[0].node;
  const OpenEntry last = heap[open_.size() - 1];
  open_.pop_back();
  const std::size_t size = open_.size();
  if (size == 0) return top;
  std::size_t hole = 0;
  for (std::size_t first = 1; first < size; first = kArity * hole + 1) {
    std::size_t best;
    if (first + 3 < size) {
      // A tournament of the four children, without branches.
      const std::size_t a = first + std::size_t(before(heap[first + 1], heap[first]));
      const std::size_t b = first + 2 + std::size_t(before(heap[first + 3], heap[first + 2]));
      best = a ^ ((a ^ b) & (std::size_t{0} - std::size_t(before(heap[b], heap[a]))));
    } else {
      best = first;
      for (std::size_t child = first + 1; child < size; ++child) {
        if (before(heap[child], heap[best])) best = child;
      }
    }
    heap[hole] = heap[best];
    state[heap[hole].node].slot = std::uint32_t(hole);
    hole = best;
  }
  sift_up(hole, last);
  return top;
}

GridSearchResult GridAStar::search(const NodeIndex& start, const NodeIndex& goal,
                                   const GridSearchOptions& options) {
  GridSearchResult result;
  if (grid_.blocked(start) || grid_.blocked(goal)) {
    result.status = GridSearchStatus::kInvalidEndpoint;
    return result;
  }
  begin_search();
  NodeState* state = state_.data();
  const auto& table = moves();

  // Coordinates below are padded ones (in-grid voxels from 1), only differences matter.
  const std::uint32_t stride_y = std::uint32_t(grid_.padded_size().i);
  const std::uint32_t rows = std::uint32_t(grid_.padded_size().j);
  const int goal_x = goal.i + 1, goal_y = goal.j + 1, goal_z = goal.k + 1;
  const std::uint32_t start_node = grid_.padded_index(start);
  const std::uint32_t goal_node = grid_.padded_index(goal);

  state[start_node].g = 0.0;
  state[start_node].mark |= kOpenAtStart << kStateShift;
  touched_.push_back(start_node);
  push({round_key(costs_.empty_grid_distance(start, goal) * key_scale_), 0.0f, start_node});
  result.generated = 1;

  while (!open_.empty()) {
    const std::uint32_t node = pop();
    const std::uint32_t reached_by = (state[node].mark >> kStateShift) - 1;  // move, if < 26
    state[node].mark |= kClosedState << kStateShift;
    ++result.expanded;
    if (node == goal_node) {
      result.status = GridSearchStatus::kFound;
      result.cost = state[node].g;
      break;
    }
    if (options.max_expansions != 0 && result.expanded >= options.max_expansions) {
      result.status = GridSearchStatus::kBudgetExceeded;
      return result;
    }
    const double g = state[node].g;

    std::uint32_t allowed = state[node].mark & kMoveBits;
    // The parent p, expanded before this voxel, relaxed each of its neighbours q, so
    // g(q) <= g(p) + |q - p| < g(p) + |n - p| + |q - n| = g(n) + |q - n| (strict: q, p and n are
    // not in line): through n, q cannot get cheaper, and skipping it changes nothing. That holds
    // for every q when all of p's moves are allowed, the common case in open space.
    if (reached_by < std::uint32_t(kMoveCount)) {
      const auto parent = std::uint32_t(std::int64_t(node) - offsets_[reached_by]);
      if ((state[parent].mark & kMoveBits) == kMoveBits) allowed &= ~covered_by_parent_[reached_by];
    }
    if (allowed == 0) continue;

    const std::uint32_t row = node / stride_y;
    const int x = int(node - row * stride_y);
    const int y = int(row % rows);
    const int z = int(row / rows);
    // Whether a neighbour is closed, new or improved is close to a coin flip per neighbour, so
    // the masks are built without branches and only their bits are then visited.
    std::uint32_t fresh = 0, better = 0;
    for (std::uint32_t todo = allowed; todo != 0; todo &= todo - 1) {
      const int d = std::countr_zero(todo);
      const auto next = std::uint32_t(std::int64_t(node) + offsets_[std::size_t(d)]);
      const std::uint32_t status = state[next].mark >> kStateShift;
      const bool is_new = status == 0;
      const bool is_open = (status != 0) & (status != kClosedState);
      const bool cheaper = g + move_costs_[std::size_t(d)] < state[next].g;
      fresh |= std::uint32_t(is_new) << d;
      better |= std::uint32_t(is_open & cheaper) << d;
    }
    for (std::uint32_t todo = fresh | better; todo != 0; todo &= todo - 1) {
      const int d = std::countr_zero(todo);
      const auto next = std::uint32_t(std::int64_t(node) + offsets_[std::size_t(d)]);
      const double next_g = g + move_costs_[std::size_t(d)];
      state[next].g = next_g;
      state[next].mark = (state[next].mark & kMoveBits) | std::uint32_t(d + 1) << kStateShift;
      const Move& move = table[std::size_t(d)];
      const double h =
          costs_.empty_grid_distance_of_steps(std::uint32_t(std::abs(x + move.dx - goal_x)),
                                              std::uint32_t(std::abs(y + move.dy - goal_y)),
                                              std::uint32_t(std::abs(z + move.dz - goal_z)));
      const OpenEntry entry{round_key((next_g + h) * key_scale_), float(next_g), next};
      if (better & (std::uint32_t{1} << d)) {
        sift_up(state[next].slot, entry);
      } else {
        touched_.push_back(next);
        push(entry);
        ++result.generated;
      }
    }
  }
  if (result.status != GridSearchStatus::kFound) {
    result.status = GridSearchStatus::kNoPath;
    return result;
  }
  if (options.record_path) reconstruct_path(start_node, goal_node, result.path);
  return result;
}

void GridAStar::reconstruct_path(std::uint32_t start_node, std::uint32_t goal_node,
                                 std::vector<NodeIndex>& path) const {
  // No parent pointers are kept: every closed voxel but the start has a closed predecessor whose
  // final g plus the move's cost is, bit for bit, its own g (that sum is how its g was set), so
  // walking down such predecessors retraces a cheapest path.
  for (std::uint32_t node = goal_node; node != start_node;) {
    path.push_back(grid_.unpadded_index(node));
    const double g = state_[node].g;
    bool stepped = false;
    for (int d = 0; d < kMoveCount && !stepped; ++d) {
      const auto previous = std::uint32_t(std::int64_t(node) - offsets_[std::size_t(d)]);
      if ((state_[previous].mark >> kStateShift) == kClosedState &&
          state_[previous].g + move_costs_[std::size_t(d)] == g &&
          (state_[previous].mark & (std::uint32_t{1} << d)) != 0) {
        node = previous;
        stepped = true;
      }
    }
    if (!stepped) {  // unreachable by the argument above; never return a broken path
      path.clear();
      return;
    }
  }
  path.push_back(grid_.unpadded_index(start_node));
  std::reverse(path.begin(), path.end());
}

}  // namespace corridor::baseline
