#include <unistd.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <new>
#include <sstream>
#include <string_view>
#include <tuple>

#include "corridor/core/text.h"
#include "corridor/io/city_map.h"
#include "corridor/io/scenario.h"
#include "io/city_map_reader.h"
#include "io/yaml_fields.h"

namespace corridor {
namespace {

using yaml::Bound;
using yaml::Fields;
using yaml::kAnyFinite;
using yaml::kNonNegative;
using yaml::kPositive;

// The accepted range of every number of a scenario (docs/formats.md, "Parameter ranges"): wide
// enough for any vehicle and city (speeds from a crawl to an airliner's, noise from a survey
// GNSS to no sensor at all), narrow enough that every product the planner forms stays finite in
// a double (covariances grow like accel_std^2 T^3, the costs like their square roots times the
// length) and that no edge needs more than kMaxSubstepsPerEdge sub-steps. The edge checks of the
// search still treat any non-finite number as unsafe; these ranges make it not happen.
constexpr Bound kAngleUpTo180{0.0, 180.0, false, false, "in [0, 180]"};
constexpr Bound kFieldOfView{0.0, 180.0, true, true, "in (0, 180)"};
constexpr Bound kWallAngle{0.0, 90.0, false, false, "in [0, 90]"};
constexpr Bound kCoordinate{-1e8, 1e8, false, false, "in [-1e8, 1e8] (m)"};
constexpr Bound kResolution{0.01, 1000.0, false, false, "in [0.01, 1000] (m)"};
constexpr Bound kSpeed{0.01, 1000.0, false, false, "in [0.01, 1000] (m/s)"};
constexpr Bound kSafetyDistance{0.001, 1e4, false, false, "in [0.001, 10000] (m)"};
constexpr Bound kInitialPositionStd{0.0, 1e4, false, false, "in [0, 10000] (m)"};
constexpr Bound kInitialVelocityStd{0.0, 1000.0, false, false, "in [0, 1000] (m/s)"};
constexpr Bound kElevationVariance{0.0, 1e8, false, false, "in [0, 1e8] (m^2)"};
constexpr Bound kWallRange{0.0, 1000.0, true, false, "in (0, 1000] (m)"};
constexpr Bound kMeasurementStd{1e-6, 1e4, false, false, "in [1e-6, 10000]"};
constexpr Bound kAccelStd{1e-6, 1000.0, false, false, "in [1e-6, 1000] (m/s^2)"};
constexpr Bound kProcessStd{0.0, 1000.0, false, false, "in [0, 1000]"};
constexpr Bound kGain{1e-6, 1e4, false, false, "in [1e-6, 10000]"};
constexpr Bound kSubstep{0.001, 10.0, false, false, "in [0.001, 10] (s)"};
constexpr int kMaxGpsPeriod = 1'000'000;
// The filter steps each edge in ceil(T / substep_s) sub-steps; a crawl across a coarse lattice
// at a fine step would make every edge (and the set-up's precomputed runs) arbitrarily long.
constexpr double kMaxSubstepsPerEdge = 10'000;

// The shortest text that reads back as the same double ("12", "0.1").
std::string format_number(double v) {
  std::array<char, 32> buffer{};
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), v);
  return std::string(buffer.data(), result.ptr);
}

// Built with += rather than a chain of operator+: GCC 12 reports a false -Wrestrict on the chain.
std::string format_vec3(const Vec3& v) {
  std::string out = "[";
  out += format_number(v.x());
  out += ", ";
  out += format_number(v.y());
  out += ", ";
  out += format_number(v.z());
  out += "]";
  return out;
}

std::string format_node(const NodeIndex& n) {
  std::string out = "(";
  out += std::to_string(n.i);
  out += ", ";
  out += std::to_string(n.j);
  out += ", ";
  out += std::to_string(n.k);
  out += ")";
  return out;
}

// A number for a message, to a precision a person reads (0.6, not 0.5999999999999996).
std::string readable_number(double m) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", m);
  return text;
}

std::string location(const std::string& source, const SourceMark& mark) {
  if (mark.line <= 0) return source + ": ";
  return source + ":" + std::to_string(mark.line) + ":" + std::to_string(mark.column) + ": ";
}

// Why `p` has no nearest node in the lattice (the nearest lattice point lies outside it, on the
// axes named), or nullopt when it has one. Done in floating point: a far-away point must not
// overflow an int.
std::optional<std::string> outside_reason(const LatticeGeometry& g, const Vec3& p) {
  constexpr std::array<const char*, 3> kAxes = {"x", "y", "z"};
  const std::array<int, 3> sizes = {g.size.i, g.size.j, g.size.k};
  const std::array<char, 3> index_names = {'i', 'j', 'k'};
  std::string reason;
  for (int a = 0; a < 3; ++a) {
    const double lo = g.origin[a];
    const double hi = g.origin[a] + (sizes[std::size_t(a)] - 1) * g.resolution[a];
    const double f = std::round((p[a] - lo) / g.resolution[a]);
    if (f >= 0.0 && f <= sizes[std::size_t(a)] - 1) continue;
    const double beyond_m = p[a] < lo ? lo - p[a] : p[a] - hi;
    if (!reason.empty()) reason += "; ";
    reason += std::string(kAxes[std::size_t(a)]) + " = " + format_number(p[a]) + " is " +
              readable_number(beyond_m) + " m " + (p[a] < lo ? "below" : "above") +
              " the map's range [" + format_number(lo) + ", " + format_number(hi) + "] (nearest " +
              index_names[std::size_t(a)] + " would be " + format_number(f) +
              ", the lattice has 0.." + std::to_string(sizes[std::size_t(a)] - 1) + ")";
  }
  if (reason.empty()) return std::nullopt;
  return reason;
}

