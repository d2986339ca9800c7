#include <gtest/gtest.h>
#include <unistd.h>

#include <cctype>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "corridor/io/scenario.h"
#include "io/yaml_fields.h"

namespace corridor {
namespace {

const std::string kExamplePath = std::string(CORRIDOR_SOURCE_DIR) + "/scenarios/example.yaml";

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The 1-based line of the first line of `text` that starts with `prefix`.
int line_of(const std::string& text, const std::string& prefix) {
  std::istringstream in(text);
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (line.rfind(prefix, 0) == 0) return n;
  }
  return 0;
}

// Lines 1-7: the smallest valid scenario; every bad case below appends to it from line 8 on, or
// replaces one of its lines.
const std::string kMinimal =
    "name: t\n"
    "map:\n"
    "  origin: [0, 0, 0]\n"
    "  resolution: [1, 1, 1]\n"
    "  size: [10, 10, 10]\n"
    "start: [1, 1, 1]\n"
    "goal: [8, 8, 8]\n";

std::string replace_line(const std::string& text, int line, const std::string& with) {
  std::istringstream in(text);
  std::string out;
  std::string l;
  for (int n = 1; std::getline(in, l); ++n) out += (n == line ? with : l) + "\n";
  return out;
}

Result<Scenario> parse(const std::string& text, const ScenarioLimits& limits = {}) {
  return parse_scenario(text, "<string>", limits);
}

// The text must be refused with one line naming every one of `parts`.
void expect_refused(const std::string& text, const std::vector<std::string>& parts,
                    const ScenarioLimits& limits = {}) {
  const Result<Scenario> result = parse(text, limits);
  ASSERT_FALSE(result.ok()) << "accepted:\n" << text;
  const std::string& message = result.error().message;
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  EXPECT_EQ(message.rfind("<string>:", 0), 0u) << message;
  for (const std::string& part : parts) {
    EXPECT_NE(message.find(part), std::string::npos)
        << "message lacks '" << part << "': " << message << "\nfor:\n"
        << text;
  }
}

// --- The example and the defaults -------------------------------------------------------------

TEST(ScenarioReader, ExampleLoadsWithItsValues) {
  const Result<Scenario> result = load_scenario(kExamplePath);
  ASSERT_TRUE(result.ok()) << result.error().message;
  const Scenario& s = *result;
  EXPECT_EQ(s.name, "example-canyon");
  EXPECT_EQ(s.source, kExamplePath);
  EXPECT_NE(s.description.find("canyon"), std::string::npos);
  EXPECT_EQ(s.lattice.origin, Vec3(-100, -50, 0));
  EXPECT_EQ(s.lattice.resolution, Vec3(2, 2, 3));
  EXPECT_EQ(s.lattice.size, (NodeIndex{101, 101, 14}));
  ASSERT_TRUE(s.terrain_elevation.has_value());
  EXPECT_EQ(*s.terrain_elevation, 0.0);
  ASSERT_EQ(s.boxes.size(), 3u);
  EXPECT_EQ(s.boxes[0].min, Vec3(-40, 40, 0));
  EXPECT_EQ(s.boxes[0].max, Vec3(-6, 64, 21));
  EXPECT_EQ(s.boxes[0].label, Label::kBuilding);
  EXPECT_EQ(s.boxes[1].min, Vec3(6, 40, 0));
  EXPECT_EQ(s.boxes[2].label, Label::kOther);
  ASSERT_EQ(s.landmarks.size(), 2u);
  EXPECT_EQ(s.landmarks[1], Vec3(-20, 85, 0));
  EXPECT_EQ(s.start, Vec3(0, 0, 12));
  EXPECT_EQ(s.goal, Vec3(0, 100, 12));
  const std::string text = read_text(kExamplePath);
  EXPECT_EQ(s.start_mark.line, line_of(text, "start:"));
  EXPECT_EQ(s.start_mark.column, 8);
  EXPECT_EQ(s.goal_mark.line, line_of(text, "goal:"));
  EXPECT_EQ(s.vehicle.speed, 3.5);
  EXPECT_EQ(s.vehicle.safety_distance, Vec3(8, 8, 6));
  EXPECT_EQ(s.vehicle.initial_position_std, Vec3(2, 2, 2));
  EXPECT_EQ(s.vehicle.initial_velocity_std, Vec3(0.4, 0.4, 0.4));
  EXPECT_EQ(s.modes.navigation, 0x0f);
  EXPECT_EQ(s.modes.guidance, 0x03);
  EXPECT_EQ(s.availability.gps_sky_view_deg, 90.0);
  EXPECT_EQ(s.availability.camera_fov_deg, (std::array<double, 2>{60, 60}));
  EXPECT_EQ(s.availability.wall_range, 15.0);
  EXPECT_EQ(s.availability.wall_angle_deg, 30.0);
  EXPECT_EQ(s.navigation.accel_std, 1.0);
  EXPECT_EQ(s.navigation.gps_std, (std::array<double, 6>{0.2, 0.2, 0.5, 0.1, 0.1, 0.2}));
  EXPECT_EQ(s.navigation.optical_flow_std, (std::array<double, 3>{0.02, 0.02, 0.04}));
  EXPECT_EQ(s.navigation.landmark_std, 0.03);
  EXPECT_EQ(s.navigation.bias_walk_std, 0.6);
  EXPECT_FALSE(s.navigation.bias_state);
  EXPECT_EQ(s.navigation.substep_s, 0.1);
  EXPECT_EQ(s.navigation.gps_period_substeps, 5);
  EXPECT_EQ(s.guidance.range_std, 0.1);
  EXPECT_EQ(s.guidance.kp, 0.1);
  ASSERT_TRUE(s.guidance.kd.has_value());
  EXPECT_DOUBLE_EQ(*s.guidance.kd, 1.4 * std::sqrt(0.1));
  EXPECT_EQ(s.guidance.execution_model, ExecutionModelKind::kJoint);
}

TEST(ScenarioReader, ExampleMapHasTheCountedLabels) {
  const Result<Scenario> s = load_scenario(kExamplePath);
  ASSERT_TRUE(s.ok()) << s.error().message;
  const OccupancyMap map = build_occupancy_map(*s);
  // Counted by hand from the boxes on the 2 x 2 x 3 m lattice: each building spans 18 x 13 nodes
  // (x -40..-6, y 40..64) over 8 layers (z 0..21); the trees 11 x 16 nodes over 4 layers (z 0..9).
  // Boxes come after the terrain, so their bottom layer is theirs, not ground.
  std::size_t building = 0, other = 0, ground = 0;
  for (const Label l : map.labels()) {
    building += l == Label::kBuilding;
    other += l == Label::kOther;
    ground += l == Label::kGround;
  }
  EXPECT_EQ(building, 2u * 18u * 13u * 8u);
  EXPECT_EQ(other, 11u * 16u * 4u);
  EXPECT_EQ(ground, 101u * 101u - 2u * 18u * 13u - 11u * 16u);
  EXPECT_EQ(map.label(NodeIndex{47, 45, 7}), Label::kBuilding);  // x = -6, y = 40, z = 21
  EXPECT_EQ(map.label(NodeIndex{48, 45, 7}), Label::kFree);      // x = -4: in the canyon
  EXPECT_EQ(map.label(NodeIndex{47, 45, 8}), Label::kFree);      // z = 24: above the roof
  EXPECT_TRUE(check_endpoints(*s, map).ok());
}

TEST(ScenarioReader, OmittedKeysTakeTheBenchmarkValues) {
  const Result<Scenario> result = parse(kMinimal);
  ASSERT_TRUE(result.ok()) << result.error().message;
  const Scenario& s = *result;
  // docs/model.md's benchmark values, written out here independently of the struct defaults.
  EXPECT_EQ(s.description, "");
  ASSERT_TRUE(s.terrain_elevation.has_value());
  EXPECT_EQ(*s.terrain_elevation, 0.0);
  EXPECT_TRUE(s.boxes.empty());
  EXPECT_TRUE(s.landmarks.empty());
  EXPECT_EQ(s.vehicle.speed, 3.5);
  EXPECT_EQ(s.vehicle.safety_distance, Vec3(8, 8, 6));
  EXPECT_EQ(s.vehicle.initial_position_std, Vec3(2, 2, 2));
  EXPECT_EQ(s.vehicle.initial_velocity_std, Vec3(0.4, 0.4, 0.4));
  EXPECT_EQ(s.modes.navigation, 0x0f);
  EXPECT_EQ(s.modes.guidance, 0x03);
  EXPECT_EQ(s.availability.gps_sky_view_deg, 90.0);
  EXPECT_EQ(s.availability.camera_fov_deg, (std::array<double, 2>{60, 60}));
  EXPECT_EQ(s.availability.optical_flow_max_elevation_variance, 0.0);
  EXPECT_EQ(s.availability.wall_range, 15.0);
  EXPECT_EQ(s.availability.wall_angle_deg, 30.0);
  EXPECT_EQ(s.navigation.accel_std, 1.0);
  EXPECT_EQ(s.navigation.gps_std, (std::array<double, 6>{0.2, 0.2, 0.5, 0.1, 0.1, 0.2}));
  EXPECT_EQ(s.navigation.optical_flow_std, (std::array<double, 3>{0.02, 0.02, 0.04}));
  EXPECT_EQ(s.navigation.landmark_std, 0.03);
  EXPECT_EQ(s.navigation.substep_s, 0.1);
  EXPECT_EQ(s.navigation.gps_period_substeps, 5);
  EXPECT_FALSE(s.navigation.bias_state);
  EXPECT_EQ(s.guidance.kp, 0.1);
  EXPECT_FALSE(s.guidance.kd.has_value());  // 1.4 sqrt(kp), derived by the guidance module
  EXPECT_EQ(s.guidance.range_std, 0.1);
  EXPECT_EQ(s.guidance.process_std, 0.0);
  EXPECT_EQ(s.guidance.execution_model, ExecutionModelKind::kJoint);
  EXPECT_EQ(s.start_mark.line, 6);
  EXPECT_EQ(s.goal_mark.line, 7);
}

TEST(ScenarioReader, ExtensionsAndAlternativesAreRead) {
  const Result<Scenario> result =
      parse(kMinimal +
            "terrain: none\n"
            "modes: {navigation: [gps, ins], guidance: [waypoint]}\n"
            "guidance: {kp: 0.4, execution_model: paper, process_std: 0.05}\n"
            "filter: {bias_state: true, initial_bias_std: 0.02, substep_s: 0.05,"
            " gps_period_substeps: 10}\n"
            "noise: {bias_walk_std: 0}\n"
            "vehicle: {initial_std: {position: [0, 0, 0], velocity: [0, 0, 0]}}\n"
            "obstacles: []\n"
            "landmarks: []\n"
            "description: 'why: nothing'\n");
  ASSERT_TRUE(result.ok()) << result.error().message;
  const Scenario& s = *result;
  EXPECT_FALSE(s.terrain_elevation.has_value());
  EXPECT_EQ(s.modes.navigation, bit(NavigationMode::kIns) | bit(NavigationMode::kGps));
  EXPECT_EQ(s.modes.guidance, bit(GuidanceMode::kWaypoint));
  // The name is a spelling that the command line's mode-set parser reads back to the same set.
  const Result<ModeSet> reparsed = parse_mode_set(s.modes.name);
  ASSERT_TRUE(reparsed.ok()) << s.modes.name;
  EXPECT_EQ(reparsed->navigation, s.modes.navigation);
  EXPECT_EQ(reparsed->guidance, s.modes.guidance);
  EXPECT_EQ(s.guidance.kp, 0.4);
  EXPECT_EQ(s.guidance.execution_model, ExecutionModelKind::kPaper);
  EXPECT_EQ(s.guidance.process_std, 0.05);
  EXPECT_TRUE(s.navigation.bias_state);
  EXPECT_EQ(s.navigation.initial_bias_std, 0.02);
  EXPECT_EQ(s.navigation.substep_s, 0.05);
  EXPECT_EQ(s.navigation.gps_period_substeps, 10);
  EXPECT_EQ(s.navigation.bias_walk_std, 0.0);
  EXPECT_EQ(s.vehicle.initial_position_std, Vec3::Zero());
  EXPECT_EQ(s.description, "why: nothing");
}

TEST(ScenarioReader, OnlyNavigationModesGivenKeepsAllGuidanceModes) {
  const Result<Scenario> s = parse(kMinimal + "modes:\n  navigation: [ins]\n");
  ASSERT_TRUE(s.ok()) << s.error().message;
  EXPECT_EQ(s->modes.navigation, bit(NavigationMode::kIns));
  EXPECT_EQ(s->modes.guidance, 0x03);
  const Result<ModeSet> reparsed = parse_mode_set(s->modes.name);
  ASSERT_TRUE(reparsed.ok());
  EXPECT_EQ(reparsed->guidance, 0x03);
}

// --- Refusals: each names the key and its position -------------------------------------------

TEST(ScenarioReader, MessageFormatIsFileLineColumnKeyWhat) {
  const Result<Scenario> r = parse(kMinimal + "vehicle:\n  speed: -1\n");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kInvalidInput);
  EXPECT_EQ(r.error().message,
            "<string>:9:10: key 'vehicle.speed': expected a number in [0.01, 1000] (m/s), got -1");
}

