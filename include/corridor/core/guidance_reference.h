// The per-edge reference of a guidance mode, as an opaque value (paper section IV,
// docs/extending.md "A guidance mode").
//
// Some guidance laws fly relative to something the map offers edge by edge: wall following
// tracks a building face (paper section IV.B). The availability layer answers, for an edge
// arriving at a node with a direction, whether the mode can be flown there and with which
// reference; the closed loop (guidance layer), the simulated vehicle and the mode's plan-file
// fields read that reference back. Everything between them (the search, the path evaluator, the
// smoother, plan nodes, the plan reader and writer) carries it without knowing what it is.
//
// A reference is a small inline value, not an index into a table: plans outlive the availability
// maps that made them (a plan file is read without a map, replanning edits the maps), so a plan
// node must hold its reference itself. It is trivially copyable, has no heap memory and compares
// value by value (==), so copying it per edge costs what copying three `Vec3`s does.
//
// Contract for a mode that defines one (its `values` layout is the mode's own, written in the
// mode's header, e.g. core/wall.h):
//  - frames and units: vectors in the map frame (x east, y north, z up), lengths in metres,
//    angles in radians; the plan file writes the values as they are (no conversion);
//  - only the mode's own code builds one (its availability hook, or the plan reader through the
//    mode's declared plan-file fields, core/mode_descriptor.h) and only it interprets the values;
//  - the values the closed loop reads come first: the descriptor's `loop_value_count` says how
//    many, and two edges whose references agree on them (and on velocity and sub-step) have the
//    same closed loop (the propagator caches it on that key);
//  - a reference is immutable once built; sharing it between threads is safe.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <span>
#include <type_traits>

#include "corridor/core/modes.h"

namespace corridor {

class GuidanceReference {
 public:
  static constexpr std::size_t kCapacity = 8;  // values a mode may use

  GuidanceReference() = default;
  // Precondition: values.size() <= kCapacity (more are dropped).
  GuidanceReference(GuidanceMode mode, std::span<const double> values)
      : mode_(mode), count_(std::uint8_t(std::min(values.size(), kCapacity))) {
    std::copy_n(values.begin(), count_, values_.begin());
  }

  // The mode that made the reference (whose code alone reads the values).
  GuidanceMode mode() const { return mode_; }
  std::span<const double> values() const { return {values_.data(), count_}; }
  // The value at `index`, 0 past the end (a plan file may omit an optional field).
  double value(std::size_t index) const { return index < count_ ? values_[index] : 0.0; }

  bool operator==(const GuidanceReference& other) const {
    return mode_ == other.mode_ && count_ == other.count_ &&
           std::equal(values_.begin(), values_.begin() + count_, other.values_.begin());
  }

 private:
  std::array<double, kCapacity> values_{};
  GuidanceMode mode_ = GuidanceMode::kWaypoint;
  std::uint8_t count_ = 0;
};

static_assert(std::is_trivially_copyable_v<GuidanceReference>);

}  // namespace corridor