class ScenarioParser {
 public:
  ScenarioParser(const std::string& source, const ScenarioLimits& limits)
      : reader_(source),
        source_(source),
        limits_(limits),
        city_(reader_, source, limits.max_nodes, limits.stop) {}

  Result<Scenario> parse(const YAML::Node& root) {
    Scenario s;
    s.source = source_;
    const Fields top = reader_.map(
        root, "",
        {"name", "description", "map", "terrain", "obstacles", "landmarks", "start", "goal",
         "vehicle", "modes", "availability", "noise", "guidance", "filter", "limits"});
    for (const char* key : {"name", "map", "start", "goal"}) reader_.require(top, key);

    read_name(top, s);
    const bool city_map = city_keys::names_city_file(top);  // city_map_reader.h
    if (city_map) {
      city_.read_map(top);
    } else {
      read_map(top, s);
      read_terrain(top, s);
    }
    read_obstacles(top, s);
    read_landmarks(top, s);
    city_.read_limits(top);
    for (auto [key, p, mark] : {std::tuple{"start", &s.start, &s.start_mark},
                                std::tuple{"goal", &s.goal, &s.goal_mark}}) {
      if (!city_.read_endpoint(top, key)) read_endpoint(top, key, *p, *mark);
    }
    read_vehicle(top, s.vehicle);
    read_modes(top, s.modes);
    read_availability(top, s.availability);
    read_noise(top, s);
    const Fields guidance = read_guidance(top, s.guidance);
    const Fields filter = read_filter(top, s.navigation);
    if (reader_.failed()) return reader_.error();
    check_closed_loop_stable(guidance, filter, s);
    check_edge_substeps(top, filter, s);
    if (reader_.failed()) return reader_.error();
    check_setup_work(top, s);
    if (reader_.failed()) return reader_.error();
    city_.finish(s);  // reads map.source; endpoints and limits into the local frame
    if (reader_.failed()) return reader_.error();

    for (const auto& [key, p, mark] :
         {std::tuple{"start", s.start, s.start_mark}, std::tuple{"goal", s.goal, s.goal_mark}}) {
      if (auto reason = outside_reason(s.lattice, p)) {
        return make_error(ErrorCode::kInvalidInput, location(source_, mark) + "key '" + key +
                                                        "': " + format_vec3(p) +
                                                        " is outside the map: " + *reason);
      }
    }
    return s;
  }

 private:
  void read_name(const Fields& top, Scenario& s) {
    reader_.string(top, "name", s.name);
    if (!reader_.failed() && s.name.empty()) {
      reader_.fail(*top.find("name"), "name", "expected a non-empty name");
    }
    reader_.string(top, "description", s.description);
    // Both are printed and the name names output files: a quoted "\e[2J" or "\0" in them would
    // rewrite a terminal or cut a path. (Names used in paths also pass through safe_file_name.)
    // The description may hold line breaks and tabs; the name is one line.
    for (const auto& [key, text, breaks] :
         {std::tuple{"name", &s.name, false}, {"description", &s.description, true}}) {
      if (reader_.failed() || !top.has(key)) continue;
      const bool allow_breaks = breaks;
      if (std::any_of(text->begin(), text->end(), [&](char c) {
            return ((unsigned char)(c) < 0x20 || c == 0x7f) &&
                   !(allow_breaks && (c == '\n' || c == '\t'));
          })) {
        reader_.fail(*top.find(key), key,
                     std::string("expected text without control characters (escape, NUL") +
                         (allow_breaks ? ")" : ", line breaks)") + ", got \"" +
                         escaped_excerpt(*text, 40) + "\"");
      }
    }
  }