TEST(ScenarioReader, RefusesUnknownKeysAtEveryLevel) {
  expect_refused(kMinimal + "colour: red\n", {":8:1:", "key 'colour'", "unknown key", "name"});
  expect_refused(replace_line(kMinimal, 5, "  size: [10, 10, 10]\n  centre: [0, 0, 0]"),
                 {":6:3:", "key 'map.centre'", "unknown key", "resolution"});
  expect_refused(kMinimal + "vehicle:\n  sped: 3\n", {":9:3:", "key 'vehicle.sped'", "speed"});
  expect_refused(kMinimal + "vehicle:\n  initial_std: {position: [1, 1, 1], velocty: [1, 1, 1]}\n",
                 {":9:", "key 'vehicle.initial_std.velocty'", "unknown key"});
  expect_refused(
      kMinimal + "obstacles:\n  - {box: {min: [0, 0, 0], max: [1, 1, 1]}, colour: red}\n",
      {":9:", "key 'obstacles[0].colour'", "unknown key"});
  expect_refused(kMinimal + "obstacles:\n  - box: {min: [0, 0, 0], max: [1, 1, 1], centre: 0}\n",
                 {":9:", "key 'obstacles[0].box.centre'", "unknown key"});
  expect_refused(kMinimal + "terrain: {elevation: 0, slope: 1}\n", {"key 'terrain.slope'"});
  expect_refused(kMinimal + "modes: {navigation: [ins], guidence: [waypoint]}\n",
                 {"key 'modes.guidence'"});
  expect_refused(kMinimal + "availability: {gps_sky_view: 90}\n",
                 {"key 'availability.gps_sky_view'"});
  expect_refused(kMinimal + "noise: {accel: 1}\n", {"key 'noise.accel'"});
  expect_refused(kMinimal + "guidance: {ki: 1}\n", {"key 'guidance.ki'"});
  expect_refused(kMinimal + "filter: {bias: true}\n", {"key 'filter.bias'"});
  expect_refused(kMinimal + "name: u\n", {":8:1:", "key 'name'", "appears twice", "line 1"});
  expect_refused(kMinimal + "[a]: 1\n", {":8:", "expected a key name"});
}

