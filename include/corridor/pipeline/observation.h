// In-flight observations (issue 18, docs/replanning.md): what the vehicle found not to be as the
// map said, and that a replan must respect. Each one only removes availability from the maps
// (availability/availability_maps.h): GPS lost everywhere or inside a box, a landmark not seen,
// a wall not detected near a point, a navigation or guidance mode that failed.
//
// Two spellings: the command line's (`corridor replan --event`, docs/replanning.md)
//   gps-lost[:box=X0/Y0/Z0/X1/Y1/Z1]
//   landmark-missing:ID
//   wall-missing[:near=X/Y/Z][:radius=R]
//   mode-failed:MODE[:box=X0/Y0/Z0/X1/Y1/Z1]       MODE: gps, optical_flow, landmark,
//   wall_following
// several joined by commas; and the event file of `corridor simulate --events`
// (corridor-events/1 JSON, the same events with their times).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "corridor/availability/availability_maps.h"
#include "corridor/core/modes.h"
#include "corridor/core/result.h"
#include "corridor/core/types.h"
#include "corridor/problem/scenario.h"

namespace corridor {

enum class ObservationKind { kGpsLost, kLandmarkMissing, kWallMissing, kModeFailed };
std::string_view to_string(ObservationKind kind);  // "gps-lost", "landmark-missing", ...

struct ObservationBox {
  Vec3 min_m = Vec3::Zero();  // local frame, metres
  Vec3 max_m = Vec3::Zero();
};

struct Observation {
  ObservationKind kind = ObservationKind::kGpsLost;
  double t_s = 0.0;                   // event files: the nominal mission time it happens
  std::optional<ObservationBox> box;  // gps-lost, mode-failed: only there (default everywhere)
  std::uint32_t landmark = 0;         // landmark-missing: index into the scenario's landmarks
  std::optional<Vec3> near_m;         // wall-missing: around this point (default: the vehicle)
  double radius_m = 0.0;              // wall-missing: 0 means the scenario's wall_range
  // mode-failed: the navigation mode (gps, optical_flow, landmark) or the guidance mode
  // (wall_following) that failed.
  std::optional<NavigationMode> navigation;
  std::optional<GuidanceMode> guidance;
};

// The command-line spelling of one observation, and back (shortest round-trip numbers).
Result<Observation> parse_observation(std::string_view text);
// Several, joined by commas (empty text: none).
Result<std::vector<Observation>> parse_observations(std::string_view text);
std::string observation_text(const Observation& observation);

// Why `observation` cannot apply to `scenario` (a landmark index beyond its list, a box outside
// the map...); empty when it can.
std::string observation_problem(const Observation& observation, const Scenario& scenario);

// Removes from `maps` what `observation` says is missing; `vehicle_m` is where the vehicle is
// when it observes (the default centre of wall-missing).
void apply_observation(const Observation& observation, const Scenario& scenario,
                       const Vec3& vehicle_m, AvailabilityMaps& maps);

// The event file of `corridor simulate --events` (docs/replanning.md, corridor-events/1): read
// strictly (core/files.h: regular files of at most 1 MiB; unknown or repeated keys, wrong types,
// non-finite numbers, negative times, empty boxes refused with one message naming the file and
// the key). Events come back sorted by time (stable).
inline constexpr const char* kEventsFormat = "corridor-events/1";
Result<std::vector<Observation>> parse_event_file(const std::string& json_text,
                                                  const std::string& source);
Result<std::vector<Observation>> read_event_file(const std::string& path);

}  // namespace corridor
