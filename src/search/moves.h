// Private to the search: the 26 moves of the lattice (paper section V.A), each with its offset,
// its displacement in metres and its cost with the safety ellipsoid S alone, the floor of its
// cost under any belief (every augmented ellipsoid contains S).
#pragma once

#include <array>
#include <optional>

#include "corridor/map/lattice.h"
#include "corridor/safety/cost.h"

namespace corridor::internal {

struct LatticeMove {
  int di, dj, dk;
  Vec3 delta_m;
  double length_m;
  double min_cost;
};

inline std::array<LatticeMove, 26> lattice_moves(const LatticeGeometry& g,
                                                 const CostObjective& cost, const Mat3& S) {
  std::array<LatticeMove, 26> moves{};
  int m = 0;
  for (int dk = -1; dk <= 1; ++dk) {
    for (int dj = -1; dj <= 1; ++dj) {
      for (int di = -1; di <= 1; ++di) {
        if (di == 0 && dj == 0 && dk == 0) continue;
        const Vec3 delta(di * g.resolution.x(), dj * g.resolution.y(), dk * g.resolution.z());
        moves[std::size_t(m++)] = {di, dj, dk, delta, delta.norm(),
                                   cost.edge_cost(Vec3::Zero(), S, delta, S)};
      }
    }
  }
  return moves;
}

// The node a move leads to, or nullopt outside the lattice.
inline std::optional<NodeId> neighbour(const LatticeGeometry& g, const NodeIndex& a,
                                       const LatticeMove& move) {
  const NodeIndex b{a.i + move.di, a.j + move.dj, a.k + move.dk};
  if (!g.contains(b)) return std::nullopt;
  return g.id(b);
}

// Calls visit(m, nb) for each move m from node `a` that stays in the lattice, in move order: the
// one loop over the 26 moves of the planner's expansion, its reachability check and the
// cost-to-go table.
template <class Visit>
inline void for_each_neighbour(const LatticeGeometry& g, const NodeIndex& a,
                               const std::array<LatticeMove, 26>& moves, Visit&& visit) {
  for (int m = 0; m < 26; ++m) {
    if (const std::optional<NodeId> nb = neighbour(g, a, moves[std::size_t(m)])) visit(m, *nb);
  }
}

}  // namespace corridor::internal
