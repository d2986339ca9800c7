// Random streams of the Monte Carlo simulation: one independent, reproducible stream per run.
//
// A run's stream is a std::mt19937_64 seeded with splitmix64(splitmix64(seed) + run), so it
// depends only on (seed, run index): never on the thread that flies the run or on the order in
// which runs are flown. Normal draws use our own Box-Muller transform instead of
// std::normal_distribution, whose algorithm the standard leaves to the library, so that the same
// seed gives the same numbers with any standard library.
#pragma once

#include <cstdint>
#include <random>

#include "corridor/core/types.h"

namespace corridor {

// The splitmix64 finalizer (Steele, Lea, Flood 2014): a bijection of 64-bit words that spreads
// every input bit over the output.
std::uint64_t splitmix64(std::uint64_t x);

// The seed of run `run` of a simulation seeded with `seed`. Distinct runs get distinct seeds
// (splitmix64 is a bijection).
std::uint64_t run_seed(std::uint64_t seed, std::uint64_t run);

class RunRandom {
 public:
  RunRandom(std::uint64_t seed, std::uint64_t run) : engine_(run_seed(seed, run)) {}

  // Uniform on (0, 1]: the top 53 bits of one engine output, never 0 (Box-Muller takes its log).
  double uniform();
  // Standard normal by the Box-Muller transform; the second value of each pair is kept for the
  // next call.
  double normal();
  Vec3 normal3() { return {normal(), normal(), normal()}; }
  Vec6 normal6();

 private:
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace corridor
