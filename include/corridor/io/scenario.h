// Reading a scenario file (docs/formats.md, "Scenario files"): YAML text to a validated
// corridor::Scenario (corridor/problem/scenario.h).
//
// The reader refuses anything it does not understand with one message naming the file, the key
// and its line, and what was expected; it never plans on a guess.
//
// Keys beyond the formats' example (all optional):
//   description: "..."            free text: what the scenario is meant to show
//   terrain: none                 no terrain at all (the default is flat ground at elevation 0)
//   noise:
//     bias_walk_std: 0.6          m/s^2/sqrt(s), acceleration-bias random walk (bias state only)
//   guidance:
//     process_std: 0              m/s^2, guidance process noise, Qg = process_std^2 I
//   filter:
//     bias_state: false           estimate the acceleration bias (9-state filter)
//     initial_bias_std: 0         m/s^2, prior standard deviation of the bias (bias state only)
//     substep_s: 0.1              s, longest integration sub-step h_max
//     gps_period_substeps: 5      GPS corrects every this many sub-steps
// Accepted values: corridor/problem/parameter_ranges.h and `validate` (problem/scenario.h); at
// most ScenarioLimits::max_nodes nodes. No NaN or infinity anywhere; quoted numbers are text,
// not numbers; unknown and repeated keys are refused at every level.
// `obstacles: [{occupancy: file}]` (occupancy files) is refused: this version reads box
// obstacles only.
#pragma once

#include <cstddef>
#include <string>

#include "corridor/core/files.h"
#include "corridor/core/result.h"
#include "corridor/core/stop.h"
#include "corridor/problem/scenario.h"

namespace corridor {

struct ScenarioLimits {
  std::size_t max_nodes = 200'000'000;  // refuse larger lattices (memory), see --max-nodes
  // Refuse larger files unread. yaml-cpp needs about 0.6 s per MB and 120 bytes of memory per
  // byte of YAML (measured: 1.6 MB of landmark lists, 1 s and 195 MB), so 16 MiB bounds a
  // hostile file to ~10 s and ~2 GB while leaving room for 100,000 box obstacles.
  std::size_t max_file_bytes = std::size_t(16) << 20;
  // Refuse YAML nested deeper than this before yaml-cpp sees it (its node builder recurses per
  // level); a scenario needs about 5.
  int max_nesting_depth = 64;
  // Inputs that make the set-up large are refused before it starts (issue 12), each with a
  // message naming the key: a file small on disk can still hold millions of values (one long
  // flow list) or of list items (YAML aliases repeat a list or a box without repeating bytes).
  // yaml-cpp holds ~500 bytes per value: 2,000,000 values bound its memory to ~1 GB.
  std::size_t max_yaml_values = 2'000'000;
  std::size_t max_obstacles = 100'000;
  std::size_t max_landmarks = 100'000;
  // Node visits of the boxes when the map is labelled (each box's nodes inside the lattice):
  // a million aliases of a full-map box would label the map a million times.
  double max_box_node_visits = 2e9;
  // Node x landmark pairs the landmark-visibility map tests (a view check each, a ray through
  // the lattice for those in view; ~25 ns a pair measured), and the lists it keeps.
  double max_landmark_pairs = 4e8;
  // Polled while a city map is voxelized or resampled; when it stops the run, load_scenario
  // fails with kBudgetExceeded and the condition's message (the file named).
  const StopCondition* stop = nullptr;
};

// Reads and validates a scenario file.
Result<Scenario> load_scenario(const std::string& path, const ScenarioLimits& limits = {});
// The same from text; `source` names it in messages.
Result<Scenario> parse_scenario(const std::string& yaml_text, const std::string& source,
                                const ScenarioLimits& limits = {});

}  // namespace corridor
