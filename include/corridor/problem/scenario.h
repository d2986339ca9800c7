// A planning problem: the map, the vehicle and every parameter of one scenario (docs/formats.md,
// "Scenario files"), as plain values. The YAML reader (corridor/io/scenario.h) fills one from a
// file; a program may build one in code (examples/plan_from_code) and must then call `validate`,
// which refuses what the reader refuses, with the same words.
//
// Every member has docs/model.md's benchmark value as default. Degrees stay degrees in
// AvailabilityParams (it stores them so); everything else is SI. The parameters of the
// navigation filter, the guidance loops and the availability maps are those modules' own structs
// (NavigationParams, GuidanceParams, AvailabilityParams): the problem sits above them in the
// module order and below the search, which reads it.
#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "corridor/availability/availability_maps.h"
#include "corridor/core/georeference.h"
#include "corridor/core/modes.h"
#include "corridor/core/result.h"
#include "corridor/core/stop.h"
#include "corridor/core/types.h"
#include "corridor/guidance/execution_model.h"
#include "corridor/map/lattice.h"
#include "corridor/navigation/navigation_model.h"

namespace corridor {

struct VehicleParams {
  double speed = 3.5;                               // V0, m/s, > 0
  Vec3 safety_distance = Vec3(8.0, 8.0, 6.0);       // semi-axes of S, m, > 0
  Vec3 initial_position_std = Vec3(2.0, 2.0, 2.0);  // m, >= 0
  Vec3 initial_velocity_std = Vec3(0.4, 0.4, 0.4);  // m/s, >= 0
};

// Where a value was written in the scenario file, 1-based; line 0 when unknown (built in code).
struct SourceMark {
  int line = 0;
  int column = 0;
};

// Operating limits (docs/formats.md `limits:`), in the local frame: obstacles to the planner (label
// other) that neither shadow GPS nor carry walls (the availability maps are computed without
// them). A height is either above the ground of the node's column or a local z.
struct HeightLimit {
  double z = 0.0;
  bool above_ground = true;  // agl; else a local z (amsl - origin height)
};
struct NoFlyZone {
  std::vector<Vec2> polygon;  // local x, y, at least 3 vertices, simple
  HeightLimit bottom;
  HeightLimit top;
};
struct AirspaceLimits {
  std::optional<HeightLimit> ceiling;  // nothing above
  std::optional<HeightLimit> floor;    // nothing below (besides the ground)
  std::vector<NoFlyZone> no_fly;
  bool empty() const { return !ceiling && !floor && no_fly.empty(); }
};

struct CityMap;  // corridor/problem/city_map.h: a map read from a city file (map.source)

struct Scenario {
  std::string name;
  std::string source;       // the file it was read from (for messages), or "<string>"
  std::string description;  // optional free text: what the scenario is meant to show

  LatticeGeometry lattice;
  std::optional<double> terrain_elevation = 0.0;  // flat terrain; nullopt: no terrain
  std::vector<BoxObstacle> boxes;
  std::vector<Vec3> landmarks;

  Vec3 start = Vec3::Zero();
  Vec3 goal = Vec3::Zero();
  SourceMark start_mark;  // for messages about the endpoints found after reading (occupied...)
  SourceMark goal_mark;

  // City scenarios (map.source, docs/formats.md "City maps and georeferenced scenarios"): the
  // imported labels and terrain (`build_occupancy_map` starts from them) and where the local
  // frame is on the Earth. Boxes and landmarks stay in the local frame.
  std::shared_ptr<const CityMap> city;
  std::optional<Georeference> georeference;
  AirspaceLimits limits;