  void read_map(const Fields& top, Scenario& s) {
    const Fields map = reader_.map(top, "map", {"origin", "resolution", "size"});
    for (const char* key : {"origin", "resolution", "size"}) reader_.require(map, key);
    reader_.vec3(map, "origin", kCoordinate, s.lattice.origin);
    reader_.vec3(map, "resolution", kResolution, s.lattice.resolution);
    const YAML::Node* size = reader_.value_of(map, "size");
    if (size == nullptr) return;
    const std::string path = map.path_of("size");
    const auto max_int = std::numeric_limits<int>::max();
    if (!size->IsSequence() || size->size() != 3) {
      reader_.fail(
          size->IsNull() ? *map.find_key("size") : *size, path,
          "expected a list of 3 integers >= 1 (nodes per axis), got " + yaml::describe(*size));
      return;
    }
    std::array<int, 3> n{};
    for (std::size_t a = 0; a < 3; ++a) {
      const auto v =
          reader_.integer_node((*size)[a], path + "[" + std::to_string(a) + "]", 1, max_int);
      if (!v) return;
      n[a] = int(*v);
    }
    s.lattice.size = {n[0], n[1], n[2]};
    check_lattice(map, *size, s.lattice);
  }

  void check_lattice(const Fields& map, const YAML::Node& size, const LatticeGeometry& g) {
    if (reader_.failed()) return;
    const Vec3 far =
        g.origin + Vec3((g.size.i - 1) * g.resolution.x(), (g.size.j - 1) * g.resolution.y(),
                        (g.size.k - 1) * g.resolution.z());
    if (!far.allFinite()) {
      reader_.fail(size, map.path_of("size"),
                   "the map's far corner origin + (size - 1) * resolution is not a finite number");
      return;
    }
    // i * j fits in 62 bits; only the third factor can overflow 64.
    const std::uint64_t columns = std::uint64_t(g.size.i) * std::uint64_t(g.size.j);
    const bool overflow =
        columns > std::numeric_limits<std::uint64_t>::max() / std::uint64_t(g.size.k);
    const double approx_nodes = double(columns) * double(g.size.k);
    const std::uint64_t limit = std::min<std::uint64_t>(
        limits_.max_nodes, std::numeric_limits<NodeId>::max());  // ids must fit a NodeId
    if (!overflow && columns * std::uint64_t(g.size.k) <= limit) return;
    const std::string count =
        overflow ? format_number(approx_nodes) : std::to_string(columns * std::uint64_t(g.size.k));
    reader_.fail(size, map.path_of("size"),
                 std::to_string(g.size.i) + " x " + std::to_string(g.size.j) + " x " +
                     std::to_string(g.size.k) + " = " + count +
                     " nodes is more than the limit of " + std::to_string(limit) +
                     " (planning it would need about " +
                     format_bytes(approx_nodes * double(kApproxBytesPerNode)) + " of memory at ~" +
                     std::to_string(kApproxBytesPerNode) +
                     " bytes per node for the map, availability maps, distance field, cost-to-go "
                     "and search tables); use a coarser resolution or a smaller map, or raise "
                     "the node limit (--max-nodes)");
  }

  void read_terrain(const Fields& top, Scenario& s) {
    const YAML::Node* terrain = reader_.value_of(top, "terrain");
    if (terrain == nullptr) return;
    if (terrain->IsScalar() && terrain->Scalar() == "none") {
      s.terrain_elevation = std::nullopt;
      return;
    }
    if (!terrain->IsMap()) {
      reader_.fail(terrain->IsNull() ? *top.find_key("terrain") : *terrain, "terrain",
                   "expected a map with key elevation, or none (no terrain), got " +
                       yaml::describe(*terrain));
      return;
    }
    const Fields fields = reader_.map(top, "terrain", {"elevation"});
    reader_.number(fields, "elevation", kCoordinate, s.terrain_elevation);
  }

  void read_obstacles(const Fields& top, Scenario& s) {
    const YAML::Node* list = reader_.value_of(top, "obstacles");
    if (list == nullptr ||
        !reader_.expect_list(*list, "obstacles", "obstacles ({box: ..., label: ...})",
                             top.find_key("obstacles"))) {
      return;
    }
    if (!within_count(*list, "obstacles", list->size(), limits_.max_obstacles, "obstacles")) {
      return;
    }
    std::size_t index = 0;
    for (const YAML::Node& item : *list) {
      const std::string path = "obstacles[" + std::to_string(index++) + "]";
      const Fields obstacle = reader_.map(item, path, {"box", "label", "occupancy"});
      if (const YAML::Node* occupancy = reader_.value_of(obstacle, "occupancy")) {
        reader_.fail(*obstacle.find_key("occupancy"), obstacle.path_of("occupancy"),
                     "occupancy files (" + yaml::describe(*occupancy) +
                         ") are not supported yet by this version; the supported obstacle "
                         "format is a box: {box: {min: [x, y, z], max: [x, y, z]}, label: "
                         "building|other}");
        return;
      }
      reader_.require(obstacle, "box");
      const Fields box = reader_.map(obstacle, "box", {"min", "max"});
      reader_.require(box, "min");
      reader_.require(box, "max");
      BoxObstacle b;
      reader_.vec3(box, "min", kCoordinate, b.min);
      reader_.vec3(box, "max", kCoordinate, b.max);
      if (reader_.failed()) return;
      for (int a = 0; a < 3; ++a) {
        if (b.min[a] > b.max[a]) {
          constexpr std::array<const char*, 3> kAxes = {"x", "y", "z"};
          reader_.fail(*box.find("min"), box.path_of("min"),
                       std::string("min must not exceed max on any axis, but on ") +
                           kAxes[std::size_t(a)] + " min = " + format_number(b.min[a]) +
                           " > max = " + format_number(b.max[a]));
          return;
        }
      }
      std::string label = "building";
      reader_.string(obstacle, "label", label);
      if (reader_.failed()) return;
      if (label == "building") {
        b.label = Label::kBuilding;
      } else if (label == "other") {
        b.label = Label::kOther;
      } else {
        reader_.fail(*obstacle.find("label"), obstacle.path_of("label"),
                     "expected building or other, got " + yaml::describe(*obstacle.find("label")));
        return;
      }
      s.boxes.push_back(b);
    }
  }

