// The viewer's scene and page: greedy meshing is exact, the scene carries what the planner saw
// (boxes, availability bytes, 2-sigma and augmented shapes), the page is self-contained and
// deterministic, and simulated trajectories round-trip through corridor-sim/1.
#include "corridor/view/viewer_page.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "corridor/safety/safety.h"
#include "corridor/simulation/simulation_report.h"
#include "support/scenarios.h"

namespace corridor {
namespace {

using Json = nlohmann::json;

LatticeGeometry small_geometry(const NodeIndex& size) {
  LatticeGeometry g;
  g.origin = Vec3(-1.0, 2.0, 0.0);
  g.resolution = Vec3(2.0, 1.0, 3.0);
  g.size = size;
  return g;
}

// Every node of class `cls` is in exactly one box, and no box holds another class.
void expect_exact_cover(const LatticeGeometry& g, const std::vector<std::uint8_t>& classes,
                        std::uint8_t cls, const std::vector<NodeBox>& boxes) {
  std::vector<int> hits(classes.size(), 0);
  for (const NodeBox& b : boxes) {
    ASSERT_LT(b.begin.i, b.end.i);
    ASSERT_LT(b.begin.j, b.end.j);
    ASSERT_LT(b.begin.k, b.end.k);
    for (int k = b.begin.k; k < b.end.k; ++k) {
      for (int j = b.begin.j; j < b.end.j; ++j) {
        for (int i = b.begin.i; i < b.end.i; ++i) {
          const NodeId id = g.id({i, j, k});
          EXPECT_EQ(classes[id], cls) << "box covers a node of another class";
          ++hits[id];
        }
      }
    }
  }
  for (std::size_t id = 0; id < classes.size(); ++id) {
    EXPECT_EQ(hits[id], classes[id] == cls ? 1 : 0) << "node " << id;
  }
}

TEST(MergeVoxels, FullLatticeIsOneBox) {
  const LatticeGeometry g = small_geometry({5, 4, 3});
  const std::vector<std::uint8_t> classes(g.node_count(), 1);
  const auto boxes = merge_voxels(g, classes, 1);
  ASSERT_EQ(boxes.size(), 1u);
  EXPECT_EQ(boxes[0], (NodeBox{{0, 0, 0}, {5, 4, 3}}));
  EXPECT_TRUE(merge_voxels(g, classes, 2).empty());
}

TEST(MergeVoxels, LShapeIsTwoBoxes) {
  // Layer 0 of a 4 x 3 lattice:  row j=0: 1 1 1 1, rows j=1,2: 1 0 0 0.
  const LatticeGeometry g = small_geometry({4, 3, 1});
  std::vector<std::uint8_t> classes(g.node_count(), 0);
  for (int i = 0; i < 4; ++i) classes[g.id({i, 0, 0})] = 1;
  classes[g.id({0, 1, 0})] = 1;
  classes[g.id({0, 2, 0})] = 1;
  const auto boxes = merge_voxels(g, classes, 1);
  ASSERT_EQ(boxes.size(), 2u);
  EXPECT_EQ(boxes[0], (NodeBox{{0, 0, 0}, {4, 1, 1}}));
  EXPECT_EQ(boxes[1], (NodeBox{{0, 1, 0}, {1, 3, 1}}));
}

TEST(MergeVoxels, RandomMasksAreCoveredExactly) {
  const LatticeGeometry g = small_geometry({9, 7, 5});
  std::mt19937 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<std::uint8_t> classes(g.node_count());
    std::uniform_int_distribution<int> pick(0, 3);
    for (auto& c : classes) c = std::uint8_t(pick(rng));
    for (std::uint8_t cls = 1; cls <= 3; ++cls) {
      expect_exact_cover(g, classes, cls, merge_voxels(g, classes, cls));
    }
  }
}

TEST(MergeVoxels, WrongSizeGivesNothing) {
  const LatticeGeometry g = small_geometry({2, 2, 2});
  EXPECT_TRUE(merge_voxels(g, std::vector<std::uint8_t>(7, 1), 1).empty());
}

// A plan along a straight line at z = 12 with growing E.
Plan straight_plan(const Scenario& s) {
  Plan plan;
  plan.scenario = s.name;
  plan.modes = "TEST4";
  plan.execution_model = ExecutionModelKind::kJoint;
  plan.status = PlanStatus::kFound;
  const LatticeGeometry& g = s.lattice;
  for (int n = 0; n < 4; ++n) {
    PlanNode node;
    node.index = {50, 20 + 10 * n, 4};
    node.position = g.position(node.index);
    node.t_s = n * 20.0 / 3.5;
    if (n > 0) {
      node.navigation = n == 3 ? NavigationMode::kIns : NavigationMode::kGps;
      node.guidance = n == 2 ? GuidanceMode::kWallFollowing : GuidanceMode::kWaypoint;
    }
    node.E = Mat6::Identity() * (1.0 + n);
    node.E(0, 1) = node.E(1, 0) = 0.25;
    node.P = node.E;
    plan.smoothed.nodes.push_back(node);
  }
  plan.smoothed.length_m = 60.0;
  plan.smoothed.cost_m3 = 1234.5;
  plan.raw = plan.smoothed;
  return plan;
}

struct World {
  Scenario scenario = testing::canyon_scenario();
  OccupancyMap map = build_occupancy_map(scenario);
  AvailabilityMaps availability =
      AvailabilityMaps::compute(map, scenario.landmarks, scenario.availability);
  ViewerWorld view() const { return {scenario, map, availability}; }
};

std::vector<std::uint8_t> decode_base64(const std::string& text) {
  const std::string alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::vector<std::uint8_t> out;
  unsigned value = 0;
  int bits = 0;
  for (const char c : text) {
    if (c == '=') break;
    value = (value << 6) | unsigned(alphabet.find(c));
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(std::uint8_t((value >> bits) & 0xff));
    }
  }
  return out;
}