  VehicleParams vehicle;
  ModeSet modes = ModeSet::paper();  // the modes the vehicle has (extensions only when listed)
  AvailabilityParams availability;
  NavigationParams navigation;
  GuidanceParams guidance;
};

// Approximate memory per lattice node of `corridor plan` (issue 16, measured; docs/performance.md
// "Memory"):
//  - the set-up (PlanningSession), at its peak: the map's label (1 byte); the availability maps'
//    navigation mask (1), the sparse landmark lists and wall faces (a bit a node for each
//    subset, then 4 + 4 per visible landmark, 16 per node with a face in range: most nodes of a
//    street); the distance field (4, built in place) and the exact safety test's occupancy bits
//    (1/8); the cost-to-go table (8, its fit test kept in it), plus the Dijkstra's queue and the
//    per-column tables (sky-view pyramid and offsets, optical-flow sums). The sky view is not
//    held. Measured: 16.9 bytes a node at the set-up's peak on a block city like
//    scripts/synthetic_city.py's at 40 layers (tests/pipeline/memory_per_node_test.cc checks this
//    constant against it), 20.4 at 20 layers (the per-column tables weigh twice as much); a map
//    whose every free node is near a wall would take up to about 28.
//  - the search's per-node tables: static clearance bits (8, a uint64) and the state table
//    (4 navigation x 2 guidance modes x 4 bytes = 32). Both are pages allocated where the search
//    reaches, so 40 is the bound for a search that reaches every node; the search measures what
//    it actually holds (stats.peak_bytes, bounded by --memory-limit).
// The search's labels and open list (per state reached, bounded by --memory-limit) come on top.
// Used to say what a refused map would have cost, for the default of --max-nodes and to charge
// the maps to a command's memory budget.
inline constexpr std::size_t kApproxSessionBytesPerNode = 20;
inline constexpr std::size_t kApproxSearchBytesPerNode = 40;
inline constexpr std::size_t kApproxBytesPerNode =
    kApproxSessionBytesPerNode + kApproxSearchBytesPerNode;  // 60

// Physical memory of this machine in bytes (0 when unknown).
std::size_t physical_memory_bytes();
// The --max-nodes default: the lattice that fills half this machine's memory at
// kApproxBytesPerNode (200,000,000 when the memory is unknown).
std::size_t default_max_nodes();

// Builds the labelled lattice: terrain (or the city map) first, then the boxes in file order,
// then the operating limits (unless `with_limits` is false: the physical map, which the
// availability maps see).
// `stop` is polled per box; a stopped map lacks the later boxes (check stop->stopped()).
OccupancyMap build_occupancy_map(const Scenario& scenario, bool with_limits = true,
                                 const StopCondition* stop = nullptr);

// Refuses a start or goal whose nearest node is outside the lattice or occupied, naming the
// endpoint, the node and its label (with the file position of the key when known).
Status check_endpoints(const Scenario& scenario, const OccupancyMap& map);

// Refuses a scenario the planner must not run on, with the reader's message for the same value
// ("<source>: key 'vehicle.speed': expected a number in [0.01, 1000] (m/s), got 0"): every
// number in its range (docs/formats.md "Parameter ranges", problem/parameter_ranges.h), a
// non-empty name without control characters, a lattice of at least one node per axis with a
// finite far corner, boxes with min <= max, mode sets that are not empty, a guidance loop stable
// at the filter's sub-step, edges of at most kMaxSubstepsPerEdge sub-steps, and start and goal
// with a nearest node in the lattice. The reader calls it on what it read; PlanningSession users
// who build a Scenario in code call it before planning (the Python binding does).
Status validate(const Scenario& scenario);

// The cross-parameter checks of `validate`, for the reader to point at the key the file wrote:
// why the guidance loop grows the flown error at the filter's sub-step, why the longest lattice
// edge needs more than kMaxSubstepsPerEdge sub-steps, why `p` has no nearest node in the lattice
// (on the axes named; done in floating point, so a far-away point cannot overflow an int), or
// nullopt when there is nothing to refuse.
std::optional<std::string> closed_loop_instability(const Scenario& scenario);
std::optional<std::string> edge_substep_excess(const Scenario& scenario);
std::optional<std::string> outside_reason(const LatticeGeometry& lattice, const Vec3& p);

}  // namespace corridor