TEST(ScenarioReader, RefusesMissingRequiredKeys) {
  expect_refused(replace_line(kMinimal, 1, "# no name"), {"key 'name'", "required key is missing"});
  expect_refused(replace_line(kMinimal, 6, "# no start"), {"key 'start'", "missing"});
  expect_refused(replace_line(kMinimal, 7, "# no goal"), {"key 'goal'", "missing"});
  expect_refused(replace_line(kMinimal, 3, "  # no origin"),
                 {":4:3:", "key 'map.origin'", "missing"});
  expect_refused(replace_line(kMinimal, 4, "  # no resolution"),
                 {"key 'map.resolution'", "missing"});
  expect_refused(replace_line(kMinimal, 5, "  # no size"), {"key 'map.size'", "missing"});
  expect_refused("name: t\nstart: [1, 1, 1]\ngoal: [8, 8, 8]\n", {":1:1:", "key 'map'", "missing"});
  expect_refused(replace_line(kMinimal, 1, "name: ''"), {":1:7:", "key 'name'", "non-empty"});
  expect_refused(kMinimal + "obstacles:\n  - {label: building}\n",
                 {"key 'obstacles[0].box'", "missing"});
  expect_refused(kMinimal + "obstacles:\n  - {box: {min: [0, 0, 0]}}\n",
                 {"key 'obstacles[0].box.max'", "missing"});
}

TEST(ScenarioReader, RefusesWrongTypes) {
  expect_refused(
      kMinimal + "vehicle: {speed: fast}\n",
      {":8:18:", "key 'vehicle.speed'", "expected a number in [0.01, 1000] (m/s), got fast"});
  expect_refused(kMinimal + "vehicle: {speed: \"3.5\"}\n",
                 {"key 'vehicle.speed'", "quoted string"});
  expect_refused(kMinimal + "vehicle: {speed: [3.5]}\n",
                 {"key 'vehicle.speed'", "a list of 1 item"});
  expect_refused(kMinimal + "vehicle: {safety_distance: {x: 8}}\n",
                 {"key 'vehicle.safety_distance'",
                  "expected a list of 3 numbers in [0.001, 10000] (m), got a map"});
  expect_refused(kMinimal + "vehicle: [3.5]\n", {"key 'vehicle'", "expected a map", "a list"});
  expect_refused(kMinimal + "obstacles: {box: {min: [0, 0, 0], max: [1, 1, 1]}}\n",
                 {":8:12:", "key 'obstacles'", "expected a list", "got a map"});
  expect_refused(kMinimal + "landmarks: [0, 0, 0]\n", {"key 'landmarks[0]'", "list of 3 numbers"});
  expect_refused(kMinimal + "landmarks: [[1, 2, 3], [1, 2]]\n",
                 {"key 'landmarks[1]'", "got a list of 2 items"});
  expect_refused(replace_line(kMinimal, 6, "start: [1, 2]"),
                 {":6:8:", "key 'start'",
                  "expected a list of 3 numbers in [-1e8, 1e8] (m), got a list of 2 items"});
  expect_refused(replace_line(kMinimal, 7, "goal: [1, 2, 3, 4]"), {"key 'goal'", "4 items"});
  expect_refused(replace_line(kMinimal, 7, "goal: [1, b, 3]"), {"key 'goal[1]'", "got b"});
  expect_refused(replace_line(kMinimal, 1, "name: [a]"), {"key 'name'", "expected a text value"});
  expect_refused("name: t\nmap: 5\nstart: [1, 1, 1]\ngoal: [8, 8, 8]\n",
                 {":2:6:", "key 'map'", "expected a map"});
  expect_refused(kMinimal + "filter: {bias_state: yes}\n",
                 {"key 'filter.bias_state'", "expected true or false, got yes"});
  expect_refused(kMinimal + "filter: {gps_period_substeps: 2.5}\n",
                 {"key 'filter.gps_period_substeps'", "an integer in [1, 1000000]", "2.5"});
  expect_refused(kMinimal + "terrain: flat\n", {"key 'terrain'", "elevation", "none"});
  expect_refused(kMinimal + "terrain: {elevation: low}\n", {"key 'terrain.elevation'", "got low"});
  expect_refused(kMinimal + "modes: {navigation: ins}\n",
                 {"key 'modes.navigation'", "expected a list of mode names"});
  expect_refused(kMinimal + "vehicle: {speed: 0x10}\n", {"key 'vehicle.speed'", "got 0x10"});
}

