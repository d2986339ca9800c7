// Private to the search: the 26 moves of the lattice (paper section V.A, map/lattice_moves.h),
// each with its offset, its displacement in metres and its cost with the safety ellipsoid S
// alone, the floor of its cost under any belief (every augmented ellipsoid contains S).
#pragma once

#include <array>
#include <optional>

#include "corridor/availability/availability_maps.h"
#include "corridor/core/guidance_reference.h"
#include "corridor/core/modes.h"
#include "corridor/map/lattice.h"
#include "corridor/map/lattice_moves.h"
#include "corridor/safety/cost.h"

namespace corridor::internal {

struct LatticeMove {
  NodeIndex offset;  // kLatticeMoveOffsets[m]
  Vec3 delta_m;
  double length_m;
  double min_cost;
};

inline std::array<LatticeMove, kLatticeMoveCount> lattice_moves(const LatticeGeometry& g,
                                                                const CostObjective& cost,
                                                                const Mat3& S) {
  std::array<LatticeMove, kLatticeMoveCount> moves{};
  for (std::size_t m = 0; m < kLatticeMoveCount; ++m) {
    const NodeIndex& d = kLatticeMoveOffsets[m];
    const Vec3 delta = move_displacement_m(g, d);
    moves[m] = {d, delta, delta.norm(), cost.edge_cost(Vec3::Zero(), S, delta, S)};
  }
  return moves;
}

// The node a move leads to, or nullopt outside the lattice.
inline std::optional<NodeId> neighbour(const LatticeGeometry& g, const NodeIndex& a,
                                       const LatticeMove& move) {
  const NodeIndex b = moved(a, move.offset);
  if (!g.contains(b)) return std::nullopt;
  return g.id(b);
}

// Calls visit(m, nb) for each move m from node `a` that stays in the lattice, in move order: the
// one loop over the 26 moves of the planner's expansion, its reachability check and the
// cost-to-go table.
template <class Visit>
inline void for_each_neighbour(const LatticeGeometry& g, const NodeIndex& a,
                               const std::array<LatticeMove, kLatticeMoveCount>& moves,
                               Visit&& visit) {
  for (int m = 0; m < int(kLatticeMoveCount); ++m) {
    if (const std::optional<NodeId> nb = neighbour(g, a, moves[std::size_t(m)])) visit(m, *nb);
  }
}

// The guidance references of the move from `from_m` into node `to`, looked up once per guidance
// mode and only when a state of that mode is relaxed (the lookup walks the wall map). The
// direction is formed exactly as the path evaluator forms it, so both see the same reference.
class MoveReferences {
 public:
  MoveReferences(const AvailabilityMaps& availability, const LatticeGeometry& g, const Vec3& from_m,
                 NodeId to)
      : availability_(availability), g_(g), from_m_(from_m), to_(to) {}

  // Null when `guidance` needs a reference (`needs_reference`) and the move has none; otherwise
  // the reference to propagate with (empty for a mode that needs none).
  const std::optional<GuidanceReference>* find(GuidanceMode guidance, bool needs_reference) {
    std::optional<GuidanceReference>& reference = references_[std::size_t(guidance)];
    if (!needs_reference) return &reference;
    if ((looked_up_ & bit(guidance)) == 0) {
      reference =
          availability_.edge_reference(guidance, to_, (g_.position(to_) - from_m_).normalized());
      looked_up_ |= bit(guidance);
    }
    return reference ? &reference : nullptr;
  }

 private:
  const AvailabilityMaps& availability_;
  const LatticeGeometry& g_;
  Vec3 from_m_;
  NodeId to_;
  std::array<std::optional<GuidanceReference>, kGuidanceModeCount> references_{};
  unsigned looked_up_ = 0;  // bit per guidance mode
};

}  // namespace corridor::internal
