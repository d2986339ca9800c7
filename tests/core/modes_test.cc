#include "corridor/core/modes.h"

#include <gtest/gtest.h>

#include <set>
#include <string>
#include <type_traits>

#include "corridor/core/guidance_reference.h"
#include "corridor/core/mode_descriptor.h"
#include "corridor/core/wall.h"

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

// What every registered guidance mode's descriptor must hold (docs/extending.md), without a line
// per mode: a mode with a reference names what is missing without one, declares plan-file fields
// that fit a GuidanceReference and do not overlap, under a plan key no other mode or fixed node key
// uses; a mode without one declares none.
TEST(GuidanceRegistry, EveryDescriptorKeepsTheContract) {
  std::set<std::string> plan_keys{"index",    "position", "t_s", "navigation",
                                  "guidance", "P",        "E",   "lat_lon"};
  std::set<std::string_view> short_labels{""};  // non-empty and unique
  for (int m = 0; m < kGuidanceModeCount; ++m) {
    const GuidanceModeDescriptor& d = descriptor(GuidanceMode(m));
    EXPECT_FALSE(d.label.empty()) << m;
    EXPECT_TRUE(short_labels.insert(d.short_label).second) << m << " " << d.short_label;
    EXPECT_EQ(parse_guidance_mode(to_string(GuidanceMode(m))), GuidanceMode(m));
    if (!d.needs_edge_reference) {
      EXPECT_TRUE(d.plan_key.empty() && d.plan_fields.empty()) << m;
      EXPECT_EQ(d.loop_value_count, 0) << m;
      continue;
    }
    EXPECT_FALSE(d.unavailable_text.empty()) << m;
    ASSERT_FALSE(d.plan_key.empty()) << m;
    EXPECT_TRUE(plan_keys.insert(std::string(d.plan_key)).second) << d.plan_key;
    std::vector<bool> used(GuidanceReference::kCapacity, false);
    std::set<std::string_view> field_keys;
    std::size_t end = 0;
    for (const GuidanceReferenceField& f : d.plan_fields) {
      EXPECT_TRUE(field_keys.insert(f.key).second) << f.key;
      EXPECT_GE(f.count, 1) << f.key;
      ASSERT_LE(std::size_t(f.offset) + f.count, GuidanceReference::kCapacity) << f.key;
      for (std::size_t i = f.offset; i < std::size_t(f.offset) + f.count; ++i) {
        EXPECT_FALSE(used[i]) << f.key << " overlaps at value " << i;
        used[i] = true;
      }
      end = std::max(end, std::size_t(f.offset) + f.count);
    }
    // The closed loop's values are written to the file (a plan read back flies the same loop).
    EXPECT_LE(std::size_t(d.loop_value_count), end) << m;
    for (std::size_t i = 0; i < d.loop_value_count; ++i) EXPECT_TRUE(used[i]) << m << " " << i;
  }
  // The paper's two laws, in the paper's TEST sets.
  EXPECT_FALSE(descriptor(GuidanceMode::kWaypoint).needs_edge_reference);
  EXPECT_EQ(descriptor(GuidanceMode::kWallFollowing).plan_key, "wall");
  EXPECT_EQ(ModeSet::paper().guidance,
            bit(GuidanceMode::kWaypoint) | bit(GuidanceMode::kWallFollowing));
  EXPECT_EQ(parse_mode_set("TEST5")->guidance, kAllGuidanceModes);
}

TEST(GuidanceReference, IsAnOpaqueValue) {
  static_assert(std::is_trivially_copyable_v<GuidanceReference>);
  const Wall wall{Vec3(0.6, -0.8, 0.0), 7.25, Vec3(1.5, -2.0, 12.0)};
  const GuidanceReference reference = to_reference(wall);
  EXPECT_EQ(reference.mode(), GuidanceMode::kWallFollowing);
  ASSERT_EQ(reference.values().size(), 7u);
  // The layout core/wall.h writes: normal, distance, face centre.
  EXPECT_EQ(reference.value(3), 7.25);
  EXPECT_EQ(reference.value(6), 12.0);
  EXPECT_EQ(reference.value(7), 0.0);  // past the end
  const Wall back = wall_of(reference);
  EXPECT_EQ(back.normal, wall.normal);
  EXPECT_EQ(back.distance, wall.distance);
  EXPECT_EQ(back.face_centre, wall.face_centre);
  GuidanceReference copy = reference;
  EXPECT_EQ(copy, reference);
  Wall other = wall;
  other.distance = 7.5;
  EXPECT_FALSE(to_reference(other) == reference);
  // Only wall following's reference is a wall.
  EXPECT_FALSE(followed_wall(GuidanceReference(GuidanceMode::kWaypoint, {})).has_value());
  EXPECT_FALSE(followed_wall(std::nullopt).has_value());
  EXPECT_EQ(followed_wall(reference)->distance, 7.25);
  // More values than the capacity are dropped, never written past the end.
  const std::array<double, GuidanceReference::kCapacity + 2> many{1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
  EXPECT_EQ(GuidanceReference(GuidanceMode::kWallFollowing, many).values().size(),
            GuidanceReference::kCapacity);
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