TEST(ScenarioReader, NullValuesPointAtTheirKey) {
  // yaml-cpp places an empty value at whatever follows it; the message must name the key's line.
  expect_refused(kMinimal + "vehicle:\n  speed:\nnoise: {}\n",
                 {":9:3:", "key 'vehicle.speed'", "got nothing (null)"});
  expect_refused(kMinimal + "vehicle:\nnoise: {}\n", {":8:1:", "key 'vehicle'", "null"});
  expect_refused(kMinimal + "landmarks:\n", {":8:1:", "key 'landmarks'", "null"});
  expect_refused(kMinimal + "filter: {bias_state: ~}\n", {"key 'filter.bias_state'", "null"});
}

TEST(ScenarioReader, RefusesNonFiniteNumbers) {
  expect_refused(
      kMinimal + "vehicle: {speed: .nan}\n",
      {"key 'vehicle.speed'", "expected a finite number in [0.01, 1000] (m/s), got .nan"});
  expect_refused(replace_line(kMinimal, 6, "start: [.inf, 1, 1]"),
                 {":6:9:", "key 'start[0]'", "finite", ".inf"});
  expect_refused(replace_line(kMinimal, 3, "  origin: [-.Inf, 0, 0]"),
                 {"key 'map.origin[0]'", "finite"});
  expect_refused(replace_line(kMinimal, 3, "  origin: [0, NaN, 0]"),
                 {"key 'map.origin[1]'", "finite"});
  expect_refused(replace_line(kMinimal, 3, "  origin: [0, 0, 1e999]"),
                 {"key 'map.origin[2]'", "out of range"});
  expect_refused(kMinimal + "terrain: {elevation: .NAN}\n", {"key 'terrain.elevation'", "finite"});
}

TEST(ScenarioReader, RefusesValuesOutOfRange) {
  const std::string m = kMinimal;
  expect_refused(
      replace_line(m, 4, "  resolution: [0, 1, 1]"),
      {":4:16:", "key 'map.resolution[0]'", "expected a number in [0.01, 1000] (m), got 0"});
  expect_refused(replace_line(m, 4, "  resolution: [1, 1, -2]"), {"key 'map.resolution[2]'"});
  expect_refused(replace_line(m, 5, "  size: [0, 10, 10]"),
                 {":5:10:", "key 'map.size[0]'", "expected an integer >= 1, got 0"});
  expect_refused(replace_line(m, 5, "  size: [10, 10.5, 10]"), {"key 'map.size[1]'", "integer"});
  expect_refused(replace_line(m, 5, "  size: [10, 10, 1e1]"), {"key 'map.size[2]'", "integer"});
  expect_refused(replace_line(m, 5, "  size: [10, 10, 99999999999]"),
                 {"key 'map.size[2]'", "too large: at most 2147483647"});
  expect_refused(replace_line(m, 5, "  size: [10, 10, 99999999999999999999999]"),
                 {"key 'map.size[2]'", "too large"});
  expect_refused(replace_line(m, 5, "  size: 10"), {"key 'map.size'", "list of 3 integers"});
  expect_refused(m + "vehicle: {speed: 0}\n", {"key 'vehicle.speed'", "expected a number in ["});
  expect_refused(m + "vehicle: {safety_distance: [8, 0, 6]}\n",
                 {"key 'vehicle.safety_distance[1]'", ", got 0"});
  expect_refused(m + "vehicle: {initial_std: {position: [1, -1, 1]}}\n",
                 {"key 'vehicle.initial_std.position[1]'", ", got -1"});
  expect_refused(m + "vehicle: {initial_std: {velocity: [1, 1, -0.1]}}\n",
                 {"key 'vehicle.initial_std.velocity[2]'", "expected a number in [0, "});
  expect_refused(m + "noise: {accel_std: 0}\n",
                 {"key 'noise.accel_std'", "expected a number in ["});
  expect_refused(m + "noise: {gps_std: [0.2, 0.2, 0.5, 0.1, 0, 0.2]}\n",
                 {"key 'noise.gps_std[4]'", ", got 0"});
  expect_refused(m + "noise: {gps_std: [0.2, 0.2, 0.5, 0.1, 0.1]}\n",
                 {"key 'noise.gps_std'", "list of 6 numbers", "5 items"});
  expect_refused(m + "noise: {optical_flow_std: [0.02, -0.02, 0.04]}\n",
                 {"key 'noise.optical_flow_std[1]'"});
  expect_refused(m + "noise: {landmark_std: 0}\n",
                 {"key 'noise.landmark_std'", "expected a number in ["});
  expect_refused(m + "noise: {range_std: 0}\n",
                 {"key 'noise.range_std'", "expected a number in ["});
  expect_refused(m + "noise: {bias_walk_std: -1}\n",
                 {"key 'noise.bias_walk_std'", "expected a number in [0, "});
  expect_refused(m + "guidance: {kp: 0}\n", {"key 'guidance.kp'", "expected a number in ["});
  expect_refused(m + "guidance: {kd: -1}\n", {"key 'guidance.kd'", "expected a number in ["});
  expect_refused(m + "guidance: {process_std: -1}\n",
                 {"key 'guidance.process_std'", "expected a number in [0, "});
  expect_refused(m + "guidance: {execution_model: exact}\n",
                 {"key 'guidance.execution_model'", "expected joint or paper, got exact"});
  expect_refused(m + "availability: {camera_fov_deg: [0, 60]}\n",
                 {"key 'availability.camera_fov_deg[0]'", "in (0, 180)"});
  expect_refused(m + "availability: {camera_fov_deg: [60, 180]}\n",
                 {"key 'availability.camera_fov_deg[1]'", "in (0, 180)"});
  expect_refused(m + "availability: {camera_fov_deg: [60]}\n",
                 {"key 'availability.camera_fov_deg'", "list of 2 numbers"});
  expect_refused(m + "availability: {wall_range: 0}\n",
                 {"key 'availability.wall_range'", "expected a number in (0, "});
  expect_refused(m + "availability: {wall_angle_deg: 91}\n",
                 {"key 'availability.wall_angle_deg'", "in [0, 90], got 91"});
  expect_refused(m + "availability: {wall_angle_deg: -1}\n", {"key 'availability.wall_angle_deg'"});
  expect_refused(
      m + "availability: {optical_flow_max_elevation_variance: -0.1}\n",
      {"key 'availability.optical_flow_max_elevation_variance'", "expected a number in [0, "});
  expect_refused(m + "availability: {gps_sky_view_deg: 200}\n",
                 {"key 'availability.gps_sky_view_deg'", "in [0, 180]"});
  expect_refused(m + "filter: {substep_s: 0}\n",
                 {"key 'filter.substep_s'", "expected a number in ["});
  expect_refused(m + "filter: {gps_period_substeps: 0}\n", {"key 'filter.gps_period_substeps'"});
  expect_refused(m + "filter: {initial_bias_std: -1}\n", {"key 'filter.initial_bias_std'"});
  // Boundaries that are allowed.
  EXPECT_TRUE(parse(m + "availability: {wall_angle_deg: 90, camera_fov_deg: [179.9, 0.1]}\n").ok());
  EXPECT_TRUE(parse(m + "vehicle: {initial_std: {position: [0, 0, 0]}}\n").ok());
}

