#include "corridor/core/modes.h"

#include <gtest/gtest.h>

#include "corridor/core/mode_descriptor.h"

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
  // TEST4 is the paper's four navigation modes and both guidance modes, whatever else is
  // registered; TEST5 and `all` add every registered extension.
  EXPECT_EQ(t4.navigation, bit(NavigationMode::kIns) | bit(NavigationMode::kGps) |
                               bit(NavigationMode::kOpticalFlow) | bit(NavigationMode::kLandmark));
  EXPECT_EQ(t4.guidance, bit(GuidanceMode::kWaypoint) | bit(GuidanceMode::kWallFollowing));
  const ModeSet t5 = *parse_mode_set("TEST5");
  EXPECT_EQ(t5.navigation & t4.navigation, t4.navigation);
  for (int m = 0; m < kNavigationModeCount; ++m) EXPECT_TRUE(t5.has(NavigationMode(m))) << m;
  EXPECT_EQ(t5.guidance, t4.guidance);
  EXPECT_EQ(ModeSet::all().navigation, t5.navigation);
  EXPECT_EQ(ModeSet::paper().navigation, t4.navigation);
}

TEST(ModeRegistry, CountsAndMasksDeriveFromTheList) {
  EXPECT_EQ(kAllNavigationModes, (1 << kNavigationModeCount) - 1);
  EXPECT_EQ(kAllGuidanceModes, (1 << kGuidanceModeCount) - 1);
  EXPECT_EQ(kPaperNavigationModeCount, 4);
  EXPECT_EQ(to_string(NavigationMode(kNavigationModeCount - 1)).empty(), false);
  for (int m = 0; m < kNavigationModeCount; ++m) {
    const NavigationModeDescriptor& d = descriptor(NavigationMode(m));
    EXPECT_FALSE(d.label.empty()) << m;
    EXPECT_EQ(d.kml_colour.size(), 8u) << m;
    // A mode's own keys carry its name, so that two modes never claim the same key.
    for (const ModeParameter& p : d.parameters) {
      EXPECT_EQ(p.key.substr(0, to_string(NavigationMode(m)).size()), to_string(NavigationMode(m)))
          << p.key;
      EXPECT_TRUE(p.min_open ? p.default_value > p.min : p.default_value >= p.min) << p.key;
      EXPECT_TRUE(p.max_open ? p.default_value < p.max : p.default_value <= p.max) << p.key;
    }
  }
  // Only INS-only has no availability panel: every other mode has a rule to draw.
  EXPECT_TRUE(descriptor(NavigationMode::kIns).availability_title.empty());
  EXPECT_TRUE(descriptor(NavigationMode::kOpticalFlow).reads_height_above_terrain);
  EXPECT_TRUE(descriptor(NavigationMode::kLandmark).reads_landmarks);
  EXPECT_FALSE(descriptor(GuidanceMode::kWaypoint).needs_edge_reference);
  EXPECT_TRUE(descriptor(GuidanceMode::kWallFollowing).needs_edge_reference);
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
  EXPECT_FALSE(parse_mode_set("TEST6").ok());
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
