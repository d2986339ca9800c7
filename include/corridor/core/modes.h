// Navigation and guidance modes, and the mode sets a run may use (paper sections III, IV, VI.B).
//
// A navigation mode decides how the localization covariance P evolves (which sensor corrects the
// INS); a guidance mode decides how the flown-path covariance E evolves (waypoint tracking on the
// estimate, or wall following on relative sensing). The benchmark's TEST1..TEST4 are mode sets.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "corridor/core/result.h"

namespace corridor {

enum class NavigationMode : std::uint8_t { kIns = 0, kGps = 1, kOpticalFlow = 2, kLandmark = 3 };
enum class GuidanceMode : std::uint8_t { kWaypoint = 0, kWallFollowing = 1 };

inline constexpr int kNavigationModeCount = 4;
inline constexpr int kGuidanceModeCount = 2;

// File names of the modes, as FORMATS.md writes them ("ins", "gps", "optical_flow", "landmark";
// "waypoint", "wall_following").
std::string_view to_string(NavigationMode mode);
std::string_view to_string(GuidanceMode mode);
std::optional<NavigationMode> parse_navigation_mode(std::string_view name);
std::optional<GuidanceMode> parse_guidance_mode(std::string_view name);

inline constexpr std::uint8_t bit(NavigationMode m) { return std::uint8_t(1u << unsigned(m)); }
inline constexpr std::uint8_t bit(GuidanceMode m) { return std::uint8_t(1u << unsigned(m)); }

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
  static ModeSet all();
};

// "TEST1".."TEST4", or "nav=ins,gps;guid=waypoint" (either part may be omitted: all modes).
// A set without INS-only or without waypoint tracking is allowed (it may find no path where its
// modes are unavailable); an empty navigation or guidance part is an error.
Result<ModeSet> parse_mode_set(std::string_view text);

}  // namespace corridor
