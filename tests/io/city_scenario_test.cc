// The city keys of the scenario reader (docs/formats.md, "City maps and georeferenced scenarios"):
// georeferenced lattices, endpoints in WGS84 and in the source CRS, operating limits as
// obstacles, and one clear message for each hostile scenario.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "corridor/problem/city_map.h"
#include "corridor/io/scenario.h"

namespace corridor {
namespace {

const std::string kScenarioDir = std::string(CORRIDOR_SOURCE_DIR) + "/scenarios/";

Result<Scenario> parse(const std::string& yaml, const std::string& name = "test.yaml") {
  return parse_scenario(yaml, kScenarioDir + name);
}

// The error message of a scenario that must be refused.
std::string refusal(const std::string& yaml) {
  Result<Scenario> s = parse(yaml);
  EXPECT_FALSE(s) << "accepted:\n" << yaml;
  return s ? std::string() : s.error().message;
}

void expect_contains(const std::string& text, const std::string& part) {
  EXPECT_NE(text.find(part), std::string::npos) << "'" << part << "' not in: " << text;
}

TEST(CityScenario, DelfshavenIsGeoreferencedInRdNew) {
  Result<Scenario> s = load_scenario(kScenarioDir + "delfshaven.yaml");
  ASSERT_TRUE(s) << s.error().message;
  ASSERT_TRUE(s->city);
  ASSERT_TRUE(s->georeference);
  const Georeference& g = *s->georeference;
  EXPECT_EQ(g.crs, "EPSG:7415");
  EXPECT_EQ(g.local_frame, LocalFrame::kCrs);
  EXPECT_EQ(g.height_datum, "NAP");
  EXPECT_EQ(g.origin_crs, Vec3(90409, 435440, 0));  // bounds min corner, lowest ground (NAP 0)
  // printf "90409 435440\n" | cs2cs -d 10 EPSG:28992 EPSG:4326 -> 51.9037127366 4.4486271296
  EXPECT_NEAR(g.origin_lat_lon_h.x(), 51.9037127366, 1e-7);
  EXPECT_NEAR(g.origin_lat_lon_h.y(), 4.4486271296, 1e-7);
  // 1045 m x 650 m x 30 m at 6 x 6 x 3 m.
  EXPECT_EQ(s->lattice.size.i, 175);
  EXPECT_EQ(s->lattice.size.j, 109);
  EXPECT_EQ(s->lattice.size.k, 11);
  EXPECT_EQ(s->lattice.origin, Vec3::Zero());
  // Voxelized by cells (the default): occupied nodes stand for their 6 x 6 x 3 m cells.
  EXPECT_EQ(s->city->map.occupied_cell_half_extent(), Vec3(3.0, 3.0, 1.5));
  // The goal in RD New: exactly CRS - origin_crs; 15 m above the terrain of its column.
  EXPECT_DOUBLE_EQ(s->goal.x(), 991.0);
  EXPECT_DOUBLE_EQ(s->goal.y(), 610.0);
  const OccupancyMap& map = s->city->map;
  const NodeIndex goal = *map.geometry().nearest(s->goal);
  EXPECT_DOUBLE_EQ(s->goal.z(), map.terrain_elevation(goal.i, goal.j) + 15.0);
  // The start in WGS84, 6 decimals (~0.1 m): cs2cs gives RD (90450, 435480) for it.
  //   printf "90450 435480\n" | cs2cs -d 6 EPSG:28992 EPSG:4326 -> 51.904077 4.449215
  EXPECT_NEAR(s->start.x(), 41.0, 0.1);
  EXPECT_NEAR(s->start.y(), 40.0, 0.1);
  EXPECT_TRUE(s->limits.ceiling);
  EXPECT_TRUE(s->limits.ceiling->above_ground);
  EXPECT_EQ(s->limits.ceiling->z, 30.0);
  EXPECT_EQ(s->city->model.objects.size(), 853u);
}

TEST(CityScenario, MunichIsEastNorthUpWithLimits) {
  Result<Scenario> s = load_scenario(kScenarioDir + "munich.yaml");
  ASSERT_TRUE(s) << s.error().message;
  const Georeference& g = *s->georeference;
  EXPECT_EQ(g.local_frame, LocalFrame::kEnu);
  EXPECT_EQ(g.origin_lat_lon_h, Vec3(48.135, 10.068, 0.0));
  EXPECT_EQ(g.height_datum, "ground");
  const CityMap& city = *s->city;
  EXPECT_EQ(city.model.count_by_height_source.at("levels"), 9);
  EXPECT_EQ(city.model.count_by_height_source.at("default"), 23);
  // The no-fly zone (lat 48.1362..48.1370, lon 10.0680..10.0690) is other from the ground up;
  // without limits (what the availability maps see) the same nodes are free.
  const OccupancyMap with = build_occupancy_map(*s);
  const OccupancyMap without = build_occupancy_map(*s, false);
  const LatticeGeometry& lattice = with.geometry();
  const Result<Vec3> inside = city.frame->lat_lon_to_local({48.1366, 10.0685}, 6.0);
  const Result<Vec3> outside = city.frame->lat_lon_to_local({48.1366, 10.0700}, 6.0);
  ASSERT_TRUE(inside && outside);
  const NodeIndex in = *lattice.nearest(*inside);
  const NodeIndex out = *lattice.nearest(*outside);
  EXPECT_EQ(with.label(in), Label::kOther);
  EXPECT_EQ(without.label(in), Label::kFree);
  EXPECT_EQ(with.label(out), Label::kFree);
  // The no-fly polygon's west edge is the bounds' west edge: about 74 m east of it is outside.
  EXPECT_NEAR(inside->x(), (10.0685 - 10.068) * 111'320.0 * std::cos(48.1366 * M_PI / 180), 0.5);
}

TEST(CityScenario, LimitsInABoxWorld) {
  Result<Scenario> s = parse(R"(
name: limits
map: {origin: [0, 0, 0], resolution: [2, 2, 2], size: [21, 21, 16]}
terrain: {elevation: 2}
limits:
  ceiling: {agl: 20}
  floor: {amsl: 6}
  no_fly:
    - {polygon: [[10, 10], [20, 10], [20, 20], [10, 20]], z_agl: [0, 8]}
start: {x: 2, y: 2, agl: 8}
goal: [38, 38, 10]
)");
  ASSERT_TRUE(s) << s.error().message;
  EXPECT_EQ(s->start, Vec3(2, 2, 10));  // agl above the flat terrain at z = 2
  const OccupancyMap map = build_occupancy_map(*s);
  auto label = [&](double x, double y, double z) {
    return map.label(*map.geometry().nearest({x, y, z}));
  };
  EXPECT_EQ(label(0, 0, 2), Label::kGround);    // the ground stays ground
  EXPECT_EQ(label(0, 0, 4), Label::kOther);     // below the floor (z < 6)
  EXPECT_EQ(label(0, 0, 6), Label::kFree);      // on the floor
  EXPECT_EQ(label(0, 0, 22), Label::kFree);     // on the ceiling (terrain 2 + 20)
  EXPECT_EQ(label(0, 0, 24), Label::kOther);    // above it
  EXPECT_EQ(label(14, 14, 10), Label::kOther);  // in the no-fly volume (z up to 2 + 8)
  EXPECT_EQ(label(14, 14, 12), Label::kFree);   // above it
  EXPECT_EQ(label(20, 20, 8), Label::kOther);   // on its corner: inside
  EXPECT_EQ(label(22, 14, 8), Label::kFree);    // beside it
}

TEST(CityScenario, RotterdamSubsetNeedsItsCrsStated) {
  const std::string base = R"(
name: rotterdam
map:
  source: ../data/cities/rotterdam_subset.json
  resolution: [4, 4, 3]
start: [20, 20, 12]
goal: [200, 200, 12]
)";
  const std::string message = refusal(base);
  expect_contains(message, "test.yaml:");
  expect_contains(message, "key 'map.crs'");
  expect_contains(message, "states no CRS");
  std::string with_crs = base;
  with_crs.replace(with_crs.find("  resolution"), 0, "  crs: EPSG:7415\n");
  Result<Scenario> s = parse(with_crs);
  ASSERT_TRUE(s) << s.error().message;
  EXPECT_EQ(s->georeference->crs, "EPSG:7415");
  EXPECT_EQ(s->city->crs_origin, "map.crs");
}

TEST(CityScenario, HostileScenariosGetOneClearMessage) {
  const std::string head = "name: bad\nmap:\n  source: ../data/cities/delfshaven.city.json\n";
  const std::string tail = "start: [40, 40, 12]\ngoal: [900, 600, 12]\n";
  struct Case {
    std::string yaml;
    std::vector<std::string> parts;
  };
  const std::vector<Case> cases = {
      {head + "  crs: EPSG:999999\n  resolution: [6, 6, 3]\n" + tail,
       {"test.yaml:4:", "key 'map.crs'", "unknown CRS 'EPSG:999999'"}},
      {head +
           "  resolution: [6, 6, 3]\nlimits:\n  no_fly:\n    - {polygon_lat_lon: [[51.90, "
           "4.45], [51.91, 4.45]], z_agl: [0, 100]}\n" +
           tail,
       {"key 'limits.no_fly[0].polygon_lat_lon'", "at least 3 points, got 2"}},
      {head +
           "  resolution: [6, 6, 3]\nlimits:\n  no_fly:\n    - {polygon: [[0, 0], [1, 1], "
           "[2, 2]], z_agl: [0, 100]}\n" +
           tail,
       {"encloses no area"}},
      {head +
           "  resolution: [6, 6, 3]\n  bounds: {min: [100000, 400000], max: [100100, "
           "400100]}\n" +
           tail,
       {"key 'map.bounds'", "do not overlap the data", "90409"}},
      {head + "  resolution: [0.01, 0.01, 0.01]\n  height: 100\n" + tail,
       {"key 'map'", "nodes, more than the limit", "of memory", "TiB"}},
      {head + "  resolution: [6, 6, 3]\nterrain: {elevation: 0}\n" + tail,
       {"key 'terrain'", "takes its terrain from the file"}},
      {head + "  resolution: [6, 6, 3]\n  colour: red\n" + tail, {"colour"}},
      {head + "  resolution: [6, 6, 3]\n  voxelization: corners\n" + tail,
       {"key 'map.voxelization'", "expected cell", "centre", "'corners'"}},
      {"name: bad\nmap:\n  source: ../data/cities/none.json\n  resolution: [6, 6, 3]\n" + tail,
       {"key 'map.source'", "none.json"}},
      {"name: bad\nmap:\n  source: ../data/cities/munich_small.osm\n  resolution: [4, 4, 3]\n"
       "start: {lat: 48.1352, lon: 10.0693, amsl: 530}\ngoal: [100, 100, 12]\n",
       {"key 'start'", "amsl needs the ground's height above sea level"}},
      {"name: bad\nmap: {origin: [0, 0, 0], resolution: [1, 1, 1], size: [5, 5, 5]}\n"
       "start: {lat: 51.9, lon: 4.4, agl: 2}\ngoal: [3, 3, 3]\n",
       {"key 'start'", "lat/lon needs a georeferenced map"}},
      {head + "  resolution: [6, 6, 3]\n" + "start: {lat: 51.9, x: 4.4, agl: 2}\ngoal: [3, 3, 3]\n",
       {"key 'start'", "expected {lat, lon}"}},
      {head + "  resolution: [6, 6, 3]\nlimits:\n  ceiling: {agl: 30, amsl: 20}\n" + tail,
       {"key 'limits.ceiling'", "exactly one of agl"}},
      {head +
           "  resolution: [6, 6, 3]\n  bounds: {min_lat_lon: [51.91, 4.45], max_lat_lon: "
           "[51.90, 4.46]}\n" +
           tail,
       {"key 'map.bounds.max_lat_lon'", "greater than"}},
  };
  for (const Case& c : cases) {
    const auto t0 = std::chrono::steady_clock::now();
    const std::string message = refusal(c.yaml);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_LT(s, 30.0) << c.yaml;  // refused before any large allocation
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;  // one line
    for (const std::string& part : c.parts) expect_contains(message, part);
  }
}

TEST(CityScenario, OsmBuildingWithMissingNodesIsRefused) {
  const std::string dir = std::string(CORRIDOR_BINARY_DIR) + "/city_scenario_test_data";
  std::filesystem::create_directories(dir);
  const std::string osm = dir + "/cut.osm";
  std::ofstream(osm) << R"(<?xml version='1.0' encoding='UTF-8'?>
<osm version="0.6">
  <node id="1" lat="48.1350" lon="10.0680"/>
  <node id="2" lat="48.1351" lon="10.0680"/>
  <node id="3" lat="48.1351" lon="10.0682"/>
  <way id="77"><nd ref="1"/><nd ref="2"/><nd ref="3"/><nd ref="4"/><nd ref="1"/>
    <tag k="building" v="yes"/></way>
</osm>
)";
  const std::string yaml = "name: cut\nmap:\n  source: " + osm +
                           "\n  resolution: [2, 2, 3]\n  height: 20\nstart: [1, 1, 9]\ngoal: "
                           "[9, 9, 9]\n";
  const std::string message = refusal(yaml);
  expect_contains(message, "key 'map.source'");
  expect_contains(message, "cut.osm: way 77 (a building) refers to node 4");
  expect_contains(message, "complete_ways");
}

TEST(CityScenario, TruncatedOctreeIsRefused) {
  const std::string dir = std::string(CORRIDOR_BINARY_DIR) + "/city_scenario_test_data";
  std::filesystem::create_directories(dir);
  std::ifstream in(std::string(CORRIDOR_SOURCE_DIR) + "/data/cities/geb079.bt", std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_GT(bytes.size(), 100000u);
  const std::string cut = dir + "/geb079_cut.bt";
  std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  const std::string message =
      refusal("name: cut\nmap:\n  source: " + cut +
              "\n  resolution: [0.5, 0.5, 0.5]\nstart: [1, 1, 1]\ngoal: [3, 3, 1]\n");
  expect_contains(message, "geb079_cut.bt");
  expect_contains(message, "truncated");
  expect_contains(message, "532566");
}

}  // namespace
}  // namespace corridor
