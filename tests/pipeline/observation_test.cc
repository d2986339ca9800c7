// In-flight observations: their two spellings (command line, event file) and what they remove
// from the availability maps.
#include "corridor/pipeline/observation.h"

#include <gtest/gtest.h>

#include "corridor/pipeline/planning_session.h"
#include "support/scenarios.h"

namespace corridor {
namespace {

TEST(Observation, CommandLineSpellingsRoundTrip) {
  for (const char* text :
       {"gps-lost", "gps-lost:box=-10/20/0/10/80/42", "landmark-missing:3", "wall-missing",
        "wall-missing:near=0/50/12:radius=7.5", "mode-failed:optical_flow",
        "mode-failed:wall_following", "mode-failed:gps:box=0/0/0/1/1/1"}) {
    Result<Observation> o = parse_observation(text);
    ASSERT_TRUE(o) << text << ": " << o.error().message;
    EXPECT_EQ(observation_text(*o), text);
  }
  Result<std::vector<Observation>> list = parse_observations("gps-lost,landmark-missing:0");
  ASSERT_TRUE(list);
  ASSERT_EQ(list->size(), 2u);
  EXPECT_EQ((*list)[1].kind, ObservationKind::kLandmarkMissing);
}

TEST(Observation, BadSpellingsAreRefusedWithOneMessage) {
  for (const char* text :
       {"gps", "gps-lost:box=1/2/3", "gps-lost:box=0/0/0/0/1/1", "landmark-missing",
        "landmark-missing:-1", "landmark-missing:1.5", "mode-failed", "mode-failed:ins",
        "mode-failed:waypoint", "wall-missing:radius=-1", "wall-missing:near=1/2",
        "gps-lost:near=1/2/3", "gps-lost:box=0/0/0/1/1/1:box=0/0/0/1/1/1", "gps-lost:nan",
        "wall-missing:radius=nan", "", "gps-lost,,gps-lost"}) {
    Result<std::vector<Observation>> o = parse_observations(text);
    if (std::string(text).empty()) {
      ASSERT_TRUE(o);
      EXPECT_TRUE(o->empty());
      continue;
    }
    ASSERT_FALSE(o) << text;
    EXPECT_NE(o.error().message.find("expected"), std::string::npos) << o.error().message;
    EXPECT_EQ(o.error().message.find('\n'), std::string::npos) << o.error().message;
  }
}

TEST(Observation, EventFileIsReadStrictly) {
  const std::string good = R"({"format": "corridor-events/1", "events": [
    {"t_s": 30, "event": "landmark-missing", "landmark": 1},
    {"t_s": 12.5, "event": "gps-lost", "box": {"min": [-20, 0, 0], "max": [20, 100, 42]}},
    {"t_s": 12.5, "event": "wall-missing", "near": [10, 50, 12], "radius_m": 5},
    {"t_s": 40, "event": "mode-failed", "mode": "optical_flow"}]})";
  Result<std::vector<Observation>> events = parse_event_file(good, "e.json");
  ASSERT_TRUE(events) << events.error().message;
  ASSERT_EQ(events->size(), 4u);
  // Sorted by time, stable.
  EXPECT_EQ(observation_text((*events)[0]), "gps-lost:box=-20/0/0/20/100/42");
  EXPECT_EQ(observation_text((*events)[1]), "wall-missing:near=10/50/12:radius=5");
  EXPECT_EQ((*events)[2].landmark, 1u);
  EXPECT_EQ((*events)[3].navigation, NavigationMode::kOpticalFlow);

  const std::pair<const char*, const char*> bad[] = {
      {R"({"format": "corridor-events/2", "events": []})", "'format'"},
      {R"({"format": "corridor-events/1"})", "'events'"},
      {R"({"format": "corridor-events/1", "events": [], "x": 1})", "'x'"},
      {R"({"format": "corridor-events/1", "events": [{"t_s": -1, "event": "gps-lost"}]})",
       "'events[0].t_s'"},
      {R"({"format": "corridor-events/1", "events": [{"event": "gps-lost"}]})", "'events[0].t_s'"},
      {R"({"format": "corridor-events/1", "events": [{"t_s": 1, "event": "rain"}]})",
       "'events[0].event'"},
      {R"({"format": "corridor-events/1", "events": [{"t_s": 1, "event": "gps-lost", "landmark": 2}]})",
       "'events[0].landmark'"},
      {R"({"format": "corridor-events/1", "events": [{"t_s": 1, "event": "gps-lost", "box": {"min": [0, 0, 0], "max": [1, 0, 1]}}]})",
       "'events[0].box'"},
      {R"({"format": "corridor-events/1", "events": [{"t_s": 1, "event": "landmark-missing", "landmark": -2}]})",
       "'events[0].landmark'"},
      {R"({"format": "corridor-events/1", "events": [{"t_s": 1, "event": "mode-failed", "mode": "ins"}]})",
       "'events[0].mode'"},
      {R"({"format": "corridor-events/1", "events": [{"t_s": 1, "t_s": 2, "event": "gps-lost"}]})",
       "repeated"},
      {R"({"format": "corridor-events/1", "events": [{"t_s": 1, "event": "wall-missing", "radius_m": 0}]})",
       "'events[0].radius_m'"},
      {R"({"format": "corridor-events/1", "events": [)", "not valid JSON"},
      {R"([[[[[[[[[[1]]]]]]]]]])", "nested"},
      {R"([])", "object at top level"},
  };
  for (const auto& [text, expected] : bad) {
    Result<std::vector<Observation>> r = parse_event_file(text, "e.json");
    ASSERT_FALSE(r) << text;
    EXPECT_EQ(r.error().message.rfind("e.json", 0), 0u) << r.error().message;
    EXPECT_NE(r.error().message.find(expected), std::string::npos) << r.error().message;
  }
  EXPECT_FALSE(read_event_file("/dev/zero"));
  EXPECT_FALSE(read_event_file("/nonexistent/events.json"));
}

