// Private: how messages name nodes and positions, so that every message reads the same.
#pragma once

#include <cstdio>
#include <string>

#include "corridor/core/text.h"
#include "corridor/core/types.h"

namespace corridor::internal {

inline std::string format_index(const NodeIndex& n) {
  return "(" + std::to_string(n.i) + "," + std::to_string(n.j) + "," + std::to_string(n.k) + ")";
}

inline std::string format_position(const Vec3& p) {
  char buffer[96];
  std::snprintf(buffer, sizeof buffer, "(%.1f, %.1f, %.1f) m", p.x(), p.y(), p.z());
  return buffer;
}

inline std::string format_number(double value, int decimals = 1) {
  return fixed_decimals(value, decimals);
}

// A probability in three significant digits (risk limits and bounds).
inline std::string format_probability(double p) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3g", p);
  return buffer;
}

}  // namespace corridor::internal
