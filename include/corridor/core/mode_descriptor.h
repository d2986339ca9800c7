// What the registry knows of each navigation and guidance mode besides its name
// (docs/extending.md): its drawing style, what its measurement model reads from the edge, and its
// own scenario parameters with their accepted ranges.
//
// A navigation mode is one line of CORRIDOR_NAVIGATION_MODES (core/modes.h) and a folder
// src/modes/<name>/ with one file per layer it extends:
//   descriptor.cc   (core)          this descriptor: corridor::modes::<name>::descriptor()
//   measurement.cc  (navigation)    make_measurement_model: how it corrects the INS
//   availability.cc (availability)  make_availability_rule: where it can be used, per node
//   sensor.cc       (simulation)    make_sensor: what the simulated vehicle measures
// The layers resolve the hooks into dense per-id tables once (at construction of a filter, a
// propagator, a simulator, the availability maps): the search never looks a mode up by name.
//
// Thread safety: descriptors are immutable static data.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "corridor/core/modes.h"

namespace corridor {

// One number of a mode's own, read from the scenario as `<section>.<key>` (docs/formats.md);
// the reader enforces the range and writes the value into the section's ModeParameterValues.
struct ModeParameter {
  enum class Section : std::uint8_t { kNoise, kAvailability };
  Section section = Section::kNoise;
  std::string_view key;  // e.g. "vio_drift_percent": prefixed with the mode's name
  double default_value = 0.0;
  double min = 0.0;
  double max = 0.0;
  bool min_open = false;  // (min, ...] rather than [min, ...]
  bool max_open = false;
  std::string_view range_text;  // "in (0, 100] (%)": the reader's message and the range table
};

struct NavigationModeDescriptor {
  std::string_view label;              // legends and reports: "VIO/INS"
  std::array<std::uint8_t, 3> colour;  // figure and viewer line colour, sRGB
  std::string_view kml_colour;         // KML line colour, aabbggrr
  // What the mode's measurement model reads from a sub-step beyond position and velocity: the
  // height above the terrain (SubStep::height_above_terrain) and the landmarks seen from the
  // edge's end node (SubStep::landmarks). The execution model fills only what some mode reads.
  bool reads_height_above_terrain = false;
  bool reads_landmarks = false;
  // Availability panel of the availability figure: its title and its rule in one line; empty
  // when the mode is available everywhere (INS-only) and has no panel.
  std::string_view availability_title;
  std::string_view availability_rule;
  std::span<const ModeParameter> parameters;
};

// One field of a guidance reference in the plan file: the member `key` of the node's
// `plan_key` object holds values [offset, offset + count) of the reference (GuidanceReference):
// a number when count is 1, a list of `count` numbers otherwise. A field that is not required may
// be absent from a file; its values are then 0.
struct GuidanceReferenceField {
  std::string_view key;  // "normal"
  std::uint8_t offset = 0;
  std::uint8_t count = 1;
  bool required = true;
};

// A guidance mode is one line of CORRIDOR_GUIDANCE_MODES (core/modes.h) and a folder
// src/modes/<name>/ with one file per layer it extends:
//   descriptor.cc   (core)          this descriptor: corridor::modes::<name>::descriptor()
//   closed_loop.cc  (guidance)      make_guidance_model: its closed loop (guidance_model.h)
//   availability.cc (availability)  edge_reference: where it can be flown, per edge, and with
//                                   which reference (availability/availability_maps.h)
//   simulated_guidance.cc (simulation)  make_simulated_guidance: how the simulated vehicle flies
//                                   it (simulation/simulated_guidance.h)
struct GuidanceModeDescriptor {
  std::string_view label;        // "waypoint tracking guidance"
  std::string_view short_label;  // table columns ("ins / wp" in simulation reports): "wp"
  // Whether the mode needs a per-edge reference (GuidanceReference): its availability hook is
  // then asked once per edge, and an edge without a reference cannot be flown in this mode.
  // Without one the mode is available wherever the navigation is, with no reference.
  bool needs_edge_reference = false;
  // Whether the closed loop reads the navigation estimate (ClosedLoopStep::reads_estimate). A
  // referenced mode that does not has its E-only runs cached per reference by the propagator.
  bool reads_estimate = true;
  // How many leading values of the reference the closed loop reads (the cache key).
  std::uint8_t loop_value_count = 0;
  // What is missing when an edge has no reference: "no wall to follow" (path-check messages).
  std::string_view unavailable_text;
  // The plan node's member holding the reference ("wall", docs/formats.md) and its fields in
  // the order they are written; empty for a mode without a reference.
  std::string_view plan_key;
  std::span<const GuidanceReferenceField> plan_fields;
};

const NavigationModeDescriptor& descriptor(NavigationMode mode);
const GuidanceModeDescriptor& descriptor(GuidanceMode mode);

// Values of the modes' own parameters of one scenario section, by mode id and parameter index
// (the order of the descriptor's `parameters` of that section).
class ModeParameterValues {
 public:
  ModeParameterValues() = default;
  // The defaults of every registered mode's parameters of `section`.
  static ModeParameterValues defaults(ModeParameter::Section section);

  double value(NavigationMode mode, std::size_t index) const {
    return values_[std::size_t(mode)][index];
  }
  void set(NavigationMode mode, std::size_t index, double v) {
    values_[std::size_t(mode)][index] = v;
  }
  std::size_t size(NavigationMode mode) const { return values_[std::size_t(mode)].size(); }

 private:
  std::array<std::vector<double>, kNavigationModeCount> values_;
};

// The parameters of `mode` that belong to `section`, in their value order.
std::vector<const ModeParameter*> section_parameters(NavigationMode mode,
                                                     ModeParameter::Section section);

}  // namespace corridor