  bool within_count(const YAML::Node& list, const char* key, std::size_t count, std::size_t limit,
                    const char* what) {
    if (count <= limit) return true;
    reader_.fail(list, key,
                 std::to_string(count) + " " + what + " are more than the limit of " +
                     std::to_string(limit) + " (a scenario's set-up must stay bounded)");
    return false;
  }

  // The set-up's work the scenario asks for, refused before any of it is done: labelling the
  // boxes (their nodes inside the lattice) and the landmark visibility map (nodes x landmarks).
  void check_setup_work(const Fields& top, const Scenario& s) {
    const LatticeGeometry& g = s.lattice;
    const std::array<int, 3> sizes = {g.size.i, g.size.j, g.size.k};
    double visits = 0.0;
    for (const BoxObstacle& b : s.boxes) {
      double nodes = 1.0;
      for (int a = 0; a < 3; ++a) {
        const double first = std::max(0.0, std::ceil((b.min[a] - g.origin[a]) / g.resolution[a]));
        const double last = std::min(double(sizes[std::size_t(a)] - 1),
                                     std::floor((b.max[a] - g.origin[a]) / g.resolution[a]));
        nodes *= std::max(0.0, last - first + 1.0);
      }
      visits += nodes;
    }
    // Boxes and landmarks may come from other keys than these (a city map): point at the key
    // when it is there.
    const auto fail_at_key = [&](const char* key, const std::string& what) {
      if (const YAML::Node* node = top.find(key)) {
        reader_.fail(*node, key, what);
      } else {
        reader_.fail_at(YAML::Mark::null_mark(), what);
      }
    };
    if (visits > limits_.max_box_node_visits) {
      fail_at_key("obstacles",
                  "the boxes cover " + readable_number(visits) +
                      " lattice nodes in all (counting overlaps), more than the limit of " +
                      readable_number(limits_.max_box_node_visits) +
                      " (labelling the map would take minutes): fewer or smaller boxes");
      return;
    }
    const double pairs = double(g.node_count()) * double(s.landmarks.size());
    if (pairs > limits_.max_landmark_pairs) {
      fail_at_key("landmarks",
                  std::to_string(s.landmarks.size()) + " landmarks x " +
                      std::to_string(g.node_count()) + " nodes = " + readable_number(pairs) +
                      " visibility tests, more than the limit of " +
                      readable_number(limits_.max_landmark_pairs) +
                      " (the landmark map's set-up would take minutes): fewer landmarks or a "
                      "coarser map");
    }
  }

  void read_landmarks(const Fields& top, Scenario& s) {
    const YAML::Node* list = reader_.value_of(top, "landmarks");
    if (list == nullptr ||
        !reader_.expect_list(*list, "landmarks", "points [x, y, z]", top.find_key("landmarks"))) {
      return;
    }
    if (!within_count(*list, "landmarks", list->size(), limits_.max_landmarks, "landmarks")) {
      return;
    }
    std::size_t index = 0;
    for (const YAML::Node& item : *list) {
      const auto p =
          reader_.vec3_node(item, "landmarks[" + std::to_string(index++) + "]", kCoordinate);
      if (!p) return;
      s.landmarks.push_back(*p);
    }
  }

  void read_endpoint(const Fields& top, const char* key, Vec3& out, SourceMark& mark) {
    reader_.vec3(top, key, kCoordinate, out);
    if (const YAML::Node* node = top.find(key)) {
      const YAML::Mark m = node->IsNull() ? top.find_key(key)->Mark() : node->Mark();
      if (!m.is_null()) mark = {m.line + 1, m.column + 1};
    }
  }

  void read_vehicle(const Fields& top, VehicleParams& v) {
    const Fields vehicle = reader_.map(top, "vehicle", {"speed", "safety_distance", "initial_std"});
    reader_.number(vehicle, "speed", kSpeed, v.speed);
    reader_.vec3(vehicle, "safety_distance", kSafetyDistance, v.safety_distance);
    const Fields initial = reader_.map(vehicle, "initial_std", {"position", "velocity"});
    reader_.vec3(initial, "position", kInitialPositionStd, v.initial_position_std);
    reader_.vec3(initial, "velocity", kInitialVelocityStd, v.initial_velocity_std);
  }

