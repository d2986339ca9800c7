// Whether a shell bounds a volume along vertical lines (cityjson.h, "Closed shells").
#pragma once

#include <vector>

#include "corridor/city/city_model.h"

namespace corridor::city::detail {

struct ShellClosure {
  double outline_length_m = 0.0;    // total xy length of the shell's edges (split at T-junctions)
  double unmatched_length_m = 0.0;  // of it, edges covered an odd number of times
  bool has_floor = false;           // a non-vertical surface lies within 1 cm of the lowest vertex
  bool has_walls = false;           // some surface is (close to) vertical
  double unmatched_fraction() const {
    return outline_length_m > 0.0 ? unmatched_length_m / outline_length_m : 1.0;
  }
};

// `surfaces` are the surfaces of one shell.
ShellClosure check_shell(const std::vector<CitySurface>& surfaces);

// Newell normal of a ring (twice the vector area); zero for a degenerate ring.
Vec3 newell_normal(const std::vector<Vec3>& ring);

}  // namespace corridor::city::detail
