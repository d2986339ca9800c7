// validate(const Scenario&): a scenario built in code is refused as the YAML reader refuses the
// same value, with the same words (issue 15).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "corridor/io/scenario.h"
#include "corridor/problem/scenario.h"
#include "support/scenarios.h"

namespace corridor {
namespace {

// A valid scenario as a program would build it: 21 x 21 x 6 nodes at 3 m, flat ground.
Scenario built_in_code() {
  Scenario s = testing::empty_scenario({21, 21, 6}, Vec3(3, 3, 3));
  s.name = "in-code";
  s.source = "<in-code>";
  s.start = Vec3(6, 6, 9);
  s.goal = Vec3(54, 54, 9);
  return s;
}

// The same scenario as the reader sees it, with `extra` top-level keys (YAML).
const std::string kYaml =
    "name: in-code\n"
    "map: {origin: [0, 0, 0], resolution: [3, 3, 3], size: [21, 21, 6]}\n"
    "start: [6, 6, 9]\n"
    "goal: [54, 54, 9]\n";

std::string message_of(const Status& status) {
  return status ? std::string("(accepted)") : status.error().message;
}

// The reader's message without its "<source>:<line>:<column>: " prefix.
std::string reader_words(const std::string& extra) {
  const Result<Scenario> read = parse_scenario(kYaml + extra, "file.yaml");
  if (read) return "(accepted)";
  const std::string& message = read.error().message;
  const std::size_t key = message.find("key '");
  return key == std::string::npos ? message : message.substr(key);
}

TEST(Validate, AcceptsAValidScenarioAndWhatTheReaderReads) {
  EXPECT_TRUE(validate(built_in_code())) << message_of(validate(built_in_code()));
  const Result<Scenario> read = parse_scenario(kYaml, "file.yaml");
  ASSERT_TRUE(read) << read.error().message;
  EXPECT_TRUE(validate(*read));
}

TEST(Validate, SpeedOutOfRangeWithTheReadersWords) {
  Scenario s = built_in_code();
  s.vehicle.speed = 0.0;
  const Status status = validate(s);
  ASSERT_FALSE(status);
  EXPECT_EQ(status.error().code, ErrorCode::kInvalidInput);
  EXPECT_EQ(status.error().message,
            "<in-code>: key 'vehicle.speed': expected a number in [0.01, 1000] (m/s), got 0");
  EXPECT_EQ(reader_words("vehicle: {speed: 0}\n"),
            "key 'vehicle.speed': expected a number in [0.01, 1000] (m/s), got 0");
}

TEST(Validate, VectorElementsAreNamedByIndex) {
  Scenario s = built_in_code();
  s.vehicle.safety_distance = Vec3(8, -1, 6);
  EXPECT_EQ(message_of(validate(s)),
            "<in-code>: key 'vehicle.safety_distance[1]': expected a number in [0.001, 10000] "
            "(m), got -1");
  EXPECT_EQ(reader_words("vehicle: {safety_distance: [8, -1, 6]}\n"),
            "key 'vehicle.safety_distance[1]': expected a number in [0.001, 10000] (m), got -1");
}

TEST(Validate, NotANumberIsRefused) {
  Scenario s = built_in_code();
  s.navigation.gps_std[2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(
      message_of(validate(s)),
      "<in-code>: key 'noise.gps_std[2]': expected a finite number in [1e-6, 10000], got nan");
  s = built_in_code();
  s.start = Vec3(6, std::numeric_limits<double>::infinity(), 9);
  EXPECT_EQ(message_of(validate(s)),
            "<in-code>: key 'start[1]': expected a finite number in [-1e8, 1e8] (m), got inf");
}

TEST(Validate, UnstableGuidanceLoopAsTheReaderSaysIt) {
  Scenario s = built_in_code();
  s.guidance.kp = 400.0;  // kd = 1.4 * 20 = 28 1/s: kd h = 2.8 > 2 at h = 0.1 s
  const std::string words = message_of(validate(s));
  EXPECT_EQ(words.substr(0, words.find("key '")), "<in-code>: ");
  EXPECT_EQ(words.substr(words.find("key '")), reader_words("guidance: {kp: 400}\n"));
  EXPECT_NE(words.find("the guidance loop is unstable at the filter's sub-step: with kp = 400"),
            std::string::npos)
      << words;
}

TEST(Validate, TooManySubstepsPerEdge) {
  Scenario s = built_in_code();
  s.vehicle.speed = 0.01;
  s.navigation.substep_s = 0.001;  // 5.2 m at 0.01 m/s: 520 s, 520,000 sub-steps
  const std::string words = message_of(validate(s));
  EXPECT_NE(words.find("key 'vehicle.speed': a diagonal lattice edge of 5.19615 m at 0.01 m/s"),
            std::string::npos)
      << words;
  EXPECT_EQ(words.substr(words.find("key '")),
            reader_words("vehicle: {speed: 0.01}\nfilter: {substep_s: 0.001}\n"));
}

TEST(Validate, BoxesLatticeModesNameAndEndpoints) {
  Scenario s = built_in_code();
  s.boxes.push_back({Vec3(10, 10, 0), Vec3(5, 20, 9), Label::kBuilding});
  EXPECT_EQ(message_of(validate(s)),
            "<in-code>: key 'obstacles[0].box.min': min must not exceed max on any axis, but on x "
            "min = 10 > max = 5");

  s = built_in_code();
  s.lattice.size.j = 0;
  EXPECT_EQ(message_of(validate(s)),
            "<in-code>: key 'map.size[1]': expected an integer >= 1, got 0");

  s = built_in_code();
  s.modes.guidance = 0;
  EXPECT_EQ(message_of(validate(s)),
            "<in-code>: key 'modes.guidance': expected at least one mode (waypoint, "
            "wall_following)");

  s = built_in_code();
  s.name.clear();
  EXPECT_EQ(message_of(validate(s)), "<in-code>: key 'name': expected a non-empty name");

  s = built_in_code();
  s.goal = Vec3(54, 90, 9);  // y: 30 m beyond the lattice's last node at 60
  const std::string words = message_of(validate(s));
  EXPECT_EQ(words.rfind("<in-code>: key 'goal': [54, 90, 9] is outside the map: y = 90 is 30 m "
                        "above the map's range [0, 60]",
                        0),
            0u)
      << words;
}

TEST(Validate, EndpointMessageAsTheReaderGivesIt) {
  const std::string yaml =
      "name: in-code\n"
      "map: {origin: [0, 0, 0], resolution: [3, 3, 3], size: [21, 21, 6]}\n"
      "start: [6, 6, 9]\n"
      "goal: [54, 90, 9]\n";
  const Result<Scenario> read = parse_scenario(yaml, "file.yaml");
  ASSERT_FALSE(read);
  Scenario s = built_in_code();
  s.goal = Vec3(54, 90, 9);
  s.source = "file.yaml";
  s.goal_mark = {4, 7};  // where the reader found the key
  EXPECT_EQ(message_of(validate(s)), read.error().message);
}

}  // namespace
}  // namespace corridor