  // A non-empty list of mode names, without repeats, as a bit mask over the mode enum.
  template <class Mode, class Parse>
  std::uint8_t read_mode_list(const Fields& modes, const char* key, Parse parse_mode, int count,
                              std::string& spelling) {
    const YAML::Node* list = reader_.value_of(modes, key);
    const std::string path = modes.path_of(key);
    if (list == nullptr || !reader_.expect_list(*list, path, "mode names", modes.find_key(key))) {
      return 0;
    }
    std::string expected;
    for (int m = 0; m < count; ++m) {
      expected += (m ? ", " : "") + std::string(to_string(Mode(m)));
    }
    if (list->size() == 0) {
      reader_.fail(*list, path, "expected at least one mode (" + expected + ")");
      return 0;
    }
    std::uint8_t mask = 0;
    std::size_t index = 0;
    for (const YAML::Node& item : *list) {
      const std::string item_path = path + "[" + std::to_string(index++) + "]";
      const auto name = reader_.string_node(item, item_path);
      if (!name) return 0;
      const std::optional<Mode> mode = parse_mode(*name);
      if (!mode) {
        reader_.fail(
            item, item_path,
            "unknown mode " + yaml::describe(item) + " (expected one of: " + expected + ")");
        return 0;
      }
      if ((mask & bit(*mode)) != 0) {
        reader_.fail(item, item_path, "mode " + *name + " is listed twice");
        return 0;
      }
      mask = std::uint8_t(mask | bit(*mode));
    }
    for (int m = 0; m < count; ++m) {
      if ((mask & bit(Mode(m))) == 0) continue;
      if (!spelling.empty() && spelling.back() != '=') spelling += ",";
      spelling += to_string(Mode(m));
    }
    return mask;
  }

  void read_modes(const Fields& top, ModeSet& set) {
    if (!top.has("modes")) return;
    const Fields modes = reader_.map(top, "modes", {"navigation", "guidance"});
    std::string navigation = "nav=";
    std::string guidance = "guid=";
    if (modes.has("navigation")) {
      set.navigation = read_mode_list<NavigationMode>(modes, "navigation", parse_navigation_mode,
                                                      kNavigationModeCount, navigation);
    } else {
      navigation += "ins,gps,optical_flow,landmark";
    }
    if (modes.has("guidance")) {
      set.guidance = read_mode_list<GuidanceMode>(modes, "guidance", parse_guidance_mode,
                                                  kGuidanceModeCount, guidance);
    } else {
      guidance += "waypoint,wall_following";
    }
    // The same spelling parse_mode_set reads, so that a report can name the set.
    set.name = navigation + ";" + guidance;
  }

  void read_availability(const Fields& top, AvailabilityParams& a) {
    const Fields availability =
        reader_.map(top, "availability",
                    {"gps_sky_view_deg", "camera_fov_deg", "optical_flow_max_elevation_variance",
                     "wall_range", "wall_angle_deg"});
    reader_.number(availability, "gps_sky_view_deg", kAngleUpTo180, a.gps_sky_view_deg);
    reader_.numbers(availability, "camera_fov_deg", kFieldOfView, a.camera_fov_deg);
    reader_.number(availability, "optical_flow_max_elevation_variance", kElevationVariance,
                   a.optical_flow_max_elevation_variance);
    reader_.number(availability, "wall_range", kWallRange, a.wall_range);
    reader_.number(availability, "wall_angle_deg", kWallAngle, a.wall_angle_deg);
  }

  void read_noise(const Fields& top, Scenario& s) {
    // Measurement standard deviations must be > 0 so that every R is positive definite.
    const Fields noise = reader_.map(
        top, "noise",
        {"accel_std", "gps_std", "optical_flow_std", "landmark_std", "range_std", "bias_walk_std"});
    NavigationParams& n = s.navigation;
    reader_.number(noise, "accel_std", kAccelStd, n.accel_std);
    reader_.numbers(noise, "gps_std", kMeasurementStd, n.gps_std);
    reader_.numbers(noise, "optical_flow_std", kMeasurementStd, n.optical_flow_std);
    reader_.number(noise, "landmark_std", kMeasurementStd, n.landmark_std);
    reader_.number(noise, "range_std", kMeasurementStd, s.guidance.range_std);
    reader_.number(noise, "bias_walk_std", kProcessStd, n.bias_walk_std);
  }

  // Returns the section, for the checks that span sections.
  Fields read_guidance(const Fields& top, GuidanceParams& g) {
    Fields guidance = reader_.map(top, "guidance", {"kp", "kd", "execution_model", "process_std"});
    reader_.number(guidance, "kp", kGain, g.kp);
    reader_.number(guidance, "kd", kGain, g.kd);
    reader_.number(guidance, "process_std", kProcessStd, g.process_std);
    const YAML::Node* model = reader_.value_of(guidance, "execution_model");
    if (model == nullptr) return guidance;
    // Spelled out here rather than with parse_execution_model so that reading a scenario does
    // not need the guidance library.
    const auto name = reader_.string_node(*model, guidance.path_of("execution_model"),
                                          guidance.find_key("execution_model"));
    if (!name) return guidance;
    if (*name == "joint") {
      g.execution_model = ExecutionModelKind::kJoint;
    } else if (*name == "paper") {
      g.execution_model = ExecutionModelKind::kPaper;
    } else {
      reader_.fail(*model, guidance.path_of("execution_model"),
                   "expected joint or paper, got " + yaml::describe(*model));
    }
    return guidance;
  }