TEST(ScenarioReader, RefusesBadObstacles) {
  expect_refused(kMinimal + "obstacles:\n  - {box: {min: [0, 5, 0], max: [1, 4, 1]}}\n",
                 {":9:", "key 'obstacles[0].box.min'", "min must not exceed max", "on y",
                  "min = 5 > max = 4"});
  expect_refused(
      kMinimal + "obstacles:\n  - {box: {min: [0, 0, 0], max: [1, 1, 1]}, label: tree}\n",
      {":9:", "key 'obstacles[0].label'", "expected building or other, got tree"});
  expect_refused(kMinimal +
                     "obstacles:\n  - {box: {min: [0, 0, 0], max: [1, 1, 1]}}\n"
                     "  - {occupancy: city.bt}\n",
                 {":10:6:", "key 'obstacles[1].occupancy'", "not supported yet by this version",
                  "box", "building|other"});
  expect_refused(kMinimal + "obstacles:\n  - [0, 0, 0]\n",
                 {"key 'obstacles[0]'", "expected a map"});
  // A degenerate box (a single point) is a valid box.
  EXPECT_TRUE(parse(kMinimal + "obstacles:\n  - {box: {min: [3, 3, 3], max: [3, 3, 3]}}\n").ok());
}

TEST(ScenarioReader, RefusesBadModes) {
  expect_refused(kMinimal + "modes:\n  navigation: [ins, radar]\n",
                 {":9:21:", "key 'modes.navigation[1]'", "unknown mode radar",
                  "ins, gps, optical_flow, landmark"});
  expect_refused(kMinimal + "modes:\n  guidance: [hover]\n",
                 {"key 'modes.guidance[0]'", "unknown mode hover", "waypoint, wall_following"});
  expect_refused(kMinimal + "modes:\n  guidance: []\n", {"key 'modes.guidance'", "at least one"});
  expect_refused(kMinimal + "modes:\n  navigation: [gps, ins, gps]\n",
                 {"key 'modes.navigation[2]'", "listed twice"});
  expect_refused(kMinimal + "modes:\n  navigation: [[ins]]\n",
                 {"key 'modes.navigation[0]'", "expected a text value"});
}

TEST(ScenarioReader, RefusesEndpointsOutsideTheMap) {
  // The lattice spans [0, 9] on each axis at 1 m.
  expect_refused(replace_line(kMinimal, 6, "start: [1, 1, 20]"),
                 {":6:8:", "key 'start'", "outside the map", "z = 20 is 11 m above", "[0, 9]"});
  expect_refused(replace_line(kMinimal, 7, "goal: [-5, 1, 1]"),
                 {":7:7:", "key 'goal'", "x = -5 is 5 m below"});
  expect_refused(replace_line(kMinimal, 7, "goal: [1e8, 1, -1e8]"),
                 {"key 'goal'", "x = 1e+08", "z = -1e+08"});
  // Beyond the coordinate range (docs/formats.md) it is refused as a number.
  expect_refused(replace_line(kMinimal, 7, "goal: [1e300, 1, -1e300]"),
                 {"key 'goal[0]'", "in [-1e8, 1e8] (m), got 1e300"});
  // Rounding to the nearest node decides: 9.4 snaps to node 9, 9.6 has no node.
  EXPECT_TRUE(parse(replace_line(kMinimal, 6, "start: [9.4, -0.4, 1]")).ok());
  expect_refused(replace_line(kMinimal, 6, "start: [9.6, 1, 1]"),
                 {"key 'start'", "x = 9.6 is 0.6 m above", "nearest i would be 10"});
}

