// Scenarios built in code for tests: small, fast, and with answers known by construction.
#pragma once

#include <random>

#include "corridor/io/scenario.h"

namespace corridor::testing {

// A flat, empty world: `size` nodes at `resolution`, origin at 0, flat ground at z = 0.
inline Scenario empty_scenario(const NodeIndex& size, const Vec3& resolution) {
  Scenario s;
  s.name = "test";
  s.source = "<test>";
  s.lattice.origin = Vec3::Zero();
  s.lattice.resolution = resolution;
  s.lattice.size = size;
  s.terrain_elevation = 0.0;
  return s;
}

// No uncertainty at all: P and E stay zero, so the augmented ellipsoid is S everywhere.
inline void remove_uncertainty(Scenario& s) {
  s.vehicle.initial_position_std = Vec3::Zero();
  s.vehicle.initial_velocity_std = Vec3::Zero();
  s.navigation.accel_std = 0.0;
}

// Random single-node obstacles ("other", so no walls) with the given density, seeded.
inline void add_random_obstacles(Scenario& s, double density, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const LatticeGeometry& g = s.lattice;
  for (int k = 1; k < g.size.k; ++k) {
    for (int j = 0; j < g.size.j; ++j) {
      for (int i = 0; i < g.size.i; ++i) {
        if (u(rng) >= density) continue;
        const Vec3 p = g.position(NodeIndex{i, j, k});
        s.boxes.push_back({p, p, Label::kOther});
      }
    }
  }
}

// The benchmark frame of the paper with a canyon: two 39 m buildings whose inner faces are 22 m
// apart leave a passage along y from y = 20 to y = 80, GPS-denied at the flight level
// (sky view 2 atan(24 / 54) = 48 deg at z = 12), closed above by the top of the map.
inline Scenario canyon_scenario() {
  Scenario s = empty_scenario({101, 101, 14}, Vec3(2, 2, 3));
  s.name = "test-canyon";
  s.lattice.origin = Vec3(-100, -50, 0);
  s.boxes.push_back({Vec3(-60, 20, 0), Vec3(-12, 80, 39), Label::kBuilding});
  s.boxes.push_back({Vec3(12, 20, 0), Vec3(60, 80, 39), Label::kBuilding});
  s.start = Vec3(0, 0, 12);
  s.goal = Vec3(0, 100, 12);
  return s;
}

}  // namespace corridor::testing