  // The guidance laws are stepped with explicit Euler at the filter's sub-step h (MODEL.md
  // section 5): per axis e <- [1 h; -h kp, 1 - h kd] e, or with kp = 0 on the axes wall following
  // does not servo. Gains or a sub-step for which that step grows the error would make E grow
  // without bound (or turn indefinite under the paper model) on any edge, so they are refused
  // here rather than planned with.
  void check_closed_loop_stable(const Fields& guidance, const Fields& filter, const Scenario& s) {
    const double h = s.navigation.substep_s;
    const double kp = s.guidance.kp;
    const double kd = s.guidance.derivative_gain();
    // Spectral radius of [1 h; -h kp, 1 - h kd]: trace t, determinant d.
    const double t = 2.0 - h * kd;
    const double d = 1.0 - h * kd + h * h * kp;
    const double discriminant = 0.25 * t * t - d;
    const double radius =
        discriminant < 0.0 ? std::sqrt(d) : std::abs(0.5 * t) + std::sqrt(discriminant);
    const double free_axis = std::abs(1.0 - h * kd);  // the eigenvalue besides 1 when kp = 0
    if (radius < 1.0 && free_axis <= 1.0) return;
    const char* key = guidance.has("kp") ? "kp" : guidance.has("kd") ? "kd" : nullptr;
    const std::string what =
        "the guidance loop is unstable at the filter's sub-step: with kp = " + readable_number(kp) +
        " 1/s^2, kd = " + readable_number(kd) + " 1/s and h = " + readable_number(h) +
        " s one step multiplies the flown error by up to " +
        readable_number(std::max(radius, free_axis)) +
        "; expected kp h < kd and kp h^2 - 2 kd h + 4 > 0 (smaller gains or filter.substep_s)";
    if (key != nullptr) {
      reader_.fail(*guidance.find(key), guidance.path_of(key), what);
    } else if (filter.has("substep_s")) {
      reader_.fail(*filter.find("substep_s"), filter.path_of("substep_s"), what);
    } else {
      // Unreachable with the defaults (they are stable), kept so that a change of them fails
      // loudly instead of planning with a diverging loop.
      reader_.fail_at(YAML::Mark::null_mark(), "guidance: " + what);
    }
  }

  // The longest lattice edge (the diagonal) in sub-steps, bounded so that a slow vehicle on a
  // coarse lattice with a fine step cannot make one edge (or the set-up) take minutes.
  void check_edge_substeps(const Fields& top, const Fields& filter, const Scenario& s) {
    const double edge_m = s.lattice.resolution.norm();
    const double duration_s = edge_m / s.vehicle.speed;
    const double substeps = std::ceil(duration_s / s.navigation.substep_s);
    if (substeps <= kMaxSubstepsPerEdge) return;
    const std::string what =
        "a diagonal lattice edge of " + readable_number(edge_m) + " m at " +
        readable_number(s.vehicle.speed) + " m/s takes " + readable_number(duration_s) + " s, " +
        readable_number(substeps) + " filter sub-steps of " +
        readable_number(s.navigation.substep_s) + " s (at most " +
        readable_number(kMaxSubstepsPerEdge) +
        "); expected a higher vehicle.speed, a longer filter.substep_s or a finer map.resolution";
    const Fields vehicle = reader_.map(top, "vehicle", {"speed", "safety_distance", "initial_std"});
    if (vehicle.has("speed")) {
      reader_.fail(*vehicle.find("speed"), vehicle.path_of("speed"), what);
    } else if (filter.has("substep_s")) {
      reader_.fail(*filter.find("substep_s"), filter.path_of("substep_s"), what);
    } else {
      const Fields map = reader_.map(top, "map", {"origin", "resolution", "size"});
      reader_.fail(*map.find("resolution"), map.path_of("resolution"), what);
    }
  }

  // Returns the section, for the checks that span sections.
  Fields read_filter(const Fields& top, NavigationParams& n) {
    Fields filter = reader_.map(
        top, "filter", {"bias_state", "initial_bias_std", "substep_s", "gps_period_substeps"});
    reader_.boolean(filter, "bias_state", n.bias_state);
    reader_.number(filter, "initial_bias_std", kProcessStd, n.initial_bias_std);
    reader_.number(filter, "substep_s", kSubstep, n.substep_s);
    reader_.integer(filter, "gps_period_substeps", 1, kMaxGpsPeriod, n.gps_period_substeps);
    return filter;
  }

