// Issue 7, item 1: every reader refuses hostile input with one message naming the file, the line
// or key and what was expected, and never crashes, reads out of bounds or allocates without
// bound. One table per reader, each row a case of the list, read from a file on disk so
// that the message is checked to start with the file's own path.
//
// The scenario reader's finer cases live in scenario_reader_test.cc, the MovingAI readers' in
// tests/baseline/movingai_test.cc; this file is the checklist.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "corridor/baseline/movingai.h"
#include "corridor/io/plan_io.h"
#include "corridor/io/scenario.h"

namespace corridor {
namespace {

// One folder per process: ctest runs the tests of this binary in parallel processes.
std::filesystem::path test_dir() {
  static const std::filesystem::path dir = [] {
    const auto d = std::filesystem::path(CORRIDOR_BINARY_DIR) / "hostile_input_test" /
                   std::to_string(::getpid());
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

std::string write_file(const std::string& name, const std::string& text) {
  const std::string path = (test_dir() / name).string();
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// `text` with the first number after the first `key` replaced by `with`.
std::string number_after(std::string text, const std::string& key, const std::string& with) {
  const std::size_t at = text.find(key);
  EXPECT_NE(at, std::string::npos) << "'" << key << "' not in the text";
  if (at == std::string::npos) return text;
  const std::size_t begin = text.find_first_of("-0123456789", at + key.size());
  const std::size_t end = text.find_first_of(",]\n", begin);
  text.replace(begin, end - begin, with);
  return text;
}

std::string replaced(std::string text, const std::string& find, const std::string& with) {
  const std::size_t at = text.find(find);
  EXPECT_NE(at, std::string::npos) << "'" << find << "' not in the text";
  if (at != std::string::npos) text.replace(at, find.size(), with);
  return text;
}

// The message of a refusal: one line, starting with "<path>:" (and "<path>:<line>:" when a
// line is given), containing every part.
void expect_message(const std::string& message, const std::string& path, int line,
                    const std::vector<std::string>& parts, const std::string& what) {
  EXPECT_EQ(message.find('\n'), std::string::npos) << what << ": " << message;
  const std::string prefix = line > 0 ? path + ":" + std::to_string(line) + ":" : path + ":";
  EXPECT_EQ(message.rfind(prefix, 0), 0u)
      << what << ": expected to start with " << prefix << ", got: " << message;
  for (const std::string& part : parts) {
    EXPECT_TRUE(contains(message, part)) << what << ": lacks '" << part << "': " << message;
  }
}

// --- Scenario (YAML) --------------------------------------------------------------------------

// Lines 1-7.
const std::string kScenario =
    "name: t\n"
    "map:\n"
    "  origin: [0, 0, 0]\n"
    "  resolution: [1, 1, 1]\n"
    "  size: [10, 10, 10]\n"
    "start: [1, 1, 1]\n"
    "goal: [8, 8, 8]\n";

struct ScenarioCase {
  const char* what;
  std::string text;
  int line;  // expected line of the message; 0: only the file is named
  std::vector<std::string> parts;
};

TEST(HostileIo, ScenarioReaderRefusesEveryCaseNamingFileLineAndKey) {
  std::string garbage;
  for (int i = 0; i < 512; ++i) garbage += char((i * 37 + 11) % 256);
  std::string nested;
  for (int i = 0; i < 10000; ++i) nested += "- ";
  const std::vector<ScenarioCase> cases = {
      {"unknown key", kScenario + "colour: red\n", 8, {"key 'colour'", "unknown key"}},
      {"unstable guidance gains (explicit Euler at the 0.1 s sub-step)",
       kScenario + "guidance: {kp: 100, kd: 0.01}\n",
       8,
       {"key 'guidance.kp'", "unstable", "kp h < kd"}},
      {"a sub-step too long for the default gains",
       kScenario + "filter: {substep_s: 10}\n",
       8,
       {"key 'filter.substep_s'", "unstable"}},
      {"unknown nested key", kScenario + "vehicle: {sped: 3}\n", 8, {"key 'vehicle.sped'"}},
      {"missing key",
       replaced(kScenario, "goal: [8, 8, 8]\n", ""),
       1,
       {"key 'goal'", "required key is missing"}},
      {"missing nested key",
       replaced(kScenario, "  origin: [0, 0, 0]\n", ""),
       3,
       {"key 'map.origin'", "missing"}},
      {"wrong type: text for a number",
       kScenario + "vehicle: {speed: fast}\n",
       8,
       {"key 'vehicle.speed'", "expected a number in [0.01, 1000] (m/s), got fast"}},
      {"wrong type: map for a list",
       kScenario + "landmarks: {a: 1}\n",
       8,
       {"key 'landmarks'", "expected a list"}},
      {"wrong type: quoted number",
       kScenario + "noise: {accel_std: \"1\"}\n",
       8,
       {"key 'noise.accel_std'", "quoted"}},
      {"NaN",
       kScenario + "noise: {landmark_std: .nan}\n",
       8,
       {"key 'noise.landmark_std'", "finite"}},
      {"infinity",
       replaced(kScenario, "start: [1, 1, 1]", "start: [1, -.inf, 1]"),
       6,
       {"key 'start[1]'", "finite"}},
      {"overflowing number",
       replaced(kScenario, "origin: [0, 0, 0]", "origin: [0, 1e999, 0]"),
       3,
       {"key 'map.origin[1]'", "out of range"}},
      {"zero resolution",
       replaced(kScenario, "resolution: [1, 1, 1]", "resolution: [1, 0, 1]"),
       4,
       {"key 'map.resolution[1]'", ", got 0"}},
      {"negative resolution",
       replaced(kScenario, "resolution: [1, 1, 1]", "resolution: [-1, 1, 1]"),
       4,
       {"key 'map.resolution[0]'", "expected a number in ["}},
      {"zero speed",
       kScenario + "vehicle: {speed: 0}\n",
       8,
       {"key 'vehicle.speed'", "expected a number in ["}},
      {"negative speed",
       kScenario + "vehicle: {speed: -3.5}\n",
       8,
       {"key 'vehicle.speed'", ", got -3.5"}},
      {"zero safety distance",
       kScenario + "vehicle: {safety_distance: [8, 8, 0]}\n",
       8,
       {"key 'vehicle.safety_distance[2]'", "expected a number in ["}},
      {"negative safety distance",
       kScenario + "vehicle: {safety_distance: [-8, 8, 6]}\n",
       8,
       {"key 'vehicle.safety_distance[0]'", "expected a number in ["}},
      // The covariances a scenario sets are diagonal, from standard deviations: a measurement
      // noise R must be positive definite (std > 0), the initial P positive semi-definite.
      {"zero accelerometer std (Q not positive definite)",
       kScenario + "noise: {accel_std: 0}\n",
       8,
       {"key 'noise.accel_std'", "expected a number in ["}},
      {"negative GPS std (R not positive definite)",
       kScenario + "noise: {gps_std: [0.2, 0.2, -0.5, 0.1, 0.1, 0.2]}\n",
       8,
       {"key 'noise.gps_std[2]'", "expected a number in ["}},
      {"zero optical-flow std",
       kScenario + "noise: {optical_flow_std: [0.02, 0, 0.04]}\n",
       8,
       {"key 'noise.optical_flow_std[1]'", "expected a number in ["}},
      {"zero landmark std",
       kScenario + "noise: {landmark_std: 0}\n",
       8,
       {"key 'noise.landmark_std'", "expected a number in ["}},
      {"zero range std",
       kScenario + "noise: {range_std: 0}\n",
       8,
       {"key 'noise.range_std'", "expected a number in ["}},
      {"negative initial std (P not positive semi-definite)",
       kScenario + "vehicle: {initial_std: {position: [1, 1, -1]}}\n",
       8,
       {"key 'vehicle.initial_std.position[2]'", "expected a number in [0, "}},
      {"negative bias prior",
       kScenario + "filter: {bias_state: true, initial_bias_std: -0.1}\n",
       8,
       {"key 'filter.initial_bias_std'", "expected a number in [0, "}},
      {"start outside the map",
       replaced(kScenario, "start: [1, 1, 1]", "start: [1, 1, 30]"),
       6,
       {"key 'start'", "outside the map", "z = 30"}},
      {"goal outside the map",
       replaced(kScenario, "goal: [8, 8, 8]", "goal: [-4, 8, 8]"),
       7,
       {"key 'goal'", "outside the map", "x = -4"}},
      {"empty file", "", 1, {"the file is empty"}},
      {"only comments", "# nothing\n\n", 1, {"empty"}},
      {"binary garbage", garbage, 1, {"not a text file"}},
      {"truncated file",
       kScenario.substr(0, kScenario.find("[8, 8") + 4),
       7,
       {"YAML syntax error"}},
      {"truncated in a key", kScenario.substr(0, kScenario.find("resolution") + 5), 0, {}},
      {"deeply nested YAML", nested + "x\n", 1, {"nesting deeper than 64"}},
      {"deeply nested flow YAML",
       kScenario + "description: " + std::string(5000, '[') + "\n",
       8,
       {"nesting deeper than 64"}},
      // Issue 12, item 1: values whose arithmetic overflows a double (the covariance of 1e155
      // m/s^2 noise is 1e310) or that make an edge take forever are outside the ranges.
      {"noise that overflows the covariance",
       kScenario + "noise: {accel_std: 1e155}\n",
       8,
       {"key 'noise.accel_std'", "in [1e-6, 1000]", "got 1e155"}},
      {"a speed that overflows the cost",
       kScenario + "vehicle: {speed: 1e300}\n",
       8,
       {"key 'vehicle.speed'", "in [0.01, 1000] (m/s)", "got 1e300"}},
      {"a speed that makes every edge last forever",
       kScenario + "vehicle: {speed: 1e-300}\n",
       8,
       {"key 'vehicle.speed'", "in [0.01, 1000]"}},
      {"a slow vehicle at a fine sub-step: 17321 sub-steps per edge",
       kScenario + "vehicle: {speed: 0.01}\nfilter: {substep_s: 0.01}\n",
       8,
       {"key 'vehicle.speed'", "17321 filter sub-steps", "at most 10000"}},
      {"a sub-step too fine",
       kScenario + "filter: {substep_s: 1e-9}\n",
       8,
       {"key 'filter.substep_s'", "in [0.001, 10] (s)"}},
      {"a measurement noise of zero variance",
       kScenario + "noise: {landmark_std: 1e-300}\n",
       8,
       {"key 'noise.landmark_std'", "in [1e-6, 10000]"}},
      {"a far-away landmark",
       kScenario + "landmarks: [[1e200, 0, 0]]\n",
       8,
       {"key 'landmarks[0]", "in [-1e8, 1e8]"}},
      {"a huge safety distance",
       kScenario + "vehicle: {safety_distance: [1e200, 8, 6]}\n",
       8,
       {"key 'vehicle.safety_distance", "in [0.001, 10000]"}},
      {"a huge wall range",
       kScenario + "availability: {wall_range: 1e300}\n",
       8,
       {"key 'availability.wall_range'", "in (0, 1000]"}},
      {"a huge resolution",
       replaced(kScenario, "resolution: [1, 1, 1]", "resolution: [1e300, 1, 1]"),
       4,
       {"key 'map.resolution", "in [0.01, 1000]"}},
      {"gains beyond the range",
       kScenario + "guidance: {kp: 1e-300}\n",
       8,
       {"key 'guidance.kp'", "in [1e-6, 10000]"}},
      {"a huge GPS period",
       kScenario + "filter: {gps_period_substeps: 2000000000}\n",
       8,
       {"key 'filter.gps_period_substeps'"}},
      // Item 2: names are printed and name files; control characters are refused.
      {"an ANSI escape in the name",
       replaced(kScenario, "name: t", "name: \"\\e[2Jx\""),
       1,
       {"key 'name'", "control characters", "\\x1b[2Jx"}},
      {"a NUL in the name",
       replaced(kScenario, "name: t", "name: \"a\\0b\""),
       1,
       {"key 'name'", "\\x00"}},
      {"a line break in the name",
       replaced(kScenario, "name: t", "name: \"a\\nb\""),
       1,
       {"key 'name'", "line breaks"}},
      {"an escape in the description",
       kScenario + "description: \"\\e]0;owned\\a\"\n",
       8,
       {"key 'description'", "control characters"}},
  };
  const auto started = std::chrono::steady_clock::now();
  for (const ScenarioCase& c : cases) {
    const std::string path = write_file("hostile.yaml", c.text);
    const Result<Scenario> r = load_scenario(path);
    ASSERT_FALSE(r.ok()) << c.what << ": accepted";
    EXPECT_EQ(r.error().code, ErrorCode::kInvalidInput) << c.what;
    expect_message(r.error().message, path, c.line, c.parts, c.what);
  }
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count(), 5.0);
}

TEST(HostileIo, ScenarioStartOrGoalInsideAnObstacleIsRefusedNamingKeyAndLabel) {
  const std::string path = write_file(
      "occupied.yaml", kScenario + "obstacles:\n  - {box: {min: [7, 7, 7], max: [9, 9, 9]}}\n");
  const Result<Scenario> s = load_scenario(path);
  ASSERT_TRUE(s.ok()) << s.error().message;
  const Status endpoints = check_endpoints(*s, build_occupancy_map(*s));
  ASSERT_FALSE(endpoints.ok());
  EXPECT_EQ(endpoints.error().code, ErrorCode::kNotPosable);
  expect_message(endpoints.error().message, path, 7, {"key 'goal'", "occupied (building)"},
                 "occupied goal");
}

TEST(HostileIo, ScenarioAboveTheNodeLimitSaysNodesLimitAndMemory) {
  // 2000 x 2000 x 40 = 160 M nodes: the size of a city at 1 m. With a tiny limit it is refused
  // with the node count, the limit and what planning it would take (60 bytes per node).
  const std::string city = replaced(kScenario, "size: [10, 10, 10]", "size: [2000, 2000, 40]");
  const std::string path = write_file("city.yaml", city);
  ScenarioLimits limits;
  limits.max_nodes = 1000;
  const Result<Scenario> refused = load_scenario(path, limits);
  ASSERT_FALSE(refused.ok());
  expect_message(refused.error().message, path, 5,
                 {"key 'map.size'", "2000 x 2000 x 40 = 160000000 nodes", "limit of 1000",
                  "8.9 GiB", "60 bytes per node", "--max-nodes"},
                 "node limit");
  // 160e6 * 60 bytes = 9.6e9 bytes = 8.9 GiB.
  EXPECT_EQ(kApproxBytesPerNode, kApproxSessionBytesPerNode + kApproxSearchBytesPerNode);

  // The default limit is sized to this machine: the city is refused with that message when it
  // would take more than half the memory, and read (only read: nothing is allocated per node)
  // otherwise.
  const std::size_t default_limit = default_max_nodes();
  const std::size_t memory = physical_memory_bytes();
  if (memory > 0) {
    EXPECT_LE(default_limit * kApproxBytesPerNode, memory / 2);
    EXPECT_GT((default_limit + 1) * kApproxBytesPerNode, memory / 2);
  }
  limits.max_nodes = default_limit;
  const Result<Scenario> by_default = load_scenario(path, limits);
  if (default_limit < 160'000'000) {
    ASSERT_FALSE(by_default.ok());
    expect_message(by_default.error().message, path, 5,
                   {"160000000 nodes", "limit of " + std::to_string(default_limit), "8.9 GiB"},
                   "default node limit");
  } else {
    ASSERT_TRUE(by_default.ok()) << by_default.error().message;
    EXPECT_EQ(by_default->lattice.node_count(), 160'000'000u);
  }
}

// --- Plan (JSON) ------------------------------------------------------------------------------

Plan small_plan() {
  Plan plan;
  plan.scenario = "t";
  plan.modes = "TEST4";
  plan.execution_model = ExecutionModelKind::kJoint;
  plan.status = PlanStatus::kFound;
  for (int n = 0; n < 3; ++n) {
    PlanNode node;
    node.index = {n + 1, 1, 1};
    node.position = Vec3(n + 1.0, 1.0, 1.0);
    node.t_s = 0.3 * n;
    Mat6 a = Mat6::Identity();
    a(0, 3) = 0.5;
    node.P = (0.5 + n) * a * a.transpose();
    node.E = (1.0 + n) * a * a.transpose();
    if (n > 0) {
      node.navigation = NavigationMode::kGps;
      node.guidance = GuidanceMode::kWaypoint;
    }
    plan.raw.nodes.push_back(node);
  }
  plan.smoothed = plan.raw;
  return plan;
}

struct PlanCase {
  const char* what;
  std::string text;
  std::vector<std::string> parts;
};

TEST(HostileIo, PlanReaderRefusesEveryCaseNamingFileAndKey) {
  const std::string good = plan_to_json(small_plan());
  ASSERT_TRUE(parse_plan(good, "good.json").ok()) << parse_plan(good, "good.json").error().message;
  std::string garbage;
  for (int i = 0; i < 512; ++i) garbage += char((i * 53 + 7) % 256);
  const std::vector<PlanCase> cases = {
      {"unknown key",
       replaced(good, "\"scenario\"", "\"scenery\""),
       {"key 'scenery'", "no such key"}},
      {"unknown node key",
       replaced(good, "\"t_s\"", "\"time\""),
       {"key 'raw.nodes[0].time'", "no such key"}},
      {"missing key",
       replaced(good, "\"format\": \"corridor-plan/1\",", ""),
       {"key 'format'", "missing required key"}},
      {"wrong format", replaced(good, "corridor-plan/1", "corridor-plan/0"), {"key 'format'"}},
      {"wrong type",
       replaced(good, "\"status\": \"found\"", "\"status\": 1"),
       {"key 'status'", "a string"}},
      {"wrong type in a matrix", number_after(good, "\"P\"", "\"0.625\""), {"key 'raw.nodes[0].P"}},
      {"NaN", replaced(good, "\"t_s\": 0.0", "\"t_s\": NaN"), {"not valid JSON"}},
      {"infinity", replaced(good, "\"t_s\": 0.0", "\"t_s\": Infinity"), {"not valid JSON"}},
      {"number beyond a double",
       replaced(good, "\"t_s\": 0.0", "\"t_s\": 1e400"),
       {"not valid JSON", "overflow"}},
      {"negative variance",
       number_after(good, "\"E\"", "-1.25"),
       {"key 'raw.nodes[0].E'", "covariance", "not positive semi-definite"}},
      {"negative node index",
       number_after(good, "\"index\"", "-1"),
       {"key 'raw.nodes[0].index'", "[0, 2147483647]"}},
      {"node index beyond an int",
       number_after(good, "\"index\"", "4294967297"),
       {"key 'raw.nodes[0].index'"}},
      {"empty file", "", {"the file is empty"}},
      {"binary garbage", garbage, {"not valid JSON"}},
      {"truncated file", good.substr(0, good.size() * 2 / 3), {"not valid JSON"}},
      {"deeply nested JSON",
       std::string(100000, '[') + std::string(100000, ']'),
       {"nested deeper than 32"}},
      {"deeply nested in a string-free object",
       "{\"a\":" + std::string(50, '{') + "}",
       {"nested deeper than 32"}},
      {"not an object", "[1, 2, 3]", {"expected a JSON object"}},
      // Issue 12, item 6: a repeated key is ambiguous (nlohmann-json kept one silently).
      {"a repeated top-level key",
       replaced(good, "\"status\": \"found\",", "\"status\": \"found\", \"status\": \"no_path\","),
       {"key 'status'", "repeated"}},
      {"a repeated key in a node",
       replaced(good, "\"t_s\": 0.0,", "\"t_s\": 0.0, \"t_s\": 1.0,"),
       {"key 'raw.nodes[0].t_s'", "repeated"}},
      {"a repeated key in stats",
       replaced(good, "\"expanded\": 0,", "\"expanded\": 0, \"expanded\": 1,"),
       {"key 'stats.expanded'", "repeated"}},
      // Item 2: names echoed to a terminal.
      {"an ANSI escape in the scenario name",
       replaced(good, "\"scenario\": \"t\"", "\"scenario\": \"\\u001b[2Jt\""),
       {"key 'scenario'", "control characters", "\\x1b[2Jt"}},
  };
  for (const PlanCase& c : cases) {
    const std::string path = write_file("hostile.json", c.text);
    const Result<Plan> r = read_plan(path);
    ASSERT_FALSE(r.ok()) << c.what << ": accepted";
    EXPECT_EQ(r.error().code, ErrorCode::kInvalidInput) << c.what;
    expect_message(r.error().message, path, 0, c.parts, c.what);
  }
}

TEST(HostileIo, PlanReaderRefusesMatricesThatAreNotCovariances) {
  const auto refused = [](const Plan& plan, const std::vector<std::string>& parts) {
    const Result<Plan> r = parse_plan(plan_to_json(plan), "m.json");
    ASSERT_FALSE(r.ok());
    expect_message(r.error().message, "m.json", 0, parts, "covariance");
  };
  Plan plan = small_plan();
  plan.raw.nodes[1].P(0, 3) += 1e-3;  // asymmetric
  refused(plan, {"key 'raw.nodes[1].P'", "not symmetric", "[0][3]"});
  plan = small_plan();
  plan.smoothed.nodes[2].E(4, 4) = -1e-3;  // an indefinite E
  refused(plan, {"key 'smoothed.nodes[2].E'", "not positive semi-definite", "smallest eigenvalue"});
  plan = small_plan();
  // Rank-deficient but PSD: a position block with a zero direction (the vehicle cannot drift
  // along it); and rounding-level asymmetry and negativity: read.
  plan.raw.nodes[1].E.row(2).setZero();
  plan.raw.nodes[1].E.col(2).setZero();
  plan.raw.nodes[2].P(1, 4) += 1e-14;
  plan.raw.nodes[0].E.setZero();
  plan.raw.nodes[0].E(0, 0) = 4.0;
  plan.raw.nodes[0].E(1, 1) = -1e-12;
  EXPECT_TRUE(parse_plan(plan_to_json(plan), "ok.json").ok())
      << parse_plan(plan_to_json(plan), "ok.json").error().message;
  // A plan with no nodes at all (no path) still reads.
  Plan none = small_plan();
  none.status = PlanStatus::kNoPath;
  none.raw.nodes.clear();
  none.smoothed.nodes.clear();
  EXPECT_TRUE(parse_plan(plan_to_json(none), "none.json").ok());
}

TEST(HostileIo, PlanSyntaxErrorsNameLineAndColumnInPrintableText) {
  const Result<Plan> nan = parse_plan("{\n  \"format\": NaN\n}\n", "n.json");
  ASSERT_FALSE(nan.ok());
  expect_message(nan.error().message, "n.json", 2, {"not valid JSON", "invalid literal"}, "NaN");
  const Result<Plan> bytes = parse_plan(std::string("{\"a\": \"\xff\x01\"}", 11), "b.json");
  ASSERT_FALSE(bytes.ok());
  expect_message(bytes.error().message, "b.json", 1, {"not valid JSON"}, "bytes");
  for (const char c : bytes.error().message) {
    EXPECT_TRUE(c >= 0x20 && c < 0x7f) << "unprintable byte in: " << bytes.error().message;
  }
}

TEST(HostileIo, PlanReaderIsNotFooledByBracketsInStrings) {
  Plan plan = small_plan();
  plan.status = PlanStatus::kNoPath;
  plan.message = std::string(100, '[') + " \\\" " + std::string(100, '{');
  const Result<Plan> r = parse_plan(plan_to_json(plan), "s.json");
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->message, plan.message);
}

// --- MovingAI (.3dmap, .3dscen) --------------------------------------------------------------

struct MovingAiCase {
  const char* what;
  std::string text;
  int line;
  std::vector<std::string> parts;
};

TEST(MovingAiHostile, MapReaderRefusesEveryCaseNamingFileAndLine) {
  std::string garbage;
  for (int i = 0; i < 512; ++i) garbage += char((i * 71 + 3) % 256);
  const std::vector<MovingAiCase> cases = {
      {"empty file", "", 1, {"expected the header 'voxel X Y Z', got the end of the file"}},
      {"bad header", "type octile\nheight 4\n", 1, {"expected the header 'voxel X Y Z'"}},
      {"header field count", "voxel 4 3\n", 1, {"expected the header"}},
      {"negative dimension", "voxel 4 -3 2\n", 1, {"expected a positive integer Y"}},
      {"zero dimension", "voxel 0 3 2\n", 1, {"expected a positive integer X"}},
      {"NaN dimension", "voxel 4 nan 2\n", 1, {"expected a positive integer Y"}},
      {"huge dimension",
       "voxel 4 3 99999999999999999999999\n",
       1,
       {"expected a positive integer Z"}},
      {"huge product",
       "voxel 100000 100000 100000\n",
       1,
       {"1000000000000000 voxels is larger than the limit", "GiB of memory", "--max-voxels"}},
      {"coordinate out of range",
       "voxel 4 3 2\n0 0 0\n0 3 0\n",
       3,
       {"expected an integer y in [0, 3), got '3'"}},
      {"negative coordinate", "voxel 4 3 2\n-1 0 0\n", 2, {"expected an integer x in [0, 4)"}},
      {"NaN coordinate", "voxel 4 3 2\n0 0 nan\n", 2, {"expected an integer z in [0, 2)"}},
      {"truncated line", "voxel 4 3 2\n0 0 0\n1 1", 3, {"expected 3 fields"}},
      {"binary garbage", garbage, 1, {"expected the header"}},
  };
  const auto started = std::chrono::steady_clock::now();
  for (const MovingAiCase& c : cases) {
    const std::string path = write_file("hostile.3dmap", c.text);
    const auto r = baseline::read_movingai_map(path);
    ASSERT_FALSE(r.ok()) << c.what << ": accepted";
    EXPECT_EQ(r.error().code, ErrorCode::kInvalidInput) << c.what;
    expect_message(r.error().message, path, c.line, c.parts, c.what);
  }
  // Nothing was allocated for the huge grids: refused at the header, at once.
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count(), 2.0);
}

TEST(MovingAiHostile, VoxelLimitIsSizedToTheMachineAndNamesTheMemory) {
  const std::uint64_t limit = baseline::default_max_voxels();
  EXPECT_GT(limit, 0u);
  EXPECT_LE(limit, baseline::kMaxVoxels);
  // A grid just above the given limit: the message has the count, the limit and the memory.
  const auto r = baseline::parse_movingai_map("voxel 100 100 101\n", "m.3dmap", 1'000'000);
  ASSERT_FALSE(r.ok());
  expect_message(r.error().message, "m.3dmap", 1,
                 {"100 x 100 x 101 = 1010000 voxels is larger than the limit of 1000000",
                  "0.0 GiB of memory at ~17 bytes per voxel"},
                 "voxel limit");
  EXPECT_TRUE(baseline::parse_movingai_map("voxel 100 100 100\n", "m.3dmap", 1'000'000).ok());
}

TEST(MovingAiHostile, ScenarioReaderRefusesEveryCaseNamingFileAndLine) {
  const auto grid = baseline::parse_movingai_map("voxel 4 3 2\n1 1 0\n", "g.3dmap");
  ASSERT_TRUE(grid.ok());
  std::string garbage;
  for (int i = 0; i < 512; ++i) garbage += char((i * 29 + 5) % 256);
  const std::string head = "version 1\ng.3dmap\n";
  const std::vector<MovingAiCase> cases = {
      {"empty file", "", 1, {"expected 'version 1', got the end of the file"}},
      {"bad version", "version 2\ng.3dmap\n", 1, {"expected 'version 1', got 'version 2'"}},
      {"NaN version", "version nan\n", 1, {"expected 'version 1'"}},
      {"missing map name", "version 1\n", 2, {"expected the map's file name"}},
      {"too few fields", head + "0 0 0 3 2 0 3.4\n", 3, {"expected 8 fields", "got 7"}},
      {"too many fields", head + "0 0 0 3 2 0 3.4 1 1\n", 3, {"expected 8 fields", "got 9"}},
      {"NaN cost", head + "0 0 0 3 2 0 nan 1\n", 3, {"expected a non-negative number"}},
      {"infinite ratio", head + "0 0 0 3 2 0 3 -inf\n", 3, {"expected a number ratio"}},
      {"start out of range", head + "4 0 0 3 2 0 3 1\n", 3, {"expected an integer sx in [0, 4)"}},
      {"goal on a blocked voxel", head + "0 0 0 1 1 0 3 1\n", 3, {"the goal (1, 1, 0)"}},
      {"truncated line", head + "0 0 0 3 2", 3, {"expected 8 fields"}},
      {"binary garbage", garbage, 1, {"expected 'version 1'"}},
  };
  for (const MovingAiCase& c : cases) {
    const std::string path = write_file("hostile.3dscen", c.text);
    const auto r = baseline::read_movingai_scenario(path, *grid);
    ASSERT_FALSE(r.ok()) << c.what << ": accepted";
    EXPECT_EQ(r.error().code, ErrorCode::kInvalidInput) << c.what;
    expect_message(r.error().message, path, c.line, c.parts, c.what);
  }
}

}  // namespace
}  // namespace corridor
