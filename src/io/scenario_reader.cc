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

#include "city_map_reader.h"
#include "corridor/core/text.h"
#include "corridor/io/scenario.h"
#include "corridor/problem/city_map.h"
#include "corridor/problem/parameter_ranges.h"
#include "yaml_fields.h"

namespace corridor {
namespace {

using yaml::Bound;
using yaml::Fields;
using yaml::kAnyFinite;
using yaml::kNonNegative;
using yaml::kPositive;

using namespace ranges;  // NOLINT(google-build-using-namespace): the table of parameter_ranges.h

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

    // What the keys above checked where they were read, and what only the whole scenario shows
    // (endpoints outside the map once a city map placed them): the checks of a Scenario built in
    // code, with the same words.
    if (Status valid = validate(s); !valid) return valid.error();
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
    const std::string count = overflow ? shortest_number(approx_nodes)
                                       : std::to_string(columns * std::uint64_t(g.size.k));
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
                           kAxes[std::size_t(a)] + " min = " + shortest_number(b.min[a]) +
                           " > max = " + shortest_number(b.max[a]));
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

  // Reads the list `modes.<key>` into `mask` (kept as it is, the paper's modes, when the key is
  // absent; 0 after a refusal) and appends the names of the modes of `mask` to `spelling`.
  template <class Mode, class Parse>
  void read_mode_list(const Fields& modes, const char* key, Parse parse_mode, int count,
                      std::uint8_t& mask, std::string& spelling) {
    if (modes.has(key)) mask = listed_modes<Mode>(modes, key, parse_mode, count);
    for (int m = 0; m < count; ++m) {
      if ((mask & bit(Mode(m))) == 0) continue;
      if (!spelling.empty() && spelling.back() != '=') spelling += ",";
      spelling += to_string(Mode(m));
    }
  }

  // The modes listed at `modes.<key>` (a non-empty list of mode names, without repeats) as a bit
  // mask over the mode enum, 0 after a refusal.
  template <class Mode, class Parse>
  std::uint8_t listed_modes(const Fields& modes, const char* key, Parse parse_mode, int count) {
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
    return mask;
  }

  void read_modes(const Fields& top, ModeSet& set) {
    if (!top.has("modes")) return;
    const Fields modes = reader_.map(top, "modes", {"navigation", "guidance"});
    std::string navigation = "nav=";
    std::string guidance = "guid=";
    // No list: the paper's modes (ModeSet::paper()); an extension must be listed.
    read_mode_list<NavigationMode>(modes, "navigation", parse_navigation_mode, kNavigationModeCount,
                                   set.navigation, navigation);
    read_mode_list<GuidanceMode>(modes, "guidance", parse_guidance_mode, kGuidanceModeCount,
                                 set.guidance, guidance);
    // The same spelling parse_mode_set reads, so that a report can name the set.
    set.name = navigation + ";" + guidance;
  }

  // The keys of `section` with the registered modes' own keys appended (core/mode_descriptor.h).
  static std::vector<std::string_view> with_mode_keys(std::initializer_list<std::string_view> keys,
                                                      ModeParameter::Section section) {
    std::vector<std::string_view> out(keys);
    for (int m = 0; m < kNavigationModeCount; ++m) {
      for (const ModeParameter* p : section_parameters(NavigationMode(m), section)) {
        out.push_back(p->key);
      }
    }
    return out;
  }

  // The registered modes' own numbers of `section`, each with the range its descriptor declares.
  void read_mode_parameters(const Fields& fields, ModeParameter::Section section,
                            ModeParameterValues& values) {
    for (int m = 0; m < kNavigationModeCount; ++m) {
      const auto parameters = section_parameters(NavigationMode(m), section);
      for (std::size_t i = 0; i < parameters.size(); ++i) {
        const ModeParameter& p = *parameters[i];
        const Bound bound{p.min, p.max, p.min_open, p.max_open, p.range_text.data()};
        double value = values.value(NavigationMode(m), i);
        reader_.number(fields, p.key, bound, value);
        values.set(NavigationMode(m), i, value);
      }
    }
  }