TEST(ScenarioReader, RefusesTooManyNodesWithTheirMemory) {
  expect_refused(replace_line(kMinimal, 5, "  size: [1000, 1000, 1000]"),
                 {":5:9:", "key 'map.size'", "1000 x 1000 x 1000 = 1000000000 nodes",
                  "limit of 200000000", "55.9 GiB", "--max-nodes"});
  // 1000 * 1000 * 1000 * 60 bytes (kApproxBytesPerNode) = 6e10 bytes = 55.9 GiB.
  static_assert(kApproxBytesPerNode == 60);
  ScenarioLimits limits;
  limits.max_nodes = 999;
  expect_refused(kMinimal, {"1000 nodes", "limit of 999"}, limits);
  limits.max_nodes = 1000;
  EXPECT_TRUE(parse(kMinimal, limits).ok());
  // Products that overflow 64 bits are still refused, not wrapped.
  expect_refused(replace_line(kMinimal, 5, "  size: [2147483647, 2147483647, 2147483647]"),
                 {"key 'map.size'", "nodes is more than the limit"});
  // A NodeId is 32 bits: a raised limit cannot admit more nodes than it can number.
  limits.max_nodes = std::size_t(1) << 40;
  expect_refused(replace_line(kMinimal, 5, "  size: [65536, 65536, 2]"), {"limit of 4294967295"},
                 limits);
}

TEST(ScenarioReader, RefusesFarCornerOverflow) {
  // The parameter ranges keep the far corner finite (|origin| <= 1e8, resolution <= 1000 m,
  // size < 2^31: below 3e12 m); a resolution that would overflow it is refused as a number.
  expect_refused(replace_line(kMinimal, 4, "  resolution: [1e308, 1, 1]"),
                 {"key 'map.resolution[0]'", "in [0.01, 1000] (m), got 1e308"});
}

TEST(ScenarioReader, RefusesEmptyAndNonMapFiles) {
  expect_refused("", {"<string>:1:1:", "empty"});
  expect_refused("  \n\n\t\n", {"empty"});
  expect_refused("# a comment and nothing else\n", {"empty"});
  expect_refused("---\n...\n", {"empty"});
  expect_refused("- a\n- b\n", {":1:1:", "expected a map at the top level", "a list of 2 items"});
  expect_refused("just words\n", {"expected a map at the top level", "just words"});
  expect_refused(kMinimal + "---\nname: second\n", {":9:1:", "second YAML document"});
}

TEST(ScenarioReader, RefusesBinaryAndInvalidText) {
  std::string binary = "name: t\n";
  binary += std::string("\x00\x01\x02\xff\xfe", 5);
  expect_refused(binary, {"<string>:2:1:", "not a text file", "0x00"});
  expect_refused("name: caf\xc3\n", {":1:10:", "not valid UTF-8"});
  expect_refused("name: \xed\xa0\x80\n", {"not valid UTF-8"});              // a UTF-16 surrogate
  expect_refused(std::string("\xff\xfe\x6e\x00", 4), {"not a text file"});  // UTF-16 with BOM
  // Random bytes, many seeds: always refused, never a crash.
  std::mt19937 rng(7);
  for (int trial = 0; trial < 200; ++trial) {
    std::string garbage(std::size_t(1 + rng() % 300), '\0');
    for (char& c : garbage) c = char(rng() % 256);
    const Result<Scenario> r = parse(garbage);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().message.find('\n'), std::string::npos);
  }
  // UTF-8 text (a byte-order mark, accents) is fine.
  const Result<Scenario> utf8 =
      parse("\xef\xbb\xbf" + replace_line(kMinimal, 1, "name: caf\xc3\xa9"));
  ASSERT_TRUE(utf8.ok()) << utf8.error().message;
  EXPECT_EQ(utf8->name, "caf\xc3\xa9");
}

TEST(ScenarioReader, TruncatedFilesGiveASyntaxErrorWithItsPosition) {
  const std::string example = read_text(kExamplePath);
  const std::size_t cut = example.find("goal: [0, 100") + 10;
  const std::string truncated = example.substr(0, cut);
  const Result<Scenario> r = parse(truncated);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("YAML syntax error"), std::string::npos) << r.error().message;
  // yaml-cpp reports the unclosed flow list at the end of the text, the goal's line.
  const std::string line = std::to_string(line_of(example, "goal:"));
  EXPECT_NE(r.error().message.find("<string>:" + line + ":"), std::string::npos)
      << r.error().message;
  expect_refused("name: t\nmap: {origin: [0, 0, 0]\n", {"<string>:", "YAML syntax error"});
  expect_refused("name: t\n  bad: indentation\n", {"YAML syntax error"});
  expect_refused("a: *undefined\n", {":1:4:", "YAML syntax error"});
}

TEST(ScenarioReader, DeepNestingIsRefusedQuicklyWithoutCrashing) {
  const auto started = std::chrono::steady_clock::now();
  expect_refused(std::string(100000, '['), {"<string>:1:", "nesting deeper than 64"});
  expect_refused(std::string(100000, '{'), {"nesting deeper than 64"});
  expect_refused("name: " + std::string(100000, '['), {"nesting deeper than 64"});
  std::string dashes;
  for (int i = 0; i < 50000; ++i) dashes += "- ";
  expect_refused(dashes + "x\n", {"nesting deeper than 64"});
  std::string indented;
  for (int i = 0; i < 1000; ++i) indented += std::string(std::size_t(i), ' ') + "k:\n";
  expect_refused(indented, {"nesting deeper than 64"});
  std::string balanced = kMinimal + "description: ";
  for (int i = 0; i < 100; ++i) balanced += "[";
  for (int i = 0; i < 100; ++i) balanced += "]";
  expect_refused(balanced + "\n", {":8:", "nesting deeper than 64"});
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  EXPECT_LT(seconds, 2.0);
}

TEST(ScenarioReader, YamlCppsOwnDepthGuardIsCaughtWhenOursIsRaised) {
  // Second line of defence: with the pre-check disabled, yaml-cpp's recursion limit (2000 in
  // 0.7) throws and the reader turns it into an error.
  ScenarioLimits limits;
  limits.max_nesting_depth = 1 << 30;
  const Result<Scenario> r = parse(std::string(5000, '[') + std::string(5000, ']'), limits);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("YAML syntax error"), std::string::npos) << r.error().message;
}

