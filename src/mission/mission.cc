#include "corridor/mission/mission.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "corridor/core/wall.h"

namespace corridor::mission {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kPi = 3.14159265358979323846;
// A node's own lat_lon and the frame's conversion of its position may differ by this much.
constexpr double kLatLonAgreementM = 1.0;
constexpr double kMetresPerDegreeLat = 111320.0;
// Planned ground speeds closer than this are one speed (no DO_CHANGE_SPEED between them).
constexpr double kSpeedResolutionMps = 0.01;
// Consecutive nodes closer than this are one point (a zero-speed edge).
constexpr double kMinEdgeLengthM = 1e-3;

std::string node_name(std::size_t i) { return "smoothed.nodes[" + std::to_string(i) + "]"; }

std::string format_metres(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", v);
  return text;
}

double round_to(double v, double step) { return std::round(v / step) * step; }

double edge_speed(const PlanNode& from, const PlanNode& to) {
  return (to.position - from.position).norm() / (to.t_s - from.t_s);
}

// Switch position of DO_AUX_FUNCTION for source set 1..3: low, middle, high.
double switch_position(int source_set) { return double(source_set - 1); }

}  // namespace

int mav_autopilot(Firmware firmware) { return firmware == Firmware::kArduPilot ? 3 : 12; }

Result<SourceSetTable> parse_source_set_table(const std::string& text) {
  SourceSetTable table;
  std::stringstream in(text);
  std::string entry;
  const auto bad = [&](const std::string& why) {
    return make_error(ErrorCode::kInvalidInput,
                      "--ekf-source-sets: " + why +
                          " (expected MODE=SET entries separated by commas, MODE one of ins, gps, "
                          "optical_flow, landmark and SET 1, 2, 3 or keep)");
  };
  while (std::getline(in, entry, ',')) {
    const auto eq = entry.find('=');
    if (eq == std::string::npos) return bad("'" + entry + "' has no '='");
    const auto mode = parse_navigation_mode(entry.substr(0, eq));
    if (!mode) return bad("unknown navigation mode '" + entry.substr(0, eq) + "'");
    const std::string value = entry.substr(eq + 1);
    if (value == "keep") {
      table.source_set[std::size_t(*mode)] = std::nullopt;
    } else if (value == "1" || value == "2" || value == "3") {
      table.source_set[std::size_t(*mode)] = value[0] - '0';
    } else {
      return bad("source set '" + value + "' for " + entry.substr(0, eq));
    }
  }
  return table;
}

Vec3 two_sigma_semi_axes(const Mat3& covariance) {
  const Eigen::SelfAdjointEigenSolver<Mat3> solver(covariance, Eigen::EigenvaluesOnly);
  Vec3 axes;
  for (int i = 0; i < 3; ++i) axes[i] = 2.0 * std::sqrt(std::max(0.0, solver.eigenvalues()[2 - i]));
  return axes;
}

