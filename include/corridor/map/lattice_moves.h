// The 26 moves of the lattice (paper section V.A): from a node to each of its neighbours that
// differ by -1, 0 or +1 in every index. One table, in one order (k slowest, then j, then i, each
// from -1 to +1), for every part of corridor that enumerates them: the planner's expansion and
// its cost-to-go, the edge evaluator's precomputed durations, the replan's drift bound and the
// simulator's shortest safe path. The order is part of what makes plans reproducible: ties
// between moves are broken by it.
#pragma once

#include <array>
#include <cstddef>

#include "corridor/core/types.h"
#include "corridor/map/lattice.h"

namespace corridor {

inline constexpr std::size_t kLatticeMoveCount = 26;

// The index offsets (di, dj, dk) of the 26 moves, in the order above.
inline constexpr std::array<NodeIndex, kLatticeMoveCount> kLatticeMoveOffsets = [] {
  std::array<NodeIndex, kLatticeMoveCount> offsets{};
  std::size_t m = 0;
  for (int dk = -1; dk <= 1; ++dk) {
    for (int dj = -1; dj <= 1; ++dj) {
      for (int di = -1; di <= 1; ++di) {
        if (di == 0 && dj == 0 && dk == 0) continue;
        offsets[m++] = NodeIndex{di, dj, dk};
      }
    }
  }
  return offsets;
}();

// The move's displacement in metres: (di dx, dj dy, dk dz).
inline Vec3 move_displacement_m(const LatticeGeometry& g, const NodeIndex& offset) {
  return Vec3(offset.i * g.resolution.x(), offset.j * g.resolution.y(),
              offset.k * g.resolution.z());
}

// The node `offset` away from `a` (it may lie outside the lattice: check with contains()).
constexpr NodeIndex moved(const NodeIndex& a, const NodeIndex& offset) {
  return {a.i + offset.i, a.j + offset.j, a.k + offset.k};
}

}  // namespace corridor