TEST(ViewerScene, CarriesWhatThePlannerSaw) {
  const World w;
  const ViewerWorld world = w.view();
  const Plan plan = straight_plan(w.scenario);
  const ViewerInput input{plan, &world};
  const Json scene = Json::parse(viewer_scene_json(input));
  EXPECT_EQ(scene["format"], "corridor-view/1");

  // Two buildings of 25 x 31 x 14 nodes each (x -60..-12 at 2 m, y 20..80, z 0..39 at 3 m) and
  // the ground layer k = 0 around them; voxels reach half a resolution beyond the nodes.
  const Json& buildings = scene["boxes"]["building"];
  ASSERT_EQ(buildings.size(), 12u);  // two boxes of six numbers
  EXPECT_DOUBLE_EQ(buildings[0].get<double>(), -61.0);
  EXPECT_DOUBLE_EQ(buildings[1].get<double>(), 19.0);
  EXPECT_DOUBLE_EQ(buildings[2].get<double>(), -1.5);
  EXPECT_DOUBLE_EQ(buildings[3].get<double>(), -11.0);
  EXPECT_DOUBLE_EQ(buildings[4].get<double>(), 81.0);
  EXPECT_DOUBLE_EQ(buildings[5].get<double>(), 40.5);
  EXPECT_FALSE(scene["boxes"]["ground"].empty());
  EXPECT_TRUE(scene["boxes"]["other"].empty());

  // One availability byte per node, matching the maps.
  const std::vector<std::uint8_t> bytes =
      decode_base64(scene["availability"]["nodes"].get<std::string>());
  ASSERT_EQ(bytes.size(), w.map.geometry().node_count());
  // The wall bit follows the navigation modes' bits (one per registered mode).
  const unsigned wall_bit = 1u << unsigned(kNavigationModeCount);
  EXPECT_EQ(scene["availability"]["bits"]["wall"].get<unsigned>(), wall_bit);
  std::size_t gps_denied_free = 0;
  for (std::size_t id = 0; id < bytes.size(); ++id) {
    const NodeId n = NodeId(id);
    const std::uint8_t expected =
        w.map.occupied(n) ? 0
                          : std::uint8_t(w.availability.navigation_mask(n) |
                                         (w.availability.wall_in_range(n) ? wall_bit : 0u));
    ASSERT_EQ(bytes[id], expected) << "node " << id;
    if (!w.map.occupied(n) && !w.availability.available(n, NavigationMode::kGps)) {
      ++gps_denied_free;
    }
  }
  // The GPS-denied boxes hold exactly the free GPS-denied nodes (each box's volume in nodes).
  const Json& denied = scene["boxes"]["gps_denied"];
  double denied_nodes = 0.0;
  for (std::size_t b = 0; b < denied.size(); b += 6) {
    denied_nodes += (denied[b + 3].get<double>() - denied[b].get<double>()) / 2.0 *
                    (denied[b + 4].get<double>() - denied[b + 1].get<double>()) / 2.0 *
                    (denied[b + 5].get<double>() - denied[b + 2].get<double>()) / 3.0;
  }
  EXPECT_GT(gps_denied_free, 0u);
  EXPECT_NEAR(denied_nodes, double(gps_denied_free), 1e-6);
  // The flight level: layer 4 (z = 12) holds every node of the path.
  EXPECT_EQ(scene["availability"]["default_layer"], 4);

  // Shapes: 4 E_X and the augmented ellipsoid, upper triangles.
  const Json& path = scene["plan"]["smoothed"];
  ASSERT_EQ(path["ex"].size(), 4u * 6u);
  EXPECT_DOUBLE_EQ(path["ex"][6].get<double>(), 8.0);  // node 1: 4 * 2
  EXPECT_DOUBLE_EQ(path["ex"][7].get<double>(), 1.0);  // 4 * 0.25
  const Mat3 E_X = plan.smoothed.nodes[1].E.topLeftCorner<3, 3>();
  const Mat3 M = augmented_shape(E_X, safety_shape(w.scenario.vehicle.safety_distance));
  EXPECT_NEAR(path["aug"][6].get<double>(), M(0, 0), 1e-5 * M(0, 0));
  EXPECT_NEAR(path["aug"][9].get<double>(), M(1, 1), 1e-5 * M(1, 1));
  EXPECT_EQ(path["nav"], Json({-1, 1, 1, 0}));
  EXPECT_EQ(path["guid"], Json({-1, 0, 1, 0}));
  // Mode shares by length: 2/3 GPS, 1/3 INS; 1/3 wall following.
  EXPECT_NEAR(scene["plan"]["shares"]["navigation"]["gps"].get<double>(), 2.0 / 3.0, 1e-5);
  EXPECT_NEAR(scene["plan"]["shares"]["navigation"]["ins"].get<double>(), 1.0 / 3.0, 1e-5);
  EXPECT_NEAR(scene["plan"]["shares"]["guidance"]["wall_following"].get<double>(), 1.0 / 3.0, 1e-5);
  EXPECT_TRUE(scene["notes"].empty());
}