Result<std::vector<PlacedNode>> place_path(const Plan& plan, const GeoFrame& frame,
                                           double home_z_m) {
  if (plan.status != PlanStatus::kFound) {
    return make_error(ErrorCode::kInvalidInput,
                      "status: the plan is '" + std::string(to_string(plan.status)) +
                          "', not 'found': there is no path to fly" +
                          (plan.message.empty() ? "" : " (" + plan.message + ")"));
  }
  const auto& nodes = plan.smoothed.nodes;
  if (nodes.empty()) {
    return make_error(ErrorCode::kInvalidInput, "smoothed.nodes: the path is empty");
  }
  if (nodes.size() == 1) {
    return make_error(ErrorCode::kInvalidInput,
                      "smoothed.nodes: the path has one node (the start only); a mission needs the "
                      "start and at least one more node");
  }
  if (!std::isfinite(home_z_m)) {
    return make_error(ErrorCode::kInvalidInput, "--home-z: expected a finite height");
  }
  std::vector<PlacedNode> placed;
  placed.reserve(nodes.size());
  const GeoPoint home =
      frame.to_geodetic(Vec3(nodes.front().position.x(), nodes.front().position.y(), home_z_m));
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const PlanNode& node = nodes[i];
    if (!node.position.allFinite() || !std::isfinite(node.t_s) || !node.E.allFinite() ||
        !node.P.allFinite()) {
      return make_error(ErrorCode::kInvalidInput,
                        node_name(i) + ": expected finite position, t_s, P and E");
    }
    if (i > 0 && !(node.t_s > nodes[i - 1].t_s)) {
      return make_error(ErrorCode::kInvalidInput,
                        node_name(i) + ".t_s: expected a time after the previous node's");
    }
    if (i > 0 && !((node.position - nodes[i - 1].position).norm() > kMinEdgeLengthM)) {
      return make_error(ErrorCode::kInvalidInput,
                        node_name(i) + ".position: expected a node apart from the previous one");
    }
    if (i > 0 && !node.navigation) {
      return make_error(ErrorCode::kInvalidInput,
                        node_name(i) + ".navigation: expected the mode of the edge into the node");
    }
    PlacedNode p;
    p.point = frame.to_geodetic(node.position);
    if (!std::isfinite(p.point.lat_deg) || !std::isfinite(p.point.lon_deg)) {
      return make_error(ErrorCode::kInvalidInput, node_name(i) +
                                                      ".position: outside the area where " +
                                                      frame.description() + " converts to WGS84");
    }
    if (node.lat_lon) {
      const double north = (node.lat_lon->x() - p.point.lat_deg) * kMetresPerDegreeLat;
      const double east = (node.lat_lon->y() - p.point.lon_deg) * kMetresPerDegreeLat *
                          std::cos(p.point.lat_deg * kPi / 180.0);
      if (std::hypot(north, east) > kLatLonAgreementM) {
        std::ostringstream message;
        message.precision(10);
        message << node_name(i) << ".lat_lon: [" << node.lat_lon->x() << ", " << node.lat_lon->y()
                << "] is " << std::hypot(north, east)
                << " m from where the georeference puts its position ([" << p.point.lat_deg << ", "
                << p.point.lon_deg << "]); expected within 1 m";
        return make_error(ErrorCode::kInvalidInput, message.str());
      }
    }
    if (auto h = frame.ellipsoidal_height_m(p.point)) p.ellipsoid_m = *h;
    if (auto h = frame.mean_sea_level_height_m(p.point)) p.msl_m = *h;
    p.above_home_m = p.point.height_m - home.height_m;
    placed.push_back(p);
  }
  return placed;
}