TEST(Observation, EditsOnlyRemoveWhatTheyName) {
  Scenario s = testing::canyon_scenario();
  s.landmarks = {Vec3(0, 40, 0), Vec3(0, 60, 0)};
  const PlanningSession session(s);
  const AvailabilityMaps& before = session.availability();
  const LatticeGeometry& g = session.map().geometry();

  AvailabilityMaps boxed = before;
  const Observation box = *parse_observation("gps-lost:box=-20/-50/0/20/10/42");
  apply_observation(box, s, Vec3::Zero(), boxed);
  const NodeId inside = g.id(*g.nearest(Vec3(0, 0, 12)));
  const NodeId outside = g.id(*g.nearest(Vec3(0, 100, 12)));
  ASSERT_TRUE(before.available(inside, NavigationMode::kGps));
  ASSERT_TRUE(before.available(outside, NavigationMode::kGps));
  EXPECT_FALSE(boxed.available(inside, NavigationMode::kGps));
  EXPECT_TRUE(boxed.available(inside, NavigationMode::kIns));
  EXPECT_TRUE(boxed.available(outside, NavigationMode::kGps));
  EXPECT_EQ(boxed.navigation_mask(inside) | bit(NavigationMode::kGps),
            before.navigation_mask(inside));

  // Landmark 0 gone: nodes that saw only it lose landmark navigation, those that saw both keep
  // landmark 1.
  AvailabilityMaps no_landmark = before;
  apply_observation(*parse_observation("landmark-missing:0"), s, Vec3::Zero(), no_landmark);
  std::size_t saw_zero = 0;
  for (NodeId n = 0; n < NodeId(g.node_count()); ++n) {
    const auto seen = before.visible_landmarks(n);
    const bool zero = std::find(seen.begin(), seen.end(), 0u) != seen.end();
    const bool one = std::find(seen.begin(), seen.end(), 1u) != seen.end();
    saw_zero += zero ? 1 : 0;
    const auto after = no_landmark.visible_landmarks(n);
    ASSERT_EQ(after.size(), seen.size() - (zero ? 1 : 0));
    ASSERT_EQ(no_landmark.available(n, NavigationMode::kLandmark),
              before.available(n, NavigationMode::kLandmark) && one);
  }
  EXPECT_GT(saw_zero, 0u);

  // No wall within 5 m of a canyon point; walls further away stay.
  AvailabilityMaps walls = before;
  const Vec3 near(-10, 50, 12);
  apply_observation(*parse_observation("wall-missing:radius=5"), s, near, walls);
  const NodeId at_wall = g.id(*g.nearest(near));
  const NodeId far_wall = g.id(*g.nearest(Vec3(-10, 30, 12)));
  ASSERT_TRUE(before.wall_in_range(at_wall));
  ASSERT_TRUE(before.wall_in_range(far_wall));
  EXPECT_FALSE(walls.wall_in_range(at_wall));
  EXPECT_TRUE(walls.wall_in_range(far_wall));
  EXPECT_FALSE(observation_problem(*parse_observation("landmark-missing:2"), s).empty());
  EXPECT_TRUE(observation_problem(*parse_observation("landmark-missing:1"), s).empty());
}

}  // namespace
}  // namespace corridor
