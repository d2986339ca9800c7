// Navigation and guidance modes, and the mode sets a run may use (paper sections III, IV, VI.B).
//
// A navigation mode decides how the localization covariance P evolves (which sensor corrects the
// INS); a guidance mode decides how the flown-path covariance E evolves (waypoint tracking on the
// estimate, or wall following on relative sensing). The benchmark's TEST1..TEST4 are mode sets.
//
// The lists below are the mode registry (docs/extending.md): one line per mode, in id order.
// Everything that counts, names or masks modes derives from them: the enums, the counts, the
// names, `all`, TEST4 and TEST5, and the build (cmake/CorridorModes.cmake reads both lists to
// compile each mode's files under src/modes/<name>/ into the layers they extend). What a mode
// does is its descriptor (corridor/core/mode_descriptor.h) and its per-layer hooks.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "corridor/core/result.h"

// X(enumerator, name): `name` is the spelling of scenarios, plan files and --modes, and the
// namespace corridor::modes::<name> of the mode's hooks. The first four are the paper's.
// clang-format off
#define CORRIDOR_NAVIGATION_MODES(X) \
  X(kIns, ins)                       \
  X(kGps, gps)                       \
  X(kOpticalFlow, optical_flow)      \
  X(kLandmark, landmark)             \
  X(kVio, vio)                       \
  /* one line per mode above this one (docs/extending.md) */
#define CORRIDOR_GUIDANCE_MODES(G) \
  G(kWaypoint, waypoint)           \
  G(kWallFollowing, wall_following) \
  /* one line per mode above this one (docs/extending.md) */
// clang-format on

namespace corridor {

#define CORRIDOR_MODE_ENUMERATOR(id, name) id,
enum class NavigationMode : std::uint8_t { CORRIDOR_NAVIGATION_MODES(CORRIDOR_MODE_ENUMERATOR) };
enum class GuidanceMode : std::uint8_t { CORRIDOR_GUIDANCE_MODES(CORRIDOR_MODE_ENUMERATOR) };
#undef CORRIDOR_MODE_ENUMERATOR

#define CORRIDOR_MODE_COUNT(id, name) +1  // NOLINT(bugprone-macro-parentheses): a term of a sum
inline constexpr int kNavigationModeCount = 0 CORRIDOR_NAVIGATION_MODES(CORRIDOR_MODE_COUNT);
inline constexpr int kGuidanceModeCount = 0 CORRIDOR_GUIDANCE_MODES(CORRIDOR_MODE_COUNT);
#undef CORRIDOR_MODE_COUNT
// The paper's navigation modes are the first ids; modes registered after them are extensions: a
// vehicle has one only when its scenario lists it (a camera it may not carry), and only TEST5
// and `all` among the named sets include them.
inline constexpr int kPaperNavigationModeCount = int(NavigationMode::kLandmark) + 1;
// The same for guidance: the paper's two laws first; a registered extension is in TEST5 and
// `all` only (and on a vehicle whose scenario lists it).
inline constexpr int kPaperGuidanceModeCount = int(GuidanceMode::kWallFollowing) + 1;
// Masks are std::uint8_t (ModeSet, AvailabilityMaps): eight modes of each kind at most.
static_assert(kNavigationModeCount <= 8 && kGuidanceModeCount <= 8);

// File names of the modes, as docs/formats.md writes them ("ins", "gps", "optical_flow",
// "landmark", and any registered extension such as "vio"; "waypoint", "wall_following").
std::string_view to_string(NavigationMode mode);
std::string_view to_string(GuidanceMode mode);
std::optional<NavigationMode> parse_navigation_mode(std::string_view name);
std::optional<GuidanceMode> parse_guidance_mode(std::string_view name);

inline constexpr std::uint8_t bit(NavigationMode m) { return std::uint8_t(1u << unsigned(m)); }
inline constexpr std::uint8_t bit(GuidanceMode m) { return std::uint8_t(1u << unsigned(m)); }
// The masks of the first `count` modes.
inline constexpr std::uint8_t first_modes_mask(int count) {
  return std::uint8_t((1u << unsigned(count)) - 1u);
}
inline constexpr std::uint8_t kAllNavigationModes = first_modes_mask(kNavigationModeCount);
inline constexpr std::uint8_t kPaperNavigationModes = first_modes_mask(kPaperNavigationModeCount);
inline constexpr std::uint8_t kAllGuidanceModes = first_modes_mask(kGuidanceModeCount);
inline constexpr std::uint8_t kPaperGuidanceModes = first_modes_mask(kPaperGuidanceModeCount);

// A set of navigation and guidance modes, as bit masks over the enums above.
struct ModeSet {
  std::uint8_t navigation = 0;
  std::uint8_t guidance = 0;
  std::string name;  // "TEST3", or the custom spelling it was parsed from

  bool has(NavigationMode m) const { return (navigation & bit(m)) != 0; }
  bool has(GuidanceMode m) const { return (guidance & bit(m)) != 0; }
  bool empty() const { return navigation == 0 || guidance == 0; }
  // Both sets of this and `other`; the name is kept from this.
  ModeSet intersect(const ModeSet& other) const;
  // Every registered mode ("all").
  static ModeSet all();
  // The paper's modes (TEST4's masks): what a vehicle has when its scenario lists no modes.
  static ModeSet paper();
};

// "TEST1".."TEST4" (the paper's sets), "TEST5" (TEST4 and every registered extension), "all",
// or "nav=ins,gps;guid=waypoint" (either part may be omitted: all modes). A set without INS-only
// or without waypoint tracking is allowed (it may find no path where its modes are unavailable);
// an empty navigation or guidance part is an error.
Result<ModeSet> parse_mode_set(std::string_view text);

}  // namespace corridor