  yaml::Reader reader_;
  std::string source_;
  ScenarioLimits limits_;
  city_keys::CityScenarioReader city_;
};

Error syntax_error(const std::string& source, const YAML::Exception& e) {
  std::string message = yaml::printable_excerpt(e.msg, 200);
  const bool known = !e.mark.is_null() && e.mark.line >= 0;
  const std::string where = known ? source + ":" + std::to_string(e.mark.line + 1) + ":" +
                                        std::to_string(e.mark.column + 1) + ": "
                                  : source + ": ";
  return make_error(ErrorCode::kInvalidInput, where + "YAML syntax error: " + message);
}

// yaml-cpp 0.7's LoadAll never returns, allocating without bound, when a document starts with
// a token that starts no value (a ',' at block level, e.g. the one-byte file ","; yaml-cpp issue
// 1040): its parser reports an empty document there without consuming the token, again and
// again. Found by fuzzing (docs/reliability.md). Walking the documents once with a handler that
// builds nothing finds such a stall, a document starting where the previous one started, before
// LoadAll runs; every document that makes progress consumes at least one token.
// The same walk counts the values (scalars, nulls, aliases, lists and maps): yaml-cpp's node
// tree costs ~500 bytes a value, so a long flow list is refused before LoadAll builds it.
class DocumentStarts final : public YAML::EventHandler {
 public:
  void OnDocumentStart(const YAML::Mark& mark) override { last_start = mark; }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override { ++values; }
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override { ++values; }
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t,
                const std::string&) override {
    ++values;
  }
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {
    ++values;
  }
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {
    ++values;
  }
  void OnMapEnd() override {}

  YAML::Mark last_start = YAML::Mark::null_mark();
  std::size_t values = 0;
};

struct DocumentWalk {
  std::optional<YAML::Mark> stall;  // where the parser stalls, if it does
  std::size_t values = 0;
};

// Where the parser stalls, and how many values the documents hold. Throws YAML::Exception on a
// syntax error, as LoadAll would.
DocumentWalk walk_documents(const std::string& text) {
  std::istringstream stream(text);
  YAML::Parser parser(stream);
  DocumentStarts handler;
  std::optional<int> previous_pos;
  while (parser.HandleNextDocument(handler)) {
    if (previous_pos && handler.last_start.pos == *previous_pos) {
      return {handler.last_start, handler.values};
    }
    previous_pos = handler.last_start.pos;
  }
  return {std::nullopt, handler.values};
}

Result<Scenario> parse_checked(const std::string& text, const std::string& source,
                               const ScenarioLimits& limits) {
  if (text.size() > limits.max_file_bytes) {
    return make_error(ErrorCode::kInvalidInput,
                      source + ": the file is " + format_bytes(double(text.size())) +
                          ", more than the " + format_bytes(double(limits.max_file_bytes)) +
                          " a scenario may have");
  }
  if (Status s = yaml::check_text(text, source, limits.max_nesting_depth); !s) return s.error();
  const std::string empty_message =
      source + ":1:1: the file is empty: a scenario needs at least name, map, start and goal";
  if (text.find_first_not_of(" \t\r\n") == std::string::npos) {
    return make_error(ErrorCode::kInvalidInput, empty_message);
  }
  std::vector<YAML::Node> documents;
  try {
    const DocumentWalk walk = walk_documents(text);
    if (walk.values > limits.max_yaml_values) {
      return make_error(ErrorCode::kInvalidInput,
                        source + ": the file holds " + std::to_string(walk.values) +
                            " YAML values (scalars, lists and maps), more than the " +
                            std::to_string(limits.max_yaml_values) + " a scenario may have");
    }
    if (const std::optional<YAML::Mark> stall = walk.stall) {
      const std::size_t pos = std::size_t(stall->pos);
      const std::string token = pos < text.size() ? std::string(1, text[pos]) : std::string();
      return make_error(ErrorCode::kInvalidInput,
                        source + ":" + std::to_string(stall->line + 1) + ":" +
                            std::to_string(stall->column + 1) + ": YAML syntax error: '" +
                            yaml::printable_excerpt(token, 8) + "' cannot start a value here");
    }
    documents = YAML::LoadAll(text);
  } catch (const YAML::Exception& e) {
    return syntax_error(source, e);
  }
  if (documents.empty() || (documents.size() == 1 && documents[0].IsNull())) {
    return make_error(ErrorCode::kInvalidInput,
                      empty_message + " (it holds only comments or an empty document)");
  }
  if (documents.size() > 1) {
    const YAML::Mark m = documents[1].Mark();
    return make_error(ErrorCode::kInvalidInput,
                      (m.is_null() ? source + ": "
                                   : source + ":" + std::to_string(m.line + 1) + ":" +
                                         std::to_string(m.column + 1) + ": ") +
                          "a second YAML document: a scenario file holds exactly one");
  }
  const YAML::Node& root = documents[0];
  if (!root.IsMap()) {
    const YAML::Mark m = root.Mark();
    return make_error(ErrorCode::kInvalidInput,
                      source + ":" + std::to_string(m.line + 1) + ":" +
                          std::to_string(m.column + 1) +
                          ": expected a map at the top level (keys name, map, start, goal, "
                          "...), got " +
                          yaml::describe(root));
  }
  return ScenarioParser(source, limits).parse(root);
}

