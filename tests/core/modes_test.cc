#include "corridor/core/modes.h"

#include <gtest/gtest.h>

namespace corridor {
namespace {

TEST(ModeSet, BenchmarkSetsAreNested) {
  const ModeSet t1 = *parse_mode_set("TEST1"), t2 = *parse_mode_set("TEST2");
  const ModeSet t3 = *parse_mode_set("TEST3"), t4 = *parse_mode_set("TEST4");
  EXPECT_TRUE(t1.has(NavigationMode::kIns) && t1.has(NavigationMode::kGps));
  EXPECT_FALSE(t1.has(NavigationMode::kOpticalFlow) || t1.has(GuidanceMode::kWallFollowing));
  EXPECT_TRUE(t2.has(NavigationMode::kOpticalFlow) && !t2.has(NavigationMode::kLandmark));
  EXPECT_TRUE(t3.has(GuidanceMode::kWallFollowing) && !t3.has(NavigationMode::kOpticalFlow));
  for (const ModeSet* s : {&t1, &t2, &t3}) {
    EXPECT_EQ(s->navigation & ~t4.navigation, 0);
    EXPECT_EQ(s->guidance & ~t4.guidance, 0);
  }
  EXPECT_EQ(t4.navigation, 0x0f);
  EXPECT_EQ(t4.guidance, 0x03);
}

TEST(ModeSet, CustomSpelling) {
  const auto set = parse_mode_set("nav=ins,landmark;guid=wall_following");
  ASSERT_TRUE(set.ok());
  EXPECT_TRUE(set->has(NavigationMode::kLandmark));
  EXPECT_FALSE(set->has(NavigationMode::kGps));
  EXPECT_FALSE(set->has(GuidanceMode::kWaypoint));
  EXPECT_EQ(set->name, "nav=ins,landmark;guid=wall_following");
  const auto nav_only = parse_mode_set("nav=gps");
  ASSERT_TRUE(nav_only.ok());
  EXPECT_EQ(nav_only->guidance, 0x03);  // omitted part: all guidance modes
}

TEST(ModeSet, RefusesUnknownNames) {
  EXPECT_FALSE(parse_mode_set("TEST5").ok());
  EXPECT_FALSE(parse_mode_set("nav=radar").ok());
  EXPECT_FALSE(parse_mode_set("fly=fast").ok());
  EXPECT_NE(parse_mode_set("nav=ins,radar").error().message.find("'radar'"), std::string::npos);
}

TEST(Modes, NamesRoundTrip) {
  for (int m = 0; m < kNavigationModeCount; ++m) {
    EXPECT_EQ(parse_navigation_mode(to_string(NavigationMode(m))), NavigationMode(m));
  }
  for (int m = 0; m < kGuidanceModeCount; ++m) {
    EXPECT_EQ(parse_guidance_mode(to_string(GuidanceMode(m))), GuidanceMode(m));
  }
}

}  // namespace
}  // namespace corridor
