#include "corridor/pipeline/observation.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <nlohmann/json.hpp>
#include <set>

#include "corridor/core/files.h"
#include "corridor/core/strict_json.h"
#include "corridor/core/text.h"

namespace corridor {
namespace {

using Json = nlohmann::json;

constexpr std::size_t kMaxEventFileBytes = std::size_t(1) << 20;
constexpr std::size_t kMaxEvents = 10'000;
constexpr int kMaxEventNesting = 8;

std::string number_text(double v) {
  char buffer[32];
  const auto end = std::to_chars(buffer, buffer + sizeof(buffer), v).ptr;
  return std::string(buffer, end);
}

std::optional<double> parse_number(std::string_view text) {
  double v = 0.0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (error != std::errc() || end != text.data() + text.size() || !std::isfinite(v)) {
    return std::nullopt;
  }
  return v;
}

// "X/Y/Z..." with exactly `count` finite numbers.
std::optional<std::vector<double>> parse_numbers(std::string_view text, std::size_t count) {
  std::vector<double> out;
  while (true) {
    const std::size_t slash = text.find('/');
    const auto v = parse_number(text.substr(0, slash));
    if (!v) return std::nullopt;
    out.push_back(*v);
    if (slash == std::string_view::npos) break;
    text.remove_prefix(slash + 1);
  }
  if (out.size() != count) return std::nullopt;
  return out;
}

std::optional<ObservationKind> parse_kind(std::string_view name) {
  for (ObservationKind k : {ObservationKind::kGpsLost, ObservationKind::kLandmarkMissing,
                            ObservationKind::kWallMissing, ObservationKind::kModeFailed}) {
    if (to_string(k) == name) return k;
  }
  return std::nullopt;
}

// The modes a mode-failed observation may name: INS and waypoint tracking cannot fail.
bool set_failed_mode(Observation& o, std::string_view name) {
  if (const auto nav = parse_navigation_mode(name); nav && *nav != NavigationMode::kIns) {
    o.navigation = nav;
    return true;
  }
  if (const auto guid = parse_guidance_mode(name); guid && *guid == GuidanceMode::kWallFollowing) {
    o.guidance = guid;
    return true;
  }
  return false;
}

std::string box_problem(const ObservationBox& box) {
  if ((box.max_m.array() > box.min_m.array()).all()) return {};
  return "a box whose max exceeds its min on every axis";
}

Error bad_text(std::string_view text, const std::string& expected) {
  return make_error(ErrorCode::kInvalidInput, "event '" + escaped_excerpt(text, 80) +
                                                  "': expected " + expected +
                                                  " (see docs/replanning.md)");
}

bool contains(const ObservationBox& box, const Vec3& p) {
  return (p.array() >= box.min_m.array()).all() && (p.array() <= box.max_m.array()).all();
}

}  // namespace

std::string_view to_string(ObservationKind kind) {
  switch (kind) {
    case ObservationKind::kGpsLost:
      return "gps-lost";
    case ObservationKind::kLandmarkMissing:
      return "landmark-missing";
    case ObservationKind::kWallMissing:
      return "wall-missing";
    case ObservationKind::kModeFailed:
      return "mode-failed";
  }
  return "gps-lost";
}

Result<Observation> parse_observation(std::string_view text) {
  Observation o;
  std::vector<std::string_view> parts;
  for (std::string_view rest = text;;) {
    const std::size_t colon = rest.find(':');
    parts.push_back(rest.substr(0, colon));
    if (colon == std::string_view::npos) break;
    rest.remove_prefix(colon + 1);
  }
  const auto kind = parse_kind(parts.front());
  if (!kind) {
    return bad_text(text, "gps-lost, landmark-missing:ID, wall-missing or mode-failed:MODE");
  }
  o.kind = *kind;
  bool positional_done = false;
  for (std::size_t p = 1; p < parts.size(); ++p) {
    const std::string_view part = parts[p];
    const std::size_t equals = part.find('=');
    if (equals == std::string_view::npos) {
      if (positional_done) return bad_text(text, "key=value after the first argument");
      positional_done = true;
      if (o.kind == ObservationKind::kLandmarkMissing) {
        const auto id = parse_number(part);
        if (!id || *id < 0 || *id != std::floor(*id) || *id > 4e9) {
          return bad_text(text, "a landmark index (0, 1, ... in the scenario's list)");
        }
        o.landmark = std::uint32_t(*id);
      } else if (o.kind == ObservationKind::kModeFailed) {
        if (!set_failed_mode(o, part)) {
          return bad_text(text,
                          "a mode that can fail: gps, optical_flow, landmark or "
                          "wall_following");
        }
      } else {
        return bad_text(text, "no positional argument for " + std::string(to_string(o.kind)));
      }
      continue;
    }
    const std::string_view key = part.substr(0, equals);
    const std::string_view value = part.substr(equals + 1);
    const bool box_allowed =
        o.kind == ObservationKind::kGpsLost || o.kind == ObservationKind::kModeFailed;
    if (key == "box" && box_allowed && !o.box) {
      const auto v = parse_numbers(value, 6);
      if (!v) return bad_text(text, "box=X0/Y0/Z0/X1/Y1/Z1 (six numbers, metres)");
      ObservationBox box{{(*v)[0], (*v)[1], (*v)[2]}, {(*v)[3], (*v)[4], (*v)[5]}};
      if (const std::string problem = box_problem(box); !problem.empty()) {
        return bad_text(text, problem);
      }
      o.box = box;
    } else if (key == "near" && o.kind == ObservationKind::kWallMissing && !o.near_m) {
      const auto v = parse_numbers(value, 3);
      if (!v) return bad_text(text, "near=X/Y/Z (three numbers, metres)");
      o.near_m = Vec3((*v)[0], (*v)[1], (*v)[2]);
    } else if (key == "radius" && o.kind == ObservationKind::kWallMissing && o.radius_m == 0.0) {
      const auto v = parse_number(value);
      if (!v || !(*v > 0.0)) return bad_text(text, "radius=R with R > 0 (metres)");
      o.radius_m = *v;
    } else {
      return bad_text(
          text, "one of " +
                    std::string(box_allowed                               ? "box=X0/Y0/Z0/X1/Y1/Z1"
                                : o.kind == ObservationKind::kWallMissing ? "near=X/Y/Z, radius=R"
                                                                          : "no key") +
                    ", each once");
    }
  }
  if (o.kind == ObservationKind::kLandmarkMissing && !positional_done) {
    return bad_text(text, "landmark-missing:ID");
  }
  if (o.kind == ObservationKind::kModeFailed && !positional_done) {
    return bad_text(text, "mode-failed:MODE");
  }
  return o;
}

Result<std::vector<Observation>> parse_observations(std::string_view text) {
  std::vector<Observation> out;
  if (text.empty()) return out;
  for (std::string_view rest = text;;) {
    const std::size_t comma = rest.find(',');
    Result<Observation> o = parse_observation(rest.substr(0, comma));
    if (!o) return o.error();
    out.push_back(*o);
    if (comma == std::string_view::npos) break;
    rest.remove_prefix(comma + 1);
  }
  return out;
}

std::string observation_text(const Observation& o) {
  std::string out(to_string(o.kind));
  const auto slash_joined = [](std::initializer_list<double> values) {
    std::string s;
    for (double v : values) s += (s.empty() ? "" : "/") + number_text(v);
    return s;
  };
  if (o.kind == ObservationKind::kLandmarkMissing) out += ":" + std::to_string(o.landmark);
  if (o.kind == ObservationKind::kModeFailed) {
    out += ":" + std::string(o.navigation
                                 ? to_string(*o.navigation)
                                 : to_string(o.guidance.value_or(GuidanceMode::kWallFollowing)));
  }
  if (o.box) {
    out += ":box=" + slash_joined({o.box->min_m.x(), o.box->min_m.y(), o.box->min_m.z(),
                                   o.box->max_m.x(), o.box->max_m.y(), o.box->max_m.z()});
  }
  if (o.near_m) out += ":near=" + slash_joined({o.near_m->x(), o.near_m->y(), o.near_m->z()});
  if (o.radius_m > 0.0) out += ":radius=" + number_text(o.radius_m);
  return out;
}

std::string observation_problem(const Observation& o, const Scenario& scenario) {
  const std::string name = observation_text(o);
  if (o.kind == ObservationKind::kLandmarkMissing && o.landmark >= scenario.landmarks.size()) {
    return "event '" + name + "': the scenario has " + std::to_string(scenario.landmarks.size()) +
           " landmark(s), indices 0 to " +
           (scenario.landmarks.empty() ? std::string("none")
                                       : std::to_string(scenario.landmarks.size() - 1));
  }
  if (o.kind == ObservationKind::kModeFailed && o.navigation &&
      !scenario.modes.has(*o.navigation)) {
    return "event '" + name + "': the vehicle has no " + std::string(to_string(*o.navigation)) +
           " navigation to fail";
  }
  return {};
}

void apply_observation(const Observation& o, const Scenario& scenario, const Vec3& vehicle_m,
                       AvailabilityMaps& maps) {
  const LatticeGeometry& g = maps.geometry();
  const auto each_node = [&](auto&& visit) {
    for (NodeId id = 0; id < NodeId(g.node_count()); ++id) visit(id, g.position(id));
  };
  switch (o.kind) {
    case ObservationKind::kGpsLost:
    case ObservationKind::kModeFailed: {
      const bool gps = o.kind == ObservationKind::kGpsLost;
      each_node([&](NodeId id, const Vec3& p) {
        if (o.box && !contains(*o.box, p)) return;
        if (gps || o.navigation) {
          maps.remove_navigation(id, gps ? NavigationMode::kGps : *o.navigation);
        } else {
          maps.remove_walls(id);
        }
      });
      break;
    }
    case ObservationKind::kLandmarkMissing:
      maps.remove_landmark(o.landmark);
      break;
    case ObservationKind::kWallMissing: {
      const Vec3 centre = o.near_m.value_or(vehicle_m);
      const double r = o.radius_m > 0.0 ? o.radius_m : scenario.availability.wall_range;
      each_node([&](NodeId id, const Vec3& p) {
        if ((p - centre).squaredNorm() <= r * r) maps.remove_walls(id);
      });
      break;
    }
  }
}

namespace {

// Strict reading (core/strict_json.h) of the event file's events.
class EventReader : public StrictJsonReader<Json> {
 public:
  using StrictJsonReader::StrictJsonReader;

