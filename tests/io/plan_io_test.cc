#include "corridor/io/plan_io.h"

#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "corridor/core/wall.h"

namespace corridor {
namespace {

Plan sample_plan() {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1e3, 1e3);
  Plan plan;
  plan.scenario = "canyon";
  plan.modes = "TEST3";
  plan.execution_model = ExecutionModelKind::kJoint;
  plan.status = PlanStatus::kFound;
  for (PlanPath* path : {&plan.raw, &plan.smoothed}) {
    for (int n = 0; n < 4; ++n) {
      PlanNode node;
      node.index = {n, 2 * n, 3};
      node.position = Vec3(u(rng), 1.0 / 3.0, 1e-300);
      node.t_s = 0.1 * n;
      // Random covariances (A A^T: the reader refuses matrices that are not covariances).
      const Mat6 a = Mat6::NullaryExpr([&](Eigen::Index, Eigen::Index) { return u(rng); });
      const Mat6 b = Mat6::NullaryExpr([&](Eigen::Index, Eigen::Index) { return u(rng); });
      node.P = 1e-7 * a * a.transpose();
      node.E = b * b.transpose();
      if (n > 0) {
        node.navigation = NavigationMode(n % 4);
        node.guidance = GuidanceMode(n % 2);
        if (node.guidance == GuidanceMode::kWallFollowing) {
          node.guidance_reference = to_reference(Wall{Vec3(0, -1, 0), 9.0, Vec3(1, 2, 3)});
        }
      }
      path->nodes.push_back(node);
    }
    path->cost_m3 = 123456.789012345678;
    path->length_m = std::nextafter(187.2, 200.0);
  }
  plan.stats = {12, 34, 56, 7.25, 1u << 20};
  return plan;
}

TEST(PlanIo, RoundTripIsExact) {
  const Plan plan = sample_plan();
  const PlanWriteOptions with_time{.record_time = true};
  const std::string text = plan_to_json(plan, with_time);
  const auto back = parse_plan(text, "<plan>");
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(plan_to_json(*back, with_time), text);
  EXPECT_EQ(back->stats.time_ms, plan.stats.time_ms);
  for (std::size_t n = 0; n < plan.raw.nodes.size(); ++n) {
    const PlanNode& a = plan.raw.nodes[n];
    const PlanNode& b = back->raw.nodes[n];
    EXPECT_EQ(std::memcmp(a.E.data(), b.E.data(), sizeof(double) * 36), 0);
    EXPECT_EQ(std::memcmp(a.P.data(), b.P.data(), sizeof(double) * 36), 0);
    EXPECT_EQ(a.position, b.position);
    EXPECT_EQ(a.navigation, b.navigation);
    EXPECT_EQ(a.guidance, b.guidance);
    EXPECT_EQ(a.guidance_reference, b.guidance_reference);
  }
  EXPECT_EQ(back->raw.length_m, plan.raw.length_m);
}

TEST(PlanIo, TimeIsWrittenOnlyWhenAskedFor) {
  const Plan plan = sample_plan();
  EXPECT_NE(plan_to_json(plan).find("\"time_ms\": 0.0"), std::string::npos);
  EXPECT_NE(plan_to_json(plan, {.record_time = true}).find("\"time_ms\": 7.25"), std::string::npos);
}

TEST(PlanIo, FirstNodeHasNoModes) {
  const std::string text = plan_to_json(sample_plan());
  EXPECT_NE(text.find("\"navigation\": null"), std::string::npos);
}

struct BadPlan {
  const char* find;
  const char* replace;
  const char* message;
};

// Applies each case's edit to `good` and expects the reader to refuse it naming c.message.
void expect_refused(const std::string& good, std::initializer_list<BadPlan> cases) {
  for (const BadPlan& c : cases) {
    std::string text = good;
    const auto at = text.find(c.find);
    ASSERT_NE(at, std::string::npos) << c.find;
    text.replace(at, std::strlen(c.find), c.replace);
    const auto plan = parse_plan(text, "bad.json");
    ASSERT_FALSE(plan.ok()) << c.replace;
    EXPECT_NE(plan.error().message.find(c.message), std::string::npos) << plan.error().message;
    EXPECT_EQ(plan.error().message.rfind("bad.json", 0), 0u) << plan.error().message;
  }
}

TEST(PlanIo, RefusesBadFilesNamingTheKey) {
  const std::string good = plan_to_json(sample_plan());
  expect_refused(
      good,
      {
          {"\"format\": \"corridor-plan/1\"", "\"format\": \"corridor-plan/9\"", "key 'format'"},
          {"\"status\": \"found\"", "\"status\": \"lost\"", "key 'status'"},
          {"\"modes\": \"TEST3\"", "\"modes\": 3", "key 'modes': expected a string"},
          {"\"scenario\"", "\"scenery\"", "key 'scenery': expected no such key"},
          {"\"navigation\": \"gps\"", "\"navigation\": \"radar\"", "raw.nodes[1].navigation"},
          {"\"t_s\": 0.1", "\"t_s\": \"soon\"", "raw.nodes[1].t_s"},
          {"\"expanded\": 12", "\"expanded\": -12", "stats.expanded"},
      });
}

// Wall following's reference is written as the node's "wall" object with the keys of
// docs/formats.md in their order, by the generic writer of the mode's declared fields; an optional
// field may be absent; the reader names the key of a bad field.
TEST(PlanIo, WallObjectKeepsTheFormatsKeys) {
  const std::string text = plan_to_json(sample_plan());
  const auto wall = text.find("\"wall\": {");
  ASSERT_NE(wall, std::string::npos);
  const auto normal = text.find("\"normal\": [", wall);
  const auto distance = text.find("\"distance\": 9.0", wall);
  const auto centre = text.find("\"face_centre\": [", wall);
  EXPECT_LT(normal, distance);
  EXPECT_LT(distance, centre);
  EXPECT_LT(centre, text.find('}', wall));

  std::string no_centre = text;
  const auto cut = distance + std::strlen("\"distance\": 9.0");
  no_centre.erase(cut, text.find(']', centre) + 1 - cut);
  const auto back = parse_plan(no_centre, "no_centre.json");
  ASSERT_TRUE(back.ok()) << back.error().message;
  const std::optional<Wall> read = followed_wall(back->raw.nodes[1].guidance_reference);
  ASSERT_TRUE(read.has_value());
  EXPECT_EQ(read->normal, Vec3(0, -1, 0));
  EXPECT_EQ(read->distance, 9.0);
  EXPECT_EQ(read->face_centre, Vec3::Zero());
  EXPECT_FALSE(back->raw.nodes[2].guidance_reference.has_value());  // waypoint

  expect_refused(text, {
                           {"\"distance\": 9.0", "\"distance\": \"far\"",
                            "raw.nodes[1].wall.distance': expected a number"},
                           {"\"wall\": {", "\"wall\": {\"colour\": 1, ",
                            "raw.nodes[1].wall.colour': expected no such key"},
                           {"\"normal\": [", "\"normal\": [7, ",
                            "raw.nodes[1].wall.normal': expected a list of 3 numbers"},
                           {"\"wall\": {", "\"wall\": 4, \"lat_lon\": {",
                            "raw.nodes[1].wall': expected an object"},
                       });
}

TEST(PlanIo, RefusesGarbageTruncationAndWrongShapes) {
  const std::string good = plan_to_json(sample_plan());
  for (const std::string& text :
       {std::string(""),
        std::string("\x7f"
                    "ELF\x01\x02",
                    6),
        good.substr(0, good.size() / 2), std::string("[1, 2, 3]"), std::string(100000, '[')}) {
    EXPECT_FALSE(parse_plan(text, "bad.json").ok());
  }
  std::string row5 = good;
  const auto at = row5.find("\"E\": [");
  row5.insert(at + 6, "[1, 2, 3, 4, 5, 6],");  // seven rows
  const auto plan = parse_plan(row5, "bad.json");
  ASSERT_FALSE(plan.ok());
  EXPECT_NE(plan.error().message.find("6 x 6"), std::string::npos) << plan.error().message;
}

Plan georeferenced_plan() {
  Plan plan = sample_plan();
  plan.georeference = Georeference{"EPSG:7415", Vec3(90409.0, 435440.0, -0.5),
                                   Vec3(51.9037, 4.4486, -0.5), "NAP", LocalFrame::kCrs};
  for (PlanNode& node : plan.smoothed.nodes) node.lat_lon = Vec2(51.9041, 4.4492 + 1e-9);
  return plan;
}

TEST(PlanIo, GeoreferenceRoundTripsExactly) {
  const Plan plan = georeferenced_plan();
  const std::string text = plan_to_json(plan);
  EXPECT_NE(text.find("\"local_frame\": \"crs\""), std::string::npos);
  EXPECT_NE(text.find("\"lat_lon\": ["), std::string::npos);
  const auto back = parse_plan(text, "<plan>");
  ASSERT_TRUE(back.ok()) << back.error().message;
  ASSERT_TRUE(back->georeference.has_value());
  EXPECT_EQ(back->georeference->crs, "EPSG:7415");
  EXPECT_EQ(back->georeference->height_datum, "NAP");
  EXPECT_EQ(back->georeference->origin_crs, plan.georeference->origin_crs);
  EXPECT_EQ(back->smoothed.nodes[1].lat_lon, plan.smoothed.nodes[1].lat_lon);
  EXPECT_FALSE(back->raw.nodes[1].lat_lon.has_value());
  EXPECT_EQ(plan_to_json(*back), text);
  EXPECT_EQ(plan_to_json(sample_plan()).find("georeference"), std::string::npos);
}

TEST(PlanIo, RefusesBadGeoreferences) {
  const std::string good = plan_to_json(georeferenced_plan());
  expect_refused(
      good,
      {
          {"\"local_frame\": \"crs\"", "\"local_frame\": \"ned\"", "georeference.local_frame"},
          {"\"crs\": \"EPSG:7415\"", "\"crs\": \"\"", "georeference.crs"},
          {"\"height_datum\": \"NAP\"", "\"height_datum\": 5", "georeference.height_datum"},
          {"\"lat_lon\": [\n          51.9041", "\"lat_lon\": [\n          91.9041",
           "smoothed.nodes[0].lat_lon"},
      });
}

TEST(PlanIo, ReadingAMissingFileSaysSo) {
  const auto plan = read_plan("/nonexistent/plan.json");
  ASSERT_FALSE(plan.ok());
  EXPECT_NE(plan.error().message.find("cannot open"), std::string::npos);
}

}  // namespace
}  // namespace corridor