Result<Mission> build_mission(const Plan& plan, const GeoFrame& frame,
                              const MissionOptions& options) {
  auto placed = place_path(plan, frame, options.home_z_m);
  if (!placed) return placed.error();
  const auto& nodes = plan.smoothed.nodes;
  Mission mission;
  mission.nodes = std::move(*placed);
  mission.home = frame.to_geodetic(
      Vec3(nodes.front().position.x(), nodes.front().position.y(), options.home_z_m));
  if (auto h = frame.mean_sea_level_height_m(mission.home)) mission.home_msl_m = *h;

  const bool amsl = options.altitude == AltitudeReference::kMeanSeaLevel;
  const bool msl_known =
      mission.home_msl_m && std::all_of(mission.nodes.begin(), mission.nodes.end(),
                                        [](const PlacedNode& n) { return n.msl_m.has_value(); });
  if (amsl && !msl_known) {
    return make_error(
        ErrorCode::kInvalidInput,
        "--altitude amsl: " + frame.mean_sea_level_height_m(mission.home).error().message);
  }
  const int position_frame = amsl ? mav::kFrameGlobal : mav::kFrameGlobalRelativeAlt;
  mission.altitude_datum =
      amsl ? std::string("above mean sea level (") + frame.mean_sea_level_datum() + ")"
           : "above home (the take-off point under the start, at local z " +
                 format_metres(options.home_z_m) + " m)";
  const auto altitude = [&](const PlacedNode& n) { return amsl ? *n.msl_m : n.above_home_m; };
  double length_m = 0.0;
  for (std::size_t i = 1; i < nodes.size(); ++i) {
    length_m += (nodes[i].position - nodes[i - 1].position).norm();
  }
  mission.cruise_speed_mps =
      round_to(length_m / (nodes.back().t_s - nodes.front().t_s), kSpeedResolutionMps);

  const bool ardupilot = options.firmware == Firmware::kArduPilot;
  auto& items = mission.items;
  const auto add = [&](int command, int frame_id, std::array<double, 7> params) {
    MissionItem item;
    item.seq = int(items.size()) + 1;
    item.command = command;
    item.frame = frame_id;
    item.params = params;
    items.push_back(item);
    return item.seq;
  };
  const auto& start = mission.nodes.front();
  add(mav::kCmdNavTakeoff, position_frame,
      {0, 0, 0, kNaN, start.point.lat_deg, start.point.lon_deg, altitude(start)});

  double speed = -1.0;
  std::optional<NavigationMode> navigation;
  std::optional<int> source_set;
  std::size_t stretch = 0;          // the open navigation stretch (index into segments)
  std::optional<std::size_t> wall;  // the open wall-following stretch
  int wall_count = 0;
  int navigation_count = 0;
  const auto close = [&](MissionSegment& s, int seq, std::size_t i) {
    if (s.first_seq == 0) s.first_seq = seq;
    s.last_seq = seq;
    s.last_node = int(i);
    s.end_time_s = nodes[i].t_s;
  };
  for (std::size_t i = 1; i < nodes.size(); ++i) {
    const PlanNode& node = nodes[i];
    const double v = round_to(edge_speed(nodes[i - 1], node), kSpeedResolutionMps);
    if (std::abs(v - speed) >= kSpeedResolutionMps / 2) {
      add(mav::kCmdDoChangeSpeed, mav::kFrameMission, {1, v, -1, 0, 0, 0, 0});
      speed = v;
    }
    if (node.navigation != navigation) {
      navigation = node.navigation;
      const std::optional<int> wanted = options.source_sets.of(*navigation);
      if (ardupilot && wanted && wanted != source_set) {
        add(mav::kCmdDoAuxFunction, mav::kFrameMission,
            {double(mav::kAuxFunctionEkfSourceSet), switch_position(*wanted), 0, 0, 0, 0, 0});
        source_set = wanted;
      }
      MissionSegment s;
      s.kind = "navigation";
      s.mode = std::string(to_string(*navigation));
      s.name = "navigation_" + std::to_string(++navigation_count) + "_" + s.mode;
      s.first_node = int(i - 1);
      s.start_time_s = nodes[i - 1].t_s;
      s.source_set = ardupilot ? source_set : std::nullopt;
      mission.segments.push_back(s);
      stretch = mission.segments.size() - 1;
    }
    if (node.guidance == GuidanceMode::kWallFollowing && !wall) {
      MissionSegment s;
      s.kind = "wall_following";
      s.mode = "wall_following";
      s.name = "wall_following_" + std::to_string(++wall_count);
      s.first_node = int(i - 1);
      s.start_time_s = nodes[i - 1].t_s;
      if (const std::optional<Wall> followed = followed_wall(node.guidance_reference)) {
        s.wall_normal = followed->normal;
        s.wall_distance_m = followed->distance;
      }
      if (ardupilot && options.script_markers) {
        // Lua: mission_receive() gives (time, id, p1, p2, p3): the stretch's number, 1 = enter,
        // the wall distance and the wall normal's heading (degrees from north, clockwise).
        const double heading = std::fmod(
            std::atan2(s.wall_normal.x(), s.wall_normal.y()) * 180.0 / kPi + 360.0, 360.0);
        add(mav::kCmdDoSendScriptMessage, mav::kFrameMission,
            {double(wall_count), 1, s.wall_distance_m, round_to(heading, 0.1), 0, 0, 0});
      }
      mission.segments.push_back(s);
      wall = mission.segments.size() - 1;
    }

    const PlacedNode& p = mission.nodes[i];
    const Mat3 E_pos = node.E.topLeftCorner<3, 3>();
    const double acceptance =
        std::max(options.min_acceptance_radius_m, round_to(two_sigma_semi_axes(E_pos)[0], 0.01));
    const int seq = add(mav::kCmdNavWaypoint, position_frame,
                        {0, acceptance, 0, kNaN, p.point.lat_deg, p.point.lon_deg, altitude(p)});
    close(mission.segments[stretch], seq, i);
    if (wall) {
      close(mission.segments[*wall], seq, i);
      if (i + 1 == nodes.size() || nodes[i + 1].guidance != GuidanceMode::kWallFollowing) {
        if (ardupilot && options.script_markers) {
          add(mav::kCmdDoSendScriptMessage, mav::kFrameMission,
              {double(wall_count), 0, 0, 0, 0, 0, 0});
        }
        wall.reset();
      }
    }
  }
  const auto& goal = mission.nodes.back();
  if (options.end == MissionEnd::kLand) {
    add(mav::kCmdNavLand, position_frame,
        {0, 0, 0, kNaN, goal.point.lat_deg, goal.point.lon_deg, amsl ? *mission.home_msl_m : 0.0});
  } else {
    add(mav::kCmdNavReturnToLaunch, mav::kFrameMission, {0, 0, 0, 0, 0, 0, 0});
  }
  return mission;
}

}  // namespace corridor::mission