  void read_availability(const Fields& top, AvailabilityParams& a) {
    const std::vector<std::string_view> keys =
        with_mode_keys({"gps_sky_view_deg", "camera_fov_deg", "optical_flow_max_elevation_variance",
                        "wall_range", "wall_angle_deg"},
                       ModeParameter::Section::kAvailability);
    const Fields availability = reader_.map(top, "availability", keys);
    reader_.number(availability, "gps_sky_view_deg", kAngleUpTo180, a.gps_sky_view_deg);
    reader_.numbers(availability, "camera_fov_deg", kFieldOfView, a.camera_fov_deg);
    reader_.number(availability, "optical_flow_max_elevation_variance", kElevationVariance,
                   a.optical_flow_max_elevation_variance);
    reader_.number(availability, "wall_range", kWallRange, a.wall_range);
    reader_.number(availability, "wall_angle_deg", kWallAngle, a.wall_angle_deg);
    read_mode_parameters(availability, ModeParameter::Section::kAvailability, a.mode_parameters);
  }

  void read_noise(const Fields& top, Scenario& s) {
    // Measurement standard deviations must be > 0 so that every R is positive definite.
    const std::vector<std::string_view> keys = with_mode_keys(
        {"accel_std", "gps_std", "optical_flow_std", "landmark_std", "range_std", "bias_walk_std"},
        ModeParameter::Section::kNoise);
    const Fields noise = reader_.map(top, "noise", keys);
    NavigationParams& n = s.navigation;
    reader_.number(noise, "accel_std", kAccelStd, n.accel_std);
    reader_.numbers(noise, "gps_std", kMeasurementStd, n.gps_std);
    reader_.numbers(noise, "optical_flow_std", kMeasurementStd, n.optical_flow_std);
    reader_.number(noise, "landmark_std", kMeasurementStd, n.landmark_std);
    reader_.number(noise, "range_std", kMeasurementStd, s.guidance.range_std);
    reader_.number(noise, "bias_walk_std", kProcessStd, n.bias_walk_std);
    read_mode_parameters(noise, ModeParameter::Section::kNoise, n.mode_parameters);
  }

  // Returns the section, for the checks that span sections.
  Fields read_guidance(const Fields& top, GuidanceParams& g) {
    Fields guidance = reader_.map(top, "guidance", {"kp", "kd", "execution_model", "process_std"});
    reader_.number(guidance, "kp", kGain, g.kp);
    reader_.number(guidance, "kd", kGain, g.kd);
    reader_.number(guidance, "process_std", kProcessStd, g.process_std);
    const YAML::Node* model = reader_.value_of(guidance, "execution_model");
    if (model == nullptr) return guidance;
    const auto name = reader_.string_node(*model, guidance.path_of("execution_model"),
                                          guidance.find_key("execution_model"));
    if (!name) return guidance;
    if (const std::optional<ExecutionModelKind> kind = parse_execution_model(*name)) {
      g.execution_model = *kind;
    } else {
      reader_.fail(*model, guidance.path_of("execution_model"),
                   "expected joint or paper, got " + yaml::describe(*model));
    }
    return guidance;
  }

  // The cross-parameter checks of validate(), pointed at the key the file wrote.
  void check_closed_loop_stable(const Fields& guidance, const Fields& filter, const Scenario& s) {
    const std::optional<std::string> unstable = closed_loop_instability(s);
    if (!unstable) return;
    const std::string& what = *unstable;
    const char* key = guidance.has("kp") ? "kp" : guidance.has("kd") ? "kd" : nullptr;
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

  void check_edge_substeps(const Fields& top, const Fields& filter, const Scenario& s) {
    const std::optional<std::string> excess = edge_substep_excess(s);
    if (!excess) return;
    const std::string& what = *excess;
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

}  // namespace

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

}  // namespace corridor