// Labels of the nodes whose coordinate lies in [lo, hi] on axis `a` do not change when the
// interval is cut to one resolution beyond the lattice, and the cut keeps the map's index
// arithmetic within int range for boxes kilometres away.
bool clip_to_lattice(const LatticeGeometry& g, double& lo, double& hi, int a, int size) {
  const double first = g.origin[a] - g.resolution[a];
  const double last = g.origin[a] + size * g.resolution[a];
  lo = std::max(lo, first);
  hi = std::min(hi, last);
  return lo <= hi;
}

}  // namespace

std::size_t physical_memory_bytes() {
  const long pages = sysconf(_SC_PHYS_PAGES);
  const long page_size = sysconf(_SC_PAGE_SIZE);
  if (pages <= 0 || page_size <= 0) return 0;
  return std::size_t(pages) * std::size_t(page_size);
}

std::size_t default_max_nodes() {
  const std::size_t memory = physical_memory_bytes();
  if (memory == 0) return 200'000'000;
  return memory / 2 / kApproxBytesPerNode;
}

Result<Scenario> parse_scenario(const std::string& yaml_text, const std::string& source,
                                const ScenarioLimits& limits) {
  // yaml-cpp reports errors by throwing; none of it may escape, whatever the input.
  try {
    Result<Scenario> scenario = parse_checked(yaml_text, source, limits);
    // A stop while the city map was voxelized: the limit, not the file, is why it failed.
    if (limits.stop != nullptr && limits.stop->stopped()) {
      return make_error(ErrorCode::kBudgetExceeded, source + ": " + limits.stop->message());
    }
    return scenario;
  } catch (const YAML::Exception& e) {
    return syntax_error(source, e);
  } catch (const std::bad_alloc&) {
    return make_error(ErrorCode::kInvalidInput, source + ": out of memory while reading");
  } catch (const std::exception& e) {
    return make_error(ErrorCode::kInternal, source + ": unexpected error while reading: " +
                                                yaml::printable_excerpt(e.what(), 200));
  }
}

Result<Scenario> load_scenario(const std::string& path, const ScenarioLimits& limits) {
  auto text = read_regular_file(path, limits.max_file_bytes, "a scenario");
  if (!text) return text.error();
  return parse_scenario(*text, path, limits);
}

OccupancyMap build_occupancy_map(const Scenario& scenario, bool with_limits,
                                 const StopCondition* stop) {
  const LatticeGeometry& g = scenario.lattice;
  OccupancyMap map = scenario.city ? scenario.city->map : OccupancyMap(g);
  if (scenario.terrain_elevation && !scenario.city) {
    const double z = *scenario.terrain_elevation;
    if (z >= g.origin.z() - g.resolution.z()) {
      apply_flat_terrain(map, z);
    } else {
      // Entirely below the lattice: no node is ground, but heights are still measured from it.
      for (int j = 0; j < g.size.j; ++j) {
        for (int i = 0; i < g.size.i; ++i) map.set_terrain_elevation(i, j, z);
      }
    }
  }
  const std::array<int, 3> sizes = {g.size.i, g.size.j, g.size.k};
  for (BoxObstacle box : scenario.boxes) {
    if (stop_requested(stop, "labelled map (box obstacles)")) return map;
    bool overlaps = true;
    for (int a = 0; a < 3; ++a) {
      overlaps = overlaps && clip_to_lattice(g, box.min[a], box.max[a], a, sizes[std::size_t(a)]);
    }
    if (overlaps) apply_box(map, box);
  }
  if (with_limits) apply_airspace_limits(map, scenario.limits);
  return map;
}

Status check_endpoints(const Scenario& scenario, const OccupancyMap& map) {
  for (const auto& [key, p, mark] : {std::tuple{"start", scenario.start, scenario.start_mark},
                                     std::tuple{"goal", scenario.goal, scenario.goal_mark}}) {
    const std::string where = location(scenario.source, mark) + "key '" + key + "': ";
    const std::optional<NodeIndex> node = map.geometry().nearest(p);
    if (!node) {
      const auto reason = outside_reason(map.geometry(), p);
      return make_error(ErrorCode::kInvalidInput, where + format_vec3(p) + " is outside the map" +
                                                      (reason ? ": " + *reason : std::string()));
    }
    const Label label = map.label(*node);
    if (is_occupied(label)) {
      return make_error(ErrorCode::kNotPosable,
                        where + format_vec3(p) + " snaps to node " + format_node(*node) + " at " +
                            format_vec3(map.geometry().position(*node)) + ", which is occupied (" +
                            std::string(to_string(label)) + ")");
    }
  }
  return Ok{};
}

}  // namespace corridor