TEST(ScenarioReader, DepthEstimateIsNotFooledByStringsAndBlockScalars) {
  // A scenario's real nesting: the top map, obstacles, an item, its box, a corner list.
  EXPECT_LE(yaml::estimate_nesting_depth(read_text(kExamplePath), 1000).depth, 8);
  EXPECT_EQ(yaml::estimate_nesting_depth("a: [[1], [2]]\n", 1000).depth, 3);
  std::string brackets(200, '[');
  EXPECT_LE(yaml::estimate_nesting_depth("a: \"" + brackets + "\"\n", 1000).depth, 2);
  EXPECT_LE(yaml::estimate_nesting_depth("a: '" + brackets + "'\n", 1000).depth, 2);
  EXPECT_LE(yaml::estimate_nesting_depth("a: x " + brackets + "\n", 1000).depth, 2);
  EXPECT_LE(yaml::estimate_nesting_depth("a: 1 # " + brackets + "\n", 1000).depth, 2);
  EXPECT_LE(
      yaml::estimate_nesting_depth("a: |\n  " + brackets + "\n    " + brackets + "\nb: 1\n", 1000)
          .depth,
      2);
  // And such a scenario still loads.
  const Result<Scenario> s = parse(
      kMinimal +
      "description: |\n  [[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[\n");
  ASSERT_TRUE(s.ok()) << s.error().message;
  EXPECT_EQ(s->description.size(), 69u);
}

// --- Files -----------------------------------------------------------------------------------

class ScenarioFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    // One folder per process: ctest runs tests of this binary in parallel processes.
    dir_ = std::filesystem::path(CORRIDOR_BINARY_DIR) / "io_test_files" / std::to_string(::getpid());
    std::filesystem::create_directories(dir_);
  }
  std::string write(const std::string& name, const std::string& text) {
    const std::string path = (dir_ / name).string();
    std::ofstream(path, std::ios::binary) << text;
    return path;
  }
  std::filesystem::path dir_;
};

TEST_F(ScenarioFiles, MissingFileAndDirectoryAreIoErrors) {
  const Result<Scenario> missing = load_scenario((dir_ / "no-such-file.yaml").string());
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().code, ErrorCode::kIo);
  EXPECT_NE(missing.error().message.find("no-such-file.yaml: cannot open"), std::string::npos);
  EXPECT_NE(missing.error().message.find("No such file"), std::string::npos);
  const Result<Scenario> directory = load_scenario(dir_.string());
  ASSERT_FALSE(directory.ok());
  EXPECT_EQ(directory.error().code, ErrorCode::kIo);
  EXPECT_NE(directory.error().message.find("directory"), std::string::npos);
}

TEST_F(ScenarioFiles, MessagesNameTheFile) {
  const std::string path = write("bad_speed.yaml", kMinimal + "vehicle: {speed: -2}\n");
  const Result<Scenario> r = load_scenario(path);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().message.rfind(path + ":8:18: key 'vehicle.speed'", 0), 0u)
      << r.error().message;
}

TEST_F(ScenarioFiles, RefusesFilesAboveTheSizeLimit) {
  ScenarioLimits limits;
  limits.max_file_bytes = 1000;
  const std::string path = write("big.yaml", kMinimal + "# " + std::string(2000, 'x') + "\n");
  const Result<Scenario> r = load_scenario(path, limits);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("more than the 1000 bytes"), std::string::npos)
      << r.error().message;
  EXPECT_TRUE(load_scenario(write("small.yaml", kMinimal), limits).ok());
  // A device that never ends is cut at the limit, not read forever.
  if (std::filesystem::exists("/dev/zero")) {
    const Result<Scenario> zero = load_scenario("/dev/zero", limits);
    ASSERT_FALSE(zero.ok());
  }
  // The default limit is 16 MiB.
  const std::string huge(std::size_t(16 << 20) + 1, ' ');
  expect_refused(huge, {"16.0 MiB"});
}

// --- Endpoints and the map -------------------------------------------------------------------

TEST(CheckEndpoints, RefusesAnOccupiedStartNamingNodeAndLabel) {
  const Result<Scenario> s = parse(kMinimal +
                                   "obstacles:\n"
                                   "  - {box: {min: [0, 0, 0], max: [2, 2, 2]}, label: other}\n"
                                   "  - {box: {min: [7, 7, 7], max: [9, 9, 9]}}\n");
  ASSERT_TRUE(s.ok()) << s.error().message;
  const OccupancyMap map = build_occupancy_map(*s);
  const Status status = check_endpoints(*s, map);
  ASSERT_FALSE(status.ok());
  EXPECT_EQ(status.error().code, ErrorCode::kNotPosable);
  EXPECT_EQ(status.error().message,
            "<string>:6:8: key 'start': [1, 1, 1] snaps to node (1, 1, 1) at [1, 1, 1], which is "
            "occupied (other)");

  Scenario moved = *s;
  moved.start = Vec3(4.2, 4, 4);
  const Status goal_status = check_endpoints(moved, map);
  ASSERT_FALSE(goal_status.ok());
  EXPECT_NE(goal_status.error().message.find("<string>:7:7: key 'goal'"), std::string::npos);
  EXPECT_NE(goal_status.error().message.find("node (8, 8, 8)"), std::string::npos);
  EXPECT_NE(goal_status.error().message.find("(building)"), std::string::npos);

  moved.goal = Vec3(5, 5, 5);
  EXPECT_TRUE(check_endpoints(moved, map).ok());
  moved.goal = Vec3(5, 5, 0.2);  // the ground layer at z = 0
  const Status ground = check_endpoints(moved, map);
  ASSERT_FALSE(ground.ok());
  EXPECT_NE(ground.error().message.find("(ground)"), std::string::npos);
  moved.goal = Vec3(5, 50, 5);
  const Status outside = check_endpoints(moved, map);
  ASSERT_FALSE(outside.ok());
  EXPECT_NE(outside.error().message.find("outside the map"), std::string::npos);
}

TEST(BuildOccupancyMap, TerrainThenBoxesInFileOrder) {
  const Result<Scenario> s = parse(kMinimal +
                                   "terrain: {elevation: 1}\n"
                                   "obstacles:\n"
                                   "  - {box: {min: [0, 0, 0], max: [3, 3, 3]}, label: other}\n"
                                   "  - {box: {min: [2, 2, 0], max: [5, 5, 5]}}\n");
  ASSERT_TRUE(s.ok()) << s.error().message;
  const OccupancyMap map = build_occupancy_map(*s);
  // Brute force over the 10 x 10 x 10 lattice at 1 m: the later box wins where they overlap,
  // boxes win over the terrain (z <= 1).
  for (int k = 0; k < 10; ++k) {
    for (int j = 0; j < 10; ++j) {
      for (int i = 0; i < 10; ++i) {
        const auto in = [&](int lo, int hi, int v) { return v >= lo && v <= hi; };
        Label expected = k <= 1 ? Label::kGround : Label::kFree;
        if (in(0, 3, i) && in(0, 3, j) && in(0, 3, k)) expected = Label::kOther;
        if (in(2, 5, i) && in(2, 5, j) && in(0, 5, k)) expected = Label::kBuilding;
        ASSERT_EQ(map.label(NodeIndex{i, j, k}), expected) << i << " " << j << " " << k;
      }
    }
  }
  EXPECT_EQ(map.terrain_elevation(4, 4), 1.0);
}

