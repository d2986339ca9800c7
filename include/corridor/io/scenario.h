// A scenario: the map, the vehicle and every parameter of one planning problem, as read from
// the YAML file of FORMATS.md.
//
// Every key but `name`, `map`, `start` and `goal` has MODEL.md's benchmark value as default.
// The reader refuses anything it does not understand with one message naming the file, the key
// and its line, and what was expected; it never plans on a guess.
#pragma once

#include <string>
#include <vector>

#include "corridor/availability/availability_maps.h"
#include "corridor/core/modes.h"
#include "corridor/core/result.h"
#include "corridor/core/types.h"
#include "corridor/guidance/execution_model.h"
#include "corridor/map/lattice.h"
#include "corridor/navigation/navigation_model.h"

namespace corridor {

struct VehicleParams {
  double speed = 3.5;                                  // V0, m/s, > 0
  Vec3 safety_distance = Vec3(8.0, 8.0, 6.0);          // semi-axes of S, m, > 0
  Vec3 initial_position_std = Vec3(2.0, 2.0, 2.0);     // m, >= 0
  Vec3 initial_velocity_std = Vec3(0.4, 0.4, 0.4);     // m/s, >= 0
};

struct Scenario {
  std::string name;
  std::string source;          // the file it was read from (for messages), or "<string>"
  std::string description;     // optional free text: what the scenario is meant to show

  LatticeGeometry lattice;
  std::optional<double> terrain_elevation = 0.0;  // flat terrain; nullopt: no terrain
  std::vector<BoxObstacle> boxes;
  std::vector<Vec3> landmarks;

  Vec3 start = Vec3::Zero();
  Vec3 goal = Vec3::Zero();

  VehicleParams vehicle;
  ModeSet modes = ModeSet::all();  // the modes the vehicle has
  AvailabilityParams availability;
  NavigationParams navigation;
  GuidanceParams guidance;
};

struct ScenarioLimits {
  std::size_t max_nodes = 200'000'000;  // refuse larger lattices (memory), see --max-nodes
};

// Reads and validates a scenario file.
Result<Scenario> load_scenario(const std::string& path, const ScenarioLimits& limits = {});
// The same from text; `source` names it in messages.
Result<Scenario> parse_scenario(const std::string& yaml_text, const std::string& source,
                                const ScenarioLimits& limits = {});

// Builds the labelled lattice: terrain first, then the boxes in file order.
OccupancyMap build_occupancy_map(const Scenario& scenario);

}  // namespace corridor
