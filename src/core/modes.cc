#include "corridor/core/modes.h"

#include <array>
#include <utility>

namespace corridor {
namespace {

#define CORRIDOR_MODE_NAME(id, name) #name,
constexpr std::array<std::string_view, kNavigationModeCount> kNavigationNames = {
    CORRIDOR_NAVIGATION_MODES(CORRIDOR_MODE_NAME)};
constexpr std::array<std::string_view, kGuidanceModeCount> kGuidanceNames = {
    CORRIDOR_GUIDANCE_MODES(CORRIDOR_MODE_NAME)};
#undef CORRIDOR_MODE_NAME

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

// Parses "a,b,c" into a mask with `parse`; reports the first unknown name.
template <class Parse>
Result<std::uint8_t> parse_list(std::string_view list, Parse parse, std::string_view what) {
  std::uint8_t mask = 0;
  while (true) {
    const std::size_t comma = list.find(',');
    const std::string_view item = trim(list.substr(0, comma));
    const auto mode = parse(item);
    if (!mode) {
      return make_error(ErrorCode::kInvalidInput,
                        "unknown " + std::string(what) + " mode '" + std::string(item) + "'");
    }
    mask = std::uint8_t(mask | bit(*mode));
    if (comma == std::string_view::npos) break;
    list.remove_prefix(comma + 1);
  }
  return mask;
}

}  // namespace

std::string_view to_string(NavigationMode mode) { return kNavigationNames[std::size_t(mode)]; }
std::string_view to_string(GuidanceMode mode) { return kGuidanceNames[std::size_t(mode)]; }

std::optional<NavigationMode> parse_navigation_mode(std::string_view name) {
  for (int m = 0; m < kNavigationModeCount; ++m) {
    if (kNavigationNames[std::size_t(m)] == name) return NavigationMode(m);
  }
  return std::nullopt;
}

std::optional<GuidanceMode> parse_guidance_mode(std::string_view name) {
  for (int m = 0; m < kGuidanceModeCount; ++m) {
    if (kGuidanceNames[std::size_t(m)] == name) return GuidanceMode(m);
  }
  return std::nullopt;
}

ModeSet ModeSet::intersect(const ModeSet& other) const {
  return {std::uint8_t(navigation & other.navigation), std::uint8_t(guidance & other.guidance),
          name};
}

ModeSet ModeSet::all() { return {kAllNavigationModes, kAllGuidanceModes, "all"}; }
ModeSet ModeSet::paper() { return {kPaperNavigationModes, kPaperGuidanceModes, "TEST4"}; }

Result<ModeSet> parse_mode_set(std::string_view text) {
  using enum NavigationMode;
  const std::uint8_t ins_gps = std::uint8_t(bit(kIns) | bit(kGps));
  const std::uint8_t waypoint = bit(GuidanceMode::kWaypoint);
  const std::uint8_t both_guidance = kPaperGuidanceModes;  // waypoint and wall following
  text = trim(text);
  if (text == "TEST1") return ModeSet{ins_gps, waypoint, "TEST1"};
  if (text == "TEST2") return ModeSet{std::uint8_t(ins_gps | bit(kOpticalFlow)), waypoint, "TEST2"};
  if (text == "TEST3") return ModeSet{ins_gps, both_guidance, "TEST3"};
  if (text == "TEST4") return ModeSet{kPaperNavigationModes, both_guidance, "TEST4"};
  if (text == "TEST5") return ModeSet{kAllNavigationModes, kAllGuidanceModes, "TEST5"};
  if (text == "all") return ModeSet::all();

  ModeSet set = ModeSet::all();
  set.name = std::string(text);
  bool any = false;
  bool seen_nav = false, seen_guid = false;
  std::string_view rest = text;
  while (!rest.empty()) {
    const std::size_t semicolon = rest.find(';');
    const std::string_view part = trim(rest.substr(0, semicolon));
    rest = semicolon == std::string_view::npos ? std::string_view() : rest.substr(semicolon + 1);
    if (part.empty()) continue;
    const std::size_t eq = part.find('=');
    if (eq == std::string_view::npos) {
      if (!any) break;  // not a nav=/guid= spelling at all: the message below says what is
      return make_error(ErrorCode::kInvalidInput,
                        "mode-set part '" + std::string(part) + "' is not nav=... or guid=...");
    }
    const std::string_view key = trim(part.substr(0, eq));
    const std::string_view value = part.substr(eq + 1);
    // A second nav= or guid= would silently replace the first.
    if ((key == "nav" && std::exchange(seen_nav, true)) ||
        (key == "guid" && std::exchange(seen_guid, true))) {
      return make_error(ErrorCode::kInvalidInput, "'" + std::string(key) +
                                                      "=' is given twice in '" + std::string(text) +
                                                      "' (give each of nav= and guid= once)");
    }
    if (key == "nav") {
      auto mask = parse_list(value, parse_navigation_mode, "navigation");
      if (!mask) return mask.error();
      set.navigation = *mask;
    } else if (key == "guid") {
      auto mask = parse_list(value, parse_guidance_mode, "guidance");
      if (!mask) return mask.error();
      set.guidance = *mask;
    } else {
      return make_error(ErrorCode::kInvalidInput, "unknown mode-set part '" + std::string(key) +
                                                      "' (expected nav=... or guid=...)");
    }
    any = true;
  }
  if (!any) {
    return make_error(ErrorCode::kInvalidInput,
                      "unknown mode set '" + std::string(text) +
                          "': expected TEST1..TEST5, all, or nav=ins,gps;guid=waypoint");
  }
  return set;
}

}  // namespace corridor