TEST(ViewerScene, WithoutScenarioSaysWhatIsMissing) {
  const World w;
  const Plan plan = straight_plan(w.scenario);
  const Json scene = Json::parse(viewer_scene_json({plan}));
  EXPECT_TRUE(scene["boxes"].is_null());
  EXPECT_TRUE(scene["plan"]["smoothed"]["aug"].is_null());
  ASSERT_EQ(scene["notes"].size(), 1u);
  EXPECT_NE(scene["notes"][0].get<std::string>().find("--scenario"), std::string::npos);
}

TEST(ViewerScene, BigMapsLeaveOutAvailabilityAndSaySo) {
  const World w;
  const ViewerWorld world = w.view();
  const Plan plan = straight_plan(w.scenario);
  ViewerInput input{plan, &world};
  input.max_availability_nodes = 1000;
  const Json scene = Json::parse(viewer_scene_json(input));
  EXPECT_TRUE(scene["availability"].is_null());
  ASSERT_EQ(scene["notes"].size(), 1u);
  EXPECT_NE(scene["notes"][0].get<std::string>().find("availability"), std::string::npos);
}

TEST(ViewerScene, TextCannotEndTheScriptElement) {
  World w;
  w.scenario.name = "</script><script>alert(1)</script>";
  const ViewerWorld world = w.view();
  Plan plan = straight_plan(w.scenario);
  plan.scenario = w.scenario.name;
  const std::string text = viewer_scene_json({plan, &world});
  EXPECT_EQ(text.find('<'), std::string::npos);
  EXPECT_EQ(Json::parse(text)["scenario"]["name"], w.scenario.name);
}

TEST(ViewerPage, SelfContainedAndDeterministic) {
  const World w;
  const ViewerWorld world = w.view();
  const Plan plan = straight_plan(w.scenario);
  const Result<std::string> page = viewer_page({plan, &world});
  if (!viewer_available()) {
    ASSERT_FALSE(page);
    EXPECT_NE(page.error().message.find("npm"), std::string::npos) << page.error().message;
    GTEST_SKIP() << "this build has no viewer: " << viewer_unavailable_reason();
  }
  ASSERT_TRUE(page) << page.error().message;
  EXPECT_EQ(page->find("{{"), std::string::npos) << "a placeholder was left";
  EXPECT_EQ(page->find("<script src"), std::string::npos);
  EXPECT_EQ(page->find("<link"), std::string::npos);
  EXPECT_NE(page->find("Permission is hereby granted"), std::string::npos) << "three's licence";
  EXPECT_NE(page->find("three.js " + viewer_three_version()), std::string::npos);
  EXPECT_NE(page->find("OrbitControls"), std::string::npos);
  const Result<std::string> again = viewer_page({plan, &world});
  ASSERT_TRUE(again);
  EXPECT_EQ(*page, *again);
  // The page writer leaves the page and no temporary beside it.
  const auto dir = std::filesystem::temp_directory_path() / "corridor_viewer_page_test";
  std::filesystem::create_directories(dir);
  const std::string file = (dir / "page.html").string();
  ASSERT_TRUE(write_viewer_page({plan, &world}, file));
  std::ifstream in(file, std::ios::binary);
  const std::string written((std::istreambuf_iterator<char>(in)), {});
  EXPECT_EQ(written, *page);
  EXPECT_FALSE(std::filesystem::exists(file + ".tmp"));
  const Status refused = write_viewer_page({plan, &world}, (dir / "no" / "page.html").string());
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error().code, ErrorCode::kIo);
  std::filesystem::remove_all(dir);
}

