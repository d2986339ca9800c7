// A scenario: the map, the vehicle and every parameter of one planning problem, as read from
// the YAML file of FORMATS.md.
//
// Every key but `name`, `map`, `start` and `goal` has MODEL.md's benchmark value as default.
// The reader refuses anything it does not understand with one message naming the file, the key
// and its line, and what was expected; it never plans on a guess.
//
// Keys beyond FORMATS.md's example (all optional):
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
// Accepted values: resolution, speed, safety_distance, every noise std but bias_walk_std, kp, kd,
// wall_range and substep_s > 0; initial_std, bias_walk_std, initial_bias_std, process_std and
// the elevation-variance threshold >= 0; size and gps_period_substeps integers >= 1;
// camera_fov_deg in (0, 180), gps_sky_view_deg in [0, 180], wall_angle_deg in [0, 90]; box
// min <= max on every axis; start and goal with a nearest node inside the lattice; at most
// ScenarioLimits::max_nodes nodes. No NaN or infinity anywhere; quoted numbers are text, not
// numbers; unknown and repeated keys are refused at every level.
// Degrees stay degrees in AvailabilityParams (it stores them so); everything else is SI.
// `obstacles: [{occupancy: file}]` (occupancy files) is refused: this version reads box
// obstacles only.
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
#include "corridor/io/files.h"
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

// Operating limits (FORMATS.md `limits:`), in the local frame: obstacles to the planner (label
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

struct CityMap;  // corridor/io/city_map.h: a map read from a city file (map.source)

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

  // City scenarios (map.source, FORMATS.md "City maps and georeferenced scenarios"): the
  // imported labels and terrain (`build_occupancy_map` starts from them) and where the local
  // frame is on the Earth. Boxes and landmarks stay in the local frame.
  std::shared_ptr<const CityMap> city;
  std::optional<Georeference> georeference;
  AirspaceLimits limits;

  VehicleParams vehicle;
  ModeSet modes = ModeSet::all();  // the modes the vehicle has
  AvailabilityParams availability;
  NavigationParams navigation;
  GuidanceParams guidance;
};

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

// Approximate memory per lattice node of `corridor plan`, read from what is allocated per node
// (measured: 124 bytes per node for `corridor check` and 162 for `corridor plan` on a
// 300 x 300 x 40 lattice, RSS less the program's 8 MB):
//  - before the search (PlanningSession): the map's label (1 byte); the availability maps'
//    navigation mask (1), sky-view angle (8, a double), landmark offset (4) and four wall-face
//    candidates (4 x 24); the distance field (4, a float) and the exact safety test's
//    next-occupied index (4); the cost-to-go table (8, a double). 1 + 109 + 8 + 8 = 126.
//    Transients while they are built (the distance transform's 8-byte squared distances, the
//    cost-to-go's 1-byte cache) are freed before the search's tables exist.
//  - the search's per-node tables: static clearance bits (8, a uint64) and the state table
//    (4 navigation x 2 guidance modes x 4 bytes = 32; a hash map of the reached states instead
//    above 2^27 states). 40.
// The search's labels and open list (per state reached, bounded by --memory-limit) come on top.
// Used to say what a refused map would have cost, for the default of --max-nodes and to charge
// the maps to a command's memory budget.
inline constexpr std::size_t kApproxSessionBytesPerNode = 126;
inline constexpr std::size_t kApproxSearchBytesPerNode = 40;
inline constexpr std::size_t kApproxBytesPerNode =
    kApproxSessionBytesPerNode + kApproxSearchBytesPerNode;  // 166

// Physical memory of this machine in bytes (0 when unknown).
std::size_t physical_memory_bytes();
// The --max-nodes default: the lattice that fills half this machine's memory at
// kApproxBytesPerNode (200,000,000 when the memory is unknown).
std::size_t default_max_nodes();

// Reads and validates a scenario file.
Result<Scenario> load_scenario(const std::string& path, const ScenarioLimits& limits = {});
// The same from text; `source` names it in messages.
Result<Scenario> parse_scenario(const std::string& yaml_text, const std::string& source,
                                const ScenarioLimits& limits = {});

// Builds the labelled lattice: terrain (or the city map) first, then the boxes in file order,
// then the operating limits (unless `with_limits` is false: the physical map, which the
// availability maps see).
// `stop` is polled per box; a stopped map lacks the later boxes (check stop->stopped()).
OccupancyMap build_occupancy_map(const Scenario& scenario, bool with_limits = true,
                                 const StopCondition* stop = nullptr);

// Refuses a start or goal whose nearest node is outside the lattice or occupied, naming the
// endpoint, the node and its label (with the file position of the key when known).
Status check_endpoints(const Scenario& scenario, const OccupancyMap& map);

}  // namespace corridor