TEST(BuildOccupancyMap, FarAwayBoxesAndTerrainAreHarmless) {
  Result<Scenario> s = parse(kMinimal +
                             "terrain: {elevation: -1e8}\n"
                             "obstacles:\n"
                             "  - {box: {min: [1e7, 0, 0], max: [1e8, 9, 9]}}\n"
                             "  - {box: {min: [-1e8, -1e8, 3], max: [1e8, 1e8, 3]}}\n");
  ASSERT_TRUE(s.ok()) << s.error().message;
  const OccupancyMap map = build_occupancy_map(*s);
  // Only the second box touches the lattice: the whole z = 3 layer.
  EXPECT_EQ(map.occupied_count(), 100u);
  EXPECT_EQ(map.label(NodeIndex{0, 0, 3}), Label::kBuilding);
  EXPECT_EQ(map.label(NodeIndex{0, 0, 0}), Label::kFree);
  EXPECT_EQ(map.terrain_elevation(0, 0), -1e8);
  EXPECT_DOUBLE_EQ(map.height_above_terrain(Vec3(1, 1, 1)), 1.0 + 1e8);
  s->terrain_elevation = std::nullopt;
  EXPECT_TRUE(std::isinf(build_occupancy_map(*s).terrain_elevation(0, 0)));
}

// --- Random mutations --------------------------------------------------------------------------

std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}

// One random edit of `text`: delete a character, duplicate or delete a line, replace a number by
// a hostile one, or insert a random byte.
std::string mutate(const std::string& text, std::mt19937& rng) {
  static const std::vector<std::string> kNumbers = {
      "-1",  "0", "1e400",  ".nan",   "-.inf",    "abc", "[",    "{",  "999999999999", "0.5",
      "'7'", "~", "[1, 2]", "{a: 1}", "3.5e-320", "- 1", "&a 1", "*a", "!!str 2",      "1e9"};
  std::string out = text;
  const auto pick = [&](std::size_t n) { return std::size_t(rng() % std::max<std::size_t>(n, 1)); };
  switch (rng() % 6) {
    case 0:
      if (!out.empty()) out.erase(pick(out.size()), 1);
      break;
    case 1: {
      std::vector<std::string> lines = split_lines(out);
      const std::size_t i = pick(lines.size());
      lines.insert(lines.begin() + std::ptrdiff_t(i), lines[i]);
      out.clear();
      for (const auto& l : lines) out += l + "\n";
      break;
    }
    case 2: {
      std::vector<std::string> lines = split_lines(out);
      lines.erase(lines.begin() + std::ptrdiff_t(pick(lines.size())));
      out.clear();
      for (const auto& l : lines) out += l + "\n";
      break;
    }
    case 3:
    case 4: {
      // Replace the run of digits around a random digit.
      std::vector<std::size_t> digits;
      for (std::size_t i = 0; i < out.size(); ++i) {
        if (out[i] >= '0' && out[i] <= '9') digits.push_back(i);
      }
      if (digits.empty()) break;
      std::size_t b = digits[pick(digits.size())];
      std::size_t e = b;
      while (b > 0 && (std::isdigit(static_cast<unsigned char>(out[b - 1])) || out[b - 1] == '.' ||
                       out[b - 1] == '-')) {
        --b;
      }
      while (e < out.size() &&
             (std::isdigit(static_cast<unsigned char>(out[e])) || out[e] == '.')) {
        ++e;
      }
      out.replace(b, e - b, kNumbers[pick(kNumbers.size())]);
      break;
    }
    default:
      out.insert(pick(out.size() + 1), 1, char(rng() % 256));
      break;
  }
  return out;
}

TEST(ScenarioReader, RandomMutationsNeverCrashAndAlwaysDecide) {
  const std::string example = read_text(kExamplePath);
  ScenarioLimits limits;
  limits.max_nodes = 2'000'000;  // keeps the maps built below small
  std::mt19937 rng(20240611);
  int accepted = 0;
  int refused = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    std::string text = example;
    const int edits = 1 + int(rng() % 3);
    for (int e = 0; e < edits; ++e) text = mutate(text, rng);
    const Result<Scenario> r = parse(text, limits);
    if (r.ok()) {
      ++accepted;
      const Scenario& s = *r;
      // Whatever was accepted satisfies the contract.
      ASSERT_FALSE(s.name.empty());
      ASSERT_TRUE((s.lattice.resolution.array() > 0.0).all());
      ASSERT_TRUE(s.lattice.origin.allFinite());
      ASSERT_GE(s.lattice.size.i, 1);
      ASSERT_LE(s.lattice.node_count(), limits.max_nodes);
      ASSERT_TRUE(s.lattice.nearest(s.start).has_value());
      ASSERT_TRUE(s.lattice.nearest(s.goal).has_value());
      ASSERT_GT(s.vehicle.speed, 0.0);
      ASSERT_TRUE(std::isfinite(s.vehicle.speed));
      ASSERT_TRUE((s.vehicle.safety_distance.array() > 0.0).all());
      ASSERT_GT(s.navigation.accel_std, 0.0);
      ASSERT_FALSE(s.modes.empty());
      for (const BoxObstacle& b : s.boxes) ASSERT_TRUE((b.min.array() <= b.max.array()).all());
      const OccupancyMap map = build_occupancy_map(s);
      (void)check_endpoints(s, map);
    } else {
      ++refused;
      const std::string& message = r.error().message;
      ASSERT_EQ(message.find('\n'), std::string::npos) << message;
      ASSERT_EQ(message.rfind("<string>", 0), 0u) << message;
      ASSERT_NE(r.error().code, ErrorCode::kInternal) << message;
    }
  }
  // Both outcomes occur, so the mutations exercise both paths.
  EXPECT_GT(accepted, 100);
  EXPECT_GT(refused, 1000);
}

}  // namespace
}  // namespace corridor