  static constexpr const char* kMetres = "a list of 3 numbers (metres)";

  Observation event(const Json& j, const std::string& where) {
    Observation o;
    if (!object(j, where, {"t_s", "event", "box", "landmark", "near", "radius_m", "mode"}))
      return o;
    o.t_s = number(member(j, where, "t_s", true), where + ".t_s");
    if (!failed() && o.t_s < 0.0) fail(where + ".t_s", "a time >= 0 s");
    const std::string kind = text(member(j, where, "event", true), where + ".event");
    if (failed()) return o;
    const auto k = parse_kind(kind);
    if (!k) {
      fail(where + ".event", "gps-lost, landmark-missing, wall-missing or mode-failed, got '" +
                                 escaped_excerpt(kind, 40) + "'");
      return o;
    }
    o.kind = *k;
    const auto refuse_unless = [&](const char* key, bool allowed) {
      if (!allowed && j.contains(key)) {
        fail(where + "." + key, std::string("no such key for ") + std::string(to_string(o.kind)));
      }
    };
    const bool boxed =
        o.kind == ObservationKind::kGpsLost || o.kind == ObservationKind::kModeFailed;
    refuse_unless("box", boxed);
    refuse_unless("landmark", o.kind == ObservationKind::kLandmarkMissing);
    refuse_unless("near", o.kind == ObservationKind::kWallMissing);
    refuse_unless("radius_m", o.kind == ObservationKind::kWallMissing);
    refuse_unless("mode", o.kind == ObservationKind::kModeFailed);
    if (const Json* box = member(j, where, "box", false); box != nullptr && !failed()) {
      if (!box->is_object()) {
        fail(where + ".box", "an object {min: [x, y, z], max: [x, y, z]}");
      } else {
        only_keys(*box, where + ".box", {"min", "max"});
        ObservationBox b;
        b.min_m = vec3(member(*box, where + ".box", "min", true), where + ".box.min", kMetres);
        b.max_m = vec3(member(*box, where + ".box", "max", true), where + ".box.max", kMetres);
        if (const std::string problem = box_problem(b); !problem.empty() && !failed()) {
          fail(where + ".box", problem);
        }
        o.box = b;
      }
    }
    if (o.kind == ObservationKind::kLandmarkMissing) {
      const Json* l = member(j, where, "landmark", true);
      if (l != nullptr && !(l->is_number_unsigned() && l->get<std::uint64_t>() < 4'000'000'000)) {
        fail(where + ".landmark", "a landmark index (0, 1, ... in the scenario's list)");
      } else if (l != nullptr) {
        o.landmark = std::uint32_t(l->get<std::uint64_t>());
      }
    }
    if (o.kind == ObservationKind::kWallMissing) {
      if (const Json* n = member(j, where, "near", false))
        o.near_m = vec3(n, where + ".near", kMetres);
      if (const Json* r = member(j, where, "radius_m", false)) {
        o.radius_m = number(r, where + ".radius_m");
        if (!failed() && !(o.radius_m > 0.0)) fail(where + ".radius_m", "a radius > 0 m");
      }
    }
    if (o.kind == ObservationKind::kModeFailed) {
      const std::string mode = text(member(j, where, "mode", true), where + ".mode");
      if (!failed() && !set_failed_mode(o, mode)) {
        fail(where + ".mode", "gps, optical_flow, landmark or wall_following, got '" +
                                  escaped_excerpt(mode, 40) + "'");
      }
    }
    return o;
  }
};

// The first repeated key of any object, as "events[2].t_s"-like text; empty when none. A JSON
// object with a key twice is ambiguous (nlohmann keeps one silently).
std::string repeated_key(const std::string& text) {
  std::vector<std::set<std::string>> open;
  std::string found;
  const Json::parser_callback_t callback = [&](int, Json::parse_event_t event, Json& parsed) {
    if (!found.empty()) return true;
    if (event == Json::parse_event_t::object_start) open.emplace_back();
    if (event == Json::parse_event_t::object_end && !open.empty()) open.pop_back();
    if (event == Json::parse_event_t::key && !open.empty() &&
        !open.back().insert(parsed.get<std::string>()).second) {
      found = parsed.get<std::string>();
    }
    return true;
  };
  try {
    const Json parsed = Json::parse(text, callback);
    static_cast<void>(parsed);
  } catch (const Json::exception&) {
    // The caller's own parse reports the syntax error.
  }
  return found;
}

}  // namespace

Result<std::vector<Observation>> parse_event_file(const std::string& json_text,
                                                  const std::string& source) {
  if (json_text.size() > kMaxEventFileBytes) {
    return make_error(ErrorCode::kInvalidInput,
                      source + ": more than the 1 MiB an event file may have");
  }
  if (const std::size_t at = json_nesting_beyond(json_text, kMaxEventNesting);
      at != std::string::npos) {
    return make_error(ErrorCode::kInvalidInput,
                      source + ": JSON nested deeper than " + std::to_string(kMaxEventNesting) +
                          " levels at byte " + std::to_string(at) + ": not an event file");
  }
  Json j;
  try {
    j = Json::parse(json_text);
  } catch (const Json::exception& e) {
    return make_error(ErrorCode::kInvalidInput, not_valid_json(source, e.what()));
  }
  if (const std::string key = repeated_key(json_text); !key.empty()) {
    return make_error(ErrorCode::kInvalidInput, source + ": key '" + escaped_excerpt(key, 40) +
                                                    "': repeated (each key may appear once)");
  }
  if (!j.is_object()) {
    return make_error(ErrorCode::kInvalidInput, source + ": expected a JSON object at top level");
  }
  EventReader r(source);
  r.only_keys(j, "", {"format", "events"});
  const std::string format = r.text(r.member(j, "", "format", true), "format");
  if (!r.failed() && format != kEventsFormat) {
    r.fail("format",
           std::string("\"") + kEventsFormat + "\", got \"" + escaped_excerpt(format, 40) + "\"");
  }
  std::vector<Observation> events;
  const Json* list = r.member(j, "", "events", true);
  if (list != nullptr && !r.failed()) {
    if (!list->is_array()) {
      r.fail("events", "a list of events");
    } else if (list->size() > kMaxEvents) {
      r.fail("events", "at most " + std::to_string(kMaxEvents) + " events");
    } else {
      for (std::size_t i = 0; i < list->size() && !r.failed(); ++i) {
        events.push_back(r.event((*list)[i], "events[" + std::to_string(i) + "]"));
      }
    }
  }
  if (r.failed()) return make_error(ErrorCode::kInvalidInput, r.error());
  std::stable_sort(events.begin(), events.end(),
                   [](const Observation& a, const Observation& b) { return a.t_s < b.t_s; });
  return events;
}

Result<std::vector<Observation>> read_event_file(const std::string& path) {
  auto text = read_regular_file(path, kMaxEventFileBytes, "an event file");
  if (!text) return text.error();
  if (text->empty()) return make_error(ErrorCode::kInvalidInput, path + ": the file is empty");
  return parse_event_file(*text, path);
}

}  // namespace corridor
