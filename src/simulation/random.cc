#include "corridor/simulation/random.h"

#include <cmath>
#include <numbers>

namespace corridor {

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

std::uint64_t run_seed(std::uint64_t seed, std::uint64_t run) {
  // Hashing the seed first keeps (seed, run) and (seed + 1, run - 1) apart.
  return splitmix64(splitmix64(seed) + run);
}

double RunRandom::uniform() {
  constexpr double kScale = 1.0 / 9007199254740992.0;  // 2^-53
  return double((engine_() >> 11) + 1) * kScale;
}

double RunRandom::normal() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  const double radius = std::sqrt(-2.0 * std::log(uniform()));
  const double angle = 2.0 * std::numbers::pi * uniform();
  spare_ = radius * std::sin(angle);
  has_spare_ = true;
  return radius * std::cos(angle);
}

Vec6 RunRandom::normal6() {
  Vec6 v;
  for (int k = 0; k < 6; ++k) v(k) = normal();
  return v;
}

}  // namespace corridor
