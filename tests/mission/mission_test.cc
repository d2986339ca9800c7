// The mission module against independent values: geodesy from published reference points and
// closed-form formulas, missions read back by strict readers written from the formats'
// specifications (QGC WPL 110 from mavlink.io's file-format page, QGroundControl's plan loader
// rules, RFC 7946), hostile plans refused with nothing written.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "corridor/core/wall.h"
#include "corridor/mission/exports.h"

namespace corridor::mission {
namespace {

using Json = nlohmann::json;

// WGS84: a degree of longitude on the equator is 2 pi a / 360 metres.
constexpr double kMetresPerDegreeEquator = 2.0 * 3.14159265358979323846 * 6378137.0 / 360.0;

Mat6 diagonal_covariance(double position_var) {
  Mat6 m = Mat6::Zero();
  m.diagonal() << position_var, position_var * 4.0, position_var / 4.0, 0.01, 0.01, 0.01;
  return m;
}

// A found plan: start at (0, 0, 12); east at 3.5 m/s on GPS, then north along a wall at 2 m/s on
// optical flow, then landmark waypoint at 3.5 m/s.
Plan test_plan() {
  Plan plan;
  plan.scenario = "unit";
  plan.modes = "TEST4";
  plan.execution_model = ExecutionModelKind::kJoint;
  plan.status = PlanStatus::kFound;
  struct Leg {
    Vec3 p;
    double speed;
    std::optional<NavigationMode> nav;
    std::optional<GuidanceMode> guid;
  };
  const std::vector<Leg> legs = {
      {{0, 0, 12}, 0, std::nullopt, std::nullopt},
      {{35, 0, 12}, 3.5, NavigationMode::kGps, GuidanceMode::kWaypoint},
      {{70, 0, 15}, 3.5, NavigationMode::kGps, GuidanceMode::kWaypoint},
      {{70, 40, 15}, 2.0, NavigationMode::kOpticalFlow, GuidanceMode::kWallFollowing},
      {{70, 80, 15}, 2.0, NavigationMode::kOpticalFlow, GuidanceMode::kWallFollowing},
      {{100, 100, 12}, 3.5, NavigationMode::kLandmark, GuidanceMode::kWaypoint},
  };
  double t = 0.0;
  for (std::size_t i = 0; i < legs.size(); ++i) {
    PlanNode n;
    n.position = legs[i].p;
    if (i > 0) t += (legs[i].p - legs[i - 1].p).norm() / legs[i].speed;
    n.t_s = t;
    n.navigation = legs[i].nav;
    n.guidance = legs[i].guid;
    n.P = diagonal_covariance(0.25 * double(i + 1));
    n.E = diagonal_covariance(1.0 + double(i));
    if (legs[i].guid == GuidanceMode::kWallFollowing)
      n.guidance_reference = to_reference(Wall{Vec3(-1, 0, 0), 9.0, Vec3(71, 0, 15)});
    plan.smoothed.nodes.push_back(n);
    if (i > 0) plan.smoothed.length_m += (legs[i].p - legs[i - 1].p).norm();
  }
  plan.raw = plan.smoothed;
  return plan;
}

GeoFrame delft_origin() { return std::move(GeoFrame::from_origin(52.0, 4.36, 45.0).value()); }

std::vector<std::string> split(const std::string& line, char separator) {
  std::vector<std::string> fields;
  std::string field;
  std::stringstream in(line);
  while (std::getline(in, field, separator)) fields.push_back(field);
  if (!line.empty() && line.back() == separator) fields.emplace_back();
  return fields;
}

double strict_number(const std::string& text) {
  std::size_t used = 0;
  const double v = std::stod(text, &used);
  EXPECT_EQ(used, text.size()) << "not a number: '" << text << "'";
  return v;
}

// --- Geodesy against independent values --------------------------------------------------------

TEST(GeoFrame, EnuAtTheEquatorMatchesTheEllipsoidsRadius) {
  auto frame = GeoFrame::from_origin(0.0, 0.0, 0.0);
  ASSERT_TRUE(frame) << frame.error().message;
  // 100 m east on the equator: 100 / (2 pi a / 360) degrees; the up offset of a tangent plane at
  // 100 m is 100^2 / (2 a) = 0.8 mm, below the tolerance.
  const GeoPoint p = frame->to_geodetic(Vec3(100, 0, 0));
  EXPECT_NEAR(p.lon_deg, 100.0 / kMetresPerDegreeEquator, 1e-9);
  EXPECT_NEAR(p.lat_deg, 0.0, 1e-12);
  EXPECT_NEAR(p.height_m, 100.0 * 100.0 / (2 * 6378137.0), 1e-6);
  const GeoPoint up = frame->to_geodetic(Vec3(0, 0, 30));
  EXPECT_NEAR(up.height_m, 30.0, 1e-9);
}

TEST(GeoFrame, RdNewReferencePointIsAmersfoort) {
  // RD New's false origin (155000, 463000) is the Onze Lieve Vrouwetoren in Amersfoort, at
  // 52.15517 N, 5.38721 E in ETRS89/WGS84 (Kadaster); PROJ's fallback Helmert is good to ~1 m.
  Georeference g;
  g.crs = "EPSG:7415";
  g.origin_crs = Vec3(155000, 463000, 0);
  g.origin_lat_lon_h = Vec3(52.15517, 5.38721, 0);
  g.height_datum = "NAP";
  g.local_frame = LocalFrame::kCrs;
  auto frame = GeoFrame::from_georeference(g);
  ASSERT_TRUE(frame) << frame.error().message;
  const GeoPoint p = frame->to_geodetic(Vec3(0, 0, 7));
  EXPECT_NEAR(p.lat_deg, 52.15517, 2e-5);
  EXPECT_NEAR(p.lon_deg, 5.38721, 3e-5);
  EXPECT_EQ(p.height_m, 7.0);  // NAP stays NAP
  // 1 km north in RD is 1 km of grid north, which is not true north: the longitude changes.
  const GeoPoint north = frame->to_geodetic(Vec3(0, 1000, 0));
  EXPECT_NEAR((north.lat_deg - p.lat_deg) * 111250.0, 1000.0, 5.0);
  const Vec3 back = frame->to_local(north);
  EXPECT_NEAR(back.x(), 0.0, 1e-3);
  EXPECT_NEAR(back.y(), 1000.0, 1e-3);
}

TEST(GeoFrame, GeoreferenceWhoseTwoOriginsDisagreeIsRefused) {
  Georeference g;
  g.crs = "EPSG:28992";
  g.origin_crs = Vec3(155000, 463000, 0);
  g.origin_lat_lon_h = Vec3(52.16, 5.38721, 0);  // 540 m north of the CRS origin
  g.height_datum = "NAP";
  auto frame = GeoFrame::from_georeference(g);
  ASSERT_FALSE(frame);
  EXPECT_NE(frame.error().message.find("m apart"), std::string::npos) << frame.error().message;
}

TEST(GeoFrame, Egm96GeoidHeights) {
  const GeoFrame frame = delft_origin();
  // EGM96 geoid heights (NGA's EGM96 15' grid): 17.16 m at 0 N 0 E; about 43-44 m over the
  // Netherlands (the README's "about 43 m wrong in Delft").
  auto n0 = frame.egm96_undulation_m(0.0, 0.0);
  ASSERT_TRUE(n0) << n0.error().message;
  EXPECT_NEAR(*n0, 17.16, 0.05);
  auto delft = frame.egm96_undulation_m(52.0, 4.36);
  ASSERT_TRUE(delft);
  EXPECT_GT(*delft, 41.0);
  EXPECT_LT(*delft, 46.0);
  const GeoPoint origin = frame.to_geodetic(Vec3::Zero());
  EXPECT_NEAR(*frame.mean_sea_level_height_m(origin), 45.0 - *delft, 1e-9);
}

// --- Mission structure --------------------------------------------------------------------------

TEST(Mission, ItemsFollowThePlan) {
  const Plan plan = test_plan();
  const GeoFrame frame = delft_origin();
  auto mission = build_mission(plan, frame, {});
  ASSERT_TRUE(mission) << mission.error().message;
  std::vector<int> commands;
  for (const auto& item : mission->items) commands.push_back(item.command);
  // takeoff, speed 3.5, source set 1 (gps), wp, wp, speed 2, set 2 (optical flow), wall marker
  // in, wp, wp, wall marker out, speed 3.5, set 3 (landmark), wp, land.
  const std::vector<int> expected = {22, 178, 218, 16,  16,  178, 218, 217,
                                     16, 16,  217, 178, 218, 16,  21};
  EXPECT_EQ(commands, expected);
  const auto& items = mission->items;
  for (std::size_t i = 0; i < items.size(); ++i) EXPECT_EQ(items[i].seq, int(i) + 1);
  EXPECT_EQ(items[1].params[1], 3.5);
  EXPECT_EQ(items[5].params[1], 2.0);
  EXPECT_EQ(items[2].params[0], 90.0);  // aux function EKF source set
  EXPECT_EQ(items[2].params[1], 0.0);   // low: source set 1
  EXPECT_EQ(items[6].params[1], 1.0);   // middle: source set 2
  EXPECT_EQ(items[12].params[1], 2.0);  // high: source set 3
  // Acceptance radius: 2 sigma of E's largest position axis; node 1's E has variances 2, 8, 0.5.
  EXPECT_NEAR(items[3].params[1], 2.0 * std::sqrt(8.0), 0.006);
  // Relative altitudes above home (z = 0): the start at 12 m.
  EXPECT_NEAR(items[0].params[6], 12.0, 1e-6);
  EXPECT_EQ(items[0].frame, mav::kFrameGlobalRelativeAlt);
  // Wall following: waypoints 9 and 10, marked by the 217 items around them.
  const auto wall =
      std::find_if(mission->segments.begin(), mission->segments.end(),
                   [](const MissionSegment& s) { return s.kind == "wall_following"; });
  ASSERT_NE(wall, mission->segments.end());
  EXPECT_EQ(wall->name, "wall_following_1");
  EXPECT_EQ(wall->first_seq, 9);
  EXPECT_EQ(wall->last_seq, 10);
  EXPECT_EQ(wall->first_node, 2);
  EXPECT_EQ(wall->last_node, 4);
  EXPECT_EQ(wall->wall_distance_m, 9.0);
  EXPECT_EQ(items[7].params[3], 270.0);  // the wall normal points west
  EXPECT_NEAR(mission->cruise_speed_mps, plan.smoothed.length_m / plan.smoothed.nodes.back().t_s,
              0.006);
}

TEST(Mission, Px4CarriesNoArduPilotItemsAndRtlEnds) {
  MissionOptions options;
  options.firmware = Firmware::kPx4;
  options.end = MissionEnd::kReturnToLaunch;
  options.altitude = AltitudeReference::kMeanSeaLevel;
  const GeoFrame frame = delft_origin();
  auto mission = build_mission(test_plan(), frame, options);
  ASSERT_TRUE(mission) << mission.error().message;
  for (const auto& item : mission->items) {
    EXPECT_NE(item.command, mav::kCmdDoAuxFunction);
    EXPECT_NE(item.command, mav::kCmdDoSendScriptMessage);
  }
  EXPECT_EQ(mission->items.back().command, mav::kCmdNavReturnToLaunch);
  EXPECT_EQ(mission->items.front().frame, mav::kFrameGlobal);
  // Mean sea level: the origin is 45 m above the ellipsoid, the start 12 m above it.
  const double n = *frame.egm96_undulation_m(52.0, 4.36);
  EXPECT_NEAR(mission->items.front().params[6], 45.0 + 12.0 - n, 0.01);
  // The segments still name the wall-following stretch by its waypoints.
  const auto wall =
      std::find_if(mission->segments.begin(), mission->segments.end(),
                   [](const MissionSegment& s) { return s.kind == "wall_following"; });
  ASSERT_NE(wall, mission->segments.end());
  EXPECT_EQ(mission->items[std::size_t(wall->first_seq - 1)].command, mav::kCmdNavWaypoint);
}

TEST(Mission, ScriptMarkersCanBeLeftOutAndInsKeepsTheSet) {
  MissionOptions options;
  options.script_markers = false;
  options.source_sets.source_set[std::size_t(NavigationMode::kOpticalFlow)] = std::nullopt;
  const GeoFrame frame = delft_origin();
  auto mission = build_mission(test_plan(), frame, options);
  ASSERT_TRUE(mission) << mission.error().message;
  int aux = 0;
  for (const auto& item : mission->items) {
    EXPECT_NE(item.command, mav::kCmdDoSendScriptMessage);
    aux += item.command == mav::kCmdDoAuxFunction;
  }
  EXPECT_EQ(aux, 2);  // gps (set 1) and landmark (set 3); optical flow keeps set 1
  const auto flow = std::find_if(mission->segments.begin(), mission->segments.end(),
                                 [](const MissionSegment& s) { return s.mode == "optical_flow"; });
  ASSERT_NE(flow, mission->segments.end());
  EXPECT_EQ(flow->source_set, 1);
  EXPECT_EQ(flow->name, "navigation_2_optical_flow");
}

TEST(Mission, SourceSetTableParsing) {
  auto table = parse_source_set_table("gps=2,ins=1,landmark=keep");
  ASSERT_TRUE(table) << table.error().message;
  EXPECT_EQ(table->of(NavigationMode::kGps), 2);
  EXPECT_EQ(table->of(NavigationMode::kIns), 1);
  EXPECT_EQ(table->of(NavigationMode::kLandmark), std::nullopt);
  EXPECT_EQ(table->of(NavigationMode::kOpticalFlow), 2);  // the default
  EXPECT_FALSE(parse_source_set_table("gps=4"));
  EXPECT_FALSE(parse_source_set_table("lidar=1"));
  EXPECT_FALSE(parse_source_set_table("gps"));
}

TEST(GeoFrame, UnrelatedHeightDatumKeepsRelativeAltitudesOnly) {
  Georeference g;
  g.crs = "EPSG:4326";
  g.origin_lat_lon_h = Vec3(48.135, 10.068, 0);
  g.height_datum = "ground";  // an OSM city without map.ground_amsl
  g.local_frame = LocalFrame::kEnu;
  auto frame = GeoFrame::from_georeference(g);
  ASSERT_TRUE(frame) << frame.error().message;
  const Plan plan = test_plan();
  ExportInput input{&plan, &*frame, {}};
  auto mission = export_plan(input, ExportFormat::kQgcPlan);
  ASSERT_TRUE(mission) << mission.error().message;
  const Json j = Json::parse(*mission);
  EXPECT_EQ(j["mission"]["plannedHomePosition"][2], 0.0);
  EXPECT_TRUE(j["corridor"]["home_msl_datum"].is_null());
  EXPECT_NEAR(j["mission"]["items"][0]["params"][6].get<double>(), 12.0, 1e-6);
  for (ExportFormat f : {ExportFormat::kGeoJson, ExportFormat::kKml}) {
    auto text = export_plan(input, f);
    ASSERT_FALSE(text) << to_string(f);
    EXPECT_NE(text.error().message.find("'ground'"), std::string::npos) << text.error().message;
  }
  input.options.altitude = AltitudeReference::kMeanSeaLevel;
  EXPECT_FALSE(export_plan(input, ExportFormat::kWpl));
}

// --- Exports read back by strict readers --------------------------------------------------------

std::string export_text(const Plan& plan, const GeoFrame& frame, ExportFormat format,
                        MissionOptions options = {}) {
  ExportInput input{&plan, &frame, options};
  auto text = export_plan(input, format);
  EXPECT_TRUE(text) << text.error().message;
  return text ? *text : std::string();
}

TEST(Exports, WplHasTwelveTabSeparatedFieldsAndRoundTrips) {
  const Plan plan = test_plan();
  const GeoFrame frame = delft_origin();
  const std::string text = export_text(plan, frame, ExportFormat::kWpl);
  std::stringstream in(text);
  std::string line;
  ASSERT_TRUE(std::getline(in, line));
  EXPECT_EQ(line, "QGC WPL 110");
  int index = 0;
  std::vector<std::array<double, 3>> waypoints;
  while (std::getline(in, line)) {
    const auto f = split(line, '\t');
    ASSERT_EQ(f.size(), 12u) << "line " << index << ": " << line;
    EXPECT_EQ(strict_number(f[0]), index);
    EXPECT_EQ(f[1], index == 0 ? "1" : "0");  // current: only home
    const int frame_id = int(strict_number(f[2]));
    EXPECT_TRUE(frame_id == 0 || frame_id == 2 || frame_id == 3) << line;
    EXPECT_TRUE(f[11] == "0" || f[11] == "1");
    for (int k = 4; k <= 10; ++k) EXPECT_TRUE(std::isfinite(strict_number(f[std::size_t(k)])));
    if (index == 0) {
      EXPECT_EQ(frame_id, 0);  // home is absolute
    }
    if (index > 0 && strict_number(f[3]) == 16) {
      waypoints.push_back({strict_number(f[8]), strict_number(f[9]), strict_number(f[10])});
    }
    ++index;
  }
  ASSERT_EQ(waypoints.size(), plan.smoothed.nodes.size() - 1);
  for (std::size_t i = 0; i < waypoints.size(); ++i) {
    const Vec3& p = plan.smoothed.nodes[i + 1].position;
    const Vec3 back = frame.to_local({waypoints[i][0], waypoints[i][1], 0.0});
    EXPECT_NEAR(back.x(), p.x(), 0.01);
    EXPECT_NEAR(back.y(), p.y(), 0.01);
    const GeoPoint g = frame.to_geodetic(p);
    EXPECT_NEAR(waypoints[i][0], g.lat_deg, 1e-7);
    EXPECT_NEAR(waypoints[i][1], g.lon_deg, 1e-7);
    EXPECT_NEAR(waypoints[i][2], g.height_m - frame.to_geodetic(Vec3(0, 0, 0)).height_m, 0.01);
  }
}

TEST(Exports, QgcPlanFollowsTheLoaderRules) {
  const Plan plan = test_plan();
  const GeoFrame frame = delft_origin();
  const Json j = Json::parse(export_text(plan, frame, ExportFormat::kQgcPlan));
  // PlanMasterController: fileType Plan, version 1, groundStation; mission, geoFence, rallyPoints.
  EXPECT_EQ(j.at("fileType"), "Plan");
  EXPECT_EQ(j.at("version"), 1);
  EXPECT_TRUE(j.at("groundStation").is_string());
  // GeoFenceController: version 2 with circles and polygons; RallyPointController: version 2.
  EXPECT_EQ(j.at("geoFence").at("version"), 2);
  EXPECT_TRUE(j.at("geoFence").at("circles").is_array());
  EXPECT_TRUE(j.at("geoFence").at("polygons").is_array());
  EXPECT_EQ(j.at("rallyPoints").at("version"), 2);
  EXPECT_TRUE(j.at("rallyPoints").at("points").is_array());
  // MissionController v2: plannedHomePosition [lat, lon, alt], items, firmwareType required.
  const Json& m = j.at("mission");
  EXPECT_EQ(m.at("version"), 2);
  EXPECT_EQ(m.at("firmwareType"), 3);
  EXPECT_EQ(m.at("vehicleType"), 2);
  ASSERT_EQ(m.at("plannedHomePosition").size(), 3u);
  EXPECT_GT(m.at("cruiseSpeed").get<double>(), 0.0);
  EXPECT_GT(m.at("hoverSpeed").get<double>(), 0.0);
  std::set<int> jump_ids;
  int waypoint = 0;
  for (const Json& item : m.at("items")) {
    EXPECT_EQ(item.at("type"), "SimpleItem");
    EXPECT_TRUE(item.at("autoContinue").is_boolean());
    EXPECT_TRUE(item.at("frame").is_number_integer());
    EXPECT_TRUE(item.at("command").is_number_integer());
    EXPECT_TRUE(jump_ids.insert(item.at("doJumpId").get<int>()).second);
    const Json& params = item.at("params");
    ASSERT_EQ(params.size(), 7u);
    for (int k = 0; k < 4; ++k)
      EXPECT_TRUE(params[std::size_t(k)].is_number() || params[std::size_t(k)].is_null());
    for (int k = 4; k < 7; ++k) EXPECT_TRUE(params[std::size_t(k)].is_number());
    if (item.at("command") == 16) {
      const PlanNode& node = plan.smoothed.nodes[std::size_t(++waypoint)];
      const GeoPoint g = frame.to_geodetic(node.position);
      EXPECT_NEAR(params[4].get<double>(), g.lat_deg, 1e-7);
      EXPECT_NEAR(params[5].get<double>(), g.lon_deg, 1e-7);
      EXPECT_NEAR(params[6].get<double>(), node.position.z(), 0.01 + 1e-3);  // home at z = 0
    }
  }
  EXPECT_EQ(waypoint, int(plan.smoothed.nodes.size()) - 1);
  EXPECT_EQ(j.at("corridor").at("segments").size(), 4u);  // 3 navigation stretches, 1 wall
}

TEST(Exports, GeoJsonFollowsRfc7946) {
  const Plan plan = test_plan();
  const GeoFrame frame = delft_origin();
  const Json j = Json::parse(export_text(plan, frame, ExportFormat::kGeoJson));
  EXPECT_EQ(j.at("type"), "FeatureCollection");
  int lines = 0, polygons = 0, points = 0;
  for (const Json& f : j.at("features")) {
    EXPECT_EQ(f.at("type"), "Feature");
    const Json& g = f.at("geometry");
    const std::string type = g.at("type");
    if (type == "LineString") {
      ++lines;
      EXPECT_GE(g.at("coordinates").size(), 2u);
      EXPECT_EQ(f.at("properties").at("height_reference"), "WGS84 ellipsoid");
    } else if (type == "Polygon") {
      ++polygons;
      const Json& ring = g.at("coordinates").at(0);
      ASSERT_GE(ring.size(), 4u);
      EXPECT_EQ(ring.front(), ring.back());
      double area = 0.0;  // exterior rings counter-clockwise (RFC 7946 section 3.1.6)
      for (std::size_t k = 0; k + 1 < ring.size(); ++k) {
        area += ring[k][0].get<double>() * ring[k + 1][1].get<double>() -
                ring[k + 1][0].get<double>() * ring[k][1].get<double>();
      }
      EXPECT_GT(area, 0.0);
    } else if (type == "Point") {
      ++points;
      const Json& c = g.at("coordinates");
      const bool start = f.at("properties").at("kind") == "start";
      const PlanNode& node = start ? plan.smoothed.nodes.front() : plan.smoothed.nodes.back();
      const GeoPoint p = frame.to_geodetic(node.position);
      EXPECT_NEAR(c[0].get<double>(), p.lon_deg, 1e-7);  // [lon, lat, h]
      EXPECT_NEAR(c[1].get<double>(), p.lat_deg, 1e-7);
      EXPECT_NEAR(c[2].get<double>(), p.height_m, 0.01);  // the --origin frame is ellipsoidal
    }
  }
  EXPECT_EQ(lines, 3);  // gps/waypoint, optical_flow/wall_following, landmark/waypoint
  EXPECT_EQ(polygons, 5);
  EXPECT_EQ(points, 2);
}

TEST(Exports, CsvAndKmlHoldEveryNode) {
  const Plan plan = test_plan();
  const GeoFrame frame = delft_origin();
  const std::string csv = export_text(plan, frame, ExportFormat::kCsv);
  std::stringstream in(csv);
  std::string line;
  std::getline(in, line);
  const std::size_t columns = split(line, ',').size();
  EXPECT_EQ(columns, 17u);
  std::size_t rows = 0;
  while (std::getline(in, line)) {
    EXPECT_EQ(split(line, ',').size(), columns) << line;
    ++rows;
  }
  EXPECT_EQ(rows, plan.smoothed.nodes.size());
  const std::string kml = export_text(plan, frame, ExportFormat::kKml);
  std::size_t absolute = 0;
  for (auto at = kml.find("<altitudeMode>absolute</altitudeMode>"); at != std::string::npos;
       at = kml.find("<altitudeMode>absolute</altitudeMode>", at + 1)) {
    ++absolute;
  }
  EXPECT_EQ(absolute, 3u + 2u);  // three stretches, start and goal
}

TEST(Exports, SameInputSameBytes) {
  const Plan plan = test_plan();
  const GeoFrame frame = delft_origin();
  for (ExportFormat f : {ExportFormat::kQgcPlan, ExportFormat::kWpl, ExportFormat::kGeoJson,
                         ExportFormat::kKml, ExportFormat::kCsv}) {
    EXPECT_EQ(export_text(plan, frame, f), export_text(plan, frame, f)) << to_string(f);
  }
}

// --- Hostile plans ------------------------------------------------------------------------------

TEST(Exports, HostilePlansAreRefusedWithOneMessage) {
  const GeoFrame frame = delft_origin();
  struct Case {
    const char* name;
    Plan plan;
    const char* expected;
  };
  std::vector<Case> cases;
  Plan nan = test_plan();
  nan.smoothed.nodes[2].position.x() = std::numeric_limits<double>::quiet_NaN();
  cases.push_back({"nan", nan, "smoothed.nodes[2]: expected finite"});
  Plan empty = test_plan();
  empty.smoothed.nodes.clear();
  cases.push_back({"empty", empty, "the path is empty"});
  Plan one = test_plan();
  one.smoothed.nodes.resize(1);
  cases.push_back({"one node", one, "one node"});
  Plan not_found = test_plan();
  not_found.status = PlanStatus::kNoPath;
  cases.push_back({"no path", not_found, "not 'found'"});
  Plan backwards = test_plan();
  backwards.smoothed.nodes[3].t_s = 0.0;
  cases.push_back({"time backwards", backwards, "smoothed.nodes[3].t_s"});
  Plan repeated = test_plan();
  repeated.smoothed.nodes[2].position = repeated.smoothed.nodes[1].position;
  cases.push_back({"repeated node", repeated, "smoothed.nodes[2].position"});
  Plan far = test_plan();
  far.smoothed.nodes[1].lat_lon = Vec2(52.1, 4.36);  // 11 km from its position
  cases.push_back({"lat_lon elsewhere", far, "smoothed.nodes[1].lat_lon"});
  for (const Case& c : cases) {
    for (ExportFormat f : {ExportFormat::kQgcPlan, ExportFormat::kWpl, ExportFormat::kGeoJson,
                           ExportFormat::kKml, ExportFormat::kCsv}) {
      ExportInput input{&c.plan, &frame, {}};
      auto text = export_plan(input, f);
      ASSERT_FALSE(text) << c.name << " " << to_string(f);
      EXPECT_NE(text.error().message.find(c.expected), std::string::npos)
          << c.name << ": " << text.error().message;
      EXPECT_EQ(text.error().message.find('\n'), std::string::npos);
    }
  }
}

TEST(AtomicWrite, ReplacesWholeOrLeavesUntouched) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(CORRIDOR_BINARY_DIR) / "tests" / "mission" / "atomic";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string file = (dir / "out.plan").string();
  ASSERT_TRUE(write_file_atomically(file, "first\n"));
  ASSERT_TRUE(write_file_atomically(file, "second\n"));
  std::ifstream in(file);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text, "second\n");
  // A folder that does not exist: an I/O error, nothing written anywhere.
  auto missing = write_file_atomically((dir / "no" / "such" / "x.plan").string(), "x");
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.error().code, ErrorCode::kIo);
  // A folder as the target: refused, the folder untouched, no temporary left behind.
  fs::create_directories(dir / "folder.plan");
  EXPECT_FALSE(write_file_atomically((dir / "folder.plan").string(), "x"));
  std::size_t entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++entries;
  EXPECT_EQ(entries, 2u);  // out.plan and folder.plan
}

}  // namespace
}  // namespace corridor::mission