// A report with two sampled trajectories, the second collided at its sample 2.
SimulationReport report_with_tracks() {
  SimulationReport report;
  report.scenario = "test-canyon";
  report.plan_modes = "TEST4";
  report.plan_execution_model = "joint";
  report.runs = 2;
  report.requested_runs = 2;
  report.json_trajectories = 5;
  report.plan.name = "plan";
  report.plan.collisions = 1;
  report.plan.collision_rate = 0.5;
  report.plan.trajectories = {{Vec3(0, 0, 12), Vec3(0, 1.0004, 12), Vec3(0, 2, 12.25)},
                              {Vec3(0, 0, 12), Vec3(0.5, 1, 12), Vec3(1.1234567, 2, 12)}};
  report.plan.trajectory_collided = {false, true};
  report.plan.trajectory_collision_sample = {0, 2};
  return report;
}

TEST(SimulationTracks, RoundTripThroughTheReport) {
  const auto dir = std::filesystem::temp_directory_path() / "corridor_simulation_tracks_test";
  std::filesystem::create_directories(dir);
  const std::string file = (dir / "sim.json").string();
  ASSERT_TRUE(write_text_file(file, simulation_report_to_json(report_with_tracks())));
  const Result<SimulationTracks> tracks = read_simulation_tracks(file);
  ASSERT_TRUE(tracks) << tracks.error().message;
  EXPECT_EQ(tracks->scenario, "test-canyon");
  EXPECT_EQ(tracks->runs, 2u);
  EXPECT_EQ(tracks->collisions, 1u);
  ASSERT_EQ(tracks->tracks.size(), 2u);
  EXPECT_FALSE(tracks->tracks[0].collided);
  EXPECT_FALSE(tracks->tracks[0].collision);
  EXPECT_DOUBLE_EQ(tracks->tracks[0].points[1].y(), 1.0);  // to the millimetre
  EXPECT_TRUE(tracks->tracks[1].collided);
  ASSERT_TRUE(tracks->tracks[1].collision);
  EXPECT_DOUBLE_EQ(tracks->tracks[1].collision->x(), 1.123);  // the point of sample 2
  EXPECT_EQ(tracks->tracks[1].run, 1u);

  // Without --json-trajectories the report has none, and the reader names the option.
  SimulationReport plain = report_with_tracks();
  plain.json_trajectories = 0;
  ASSERT_TRUE(write_text_file(file, simulation_report_to_json(plain)));
  const Result<SimulationTracks> missing = read_simulation_tracks(file);
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().message.find("--json-trajectories"), std::string::npos);

  ASSERT_TRUE(write_text_file(file, "{\"format\": \"corridor-plan/1\"}"));
  const Result<SimulationTracks> wrong = read_simulation_tracks(file);
  ASSERT_FALSE(wrong);
  EXPECT_NE(wrong.error().message.find("corridor-sim/1"), std::string::npos);
  EXPECT_NE(wrong.error().message.find(file), std::string::npos);

  ASSERT_TRUE(write_text_file(file,
                              "{\"format\": \"corridor-sim/1\", \"scenario\": \"x\", "
                              "\"runs\": 2, \"plan\": {\"collisions\": 0, "
                              "\"collision_rate\": 0, \"trajectories\": [{\"run\": 0, "
                              "\"collided\": false, \"collision\": null, \"positions\": "
                              "[[1, 2]]}]}}"));
  const Result<SimulationTracks> short_point = read_simulation_tracks(file);
  ASSERT_FALSE(short_point);
  EXPECT_NE(short_point.error().message.find("positions[0]"), std::string::npos);
  EXPECT_FALSE(read_simulation_tracks((dir / "absent.json").string()));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace corridor
