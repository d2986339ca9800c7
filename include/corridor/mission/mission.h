// A plan as an autopilot mission (MAVLink mission items; docs/missions.md).
//
// The smoothed path becomes: take-off (MAV_CMD_NAV_TAKEOFF, 22) above home to the start, one
// MAV_CMD_NAV_WAYPOINT (16) per later node with an acceptance radius of the 2-sigma flown-path
// error there, MAV_CMD_DO_CHANGE_SPEED (178) wherever the planned ground speed changes, and
// MAV_CMD_NAV_LAND (21) at the goal or MAV_CMD_NAV_RETURN_TO_LAUNCH (20).
//
// Navigation modes reach the vehicle in the mission itself on ArduPilot: MAV_CMD_SET_EKF_SOURCE_SET
// (42007) is a command (COMMAND_LONG/INT) that AP_Mission refuses as a mission item, so the mission
// carries MAV_CMD_DO_AUX_FUNCTION (218) with aux function 90 "EKF Source Set" and switch position
// 0/1/2 = EK3_SRC1/2/3, which AP_Mission runs as a do-command. PX4 has no mission item that
// changes EKF2's aiding (EKF2_GPS_CTRL, EKF2_OF_CTRL, EKF2_EV_CTRL are parameters; EKF2 fuses
// every enabled source it has), so a PX4 mission carries no source items. Either way every
// stretch of wall following, and every navigation-mode stretch, is a named `MissionSegment` with
// the sequence numbers of its waypoints, so that a companion computer watching MISSION_CURRENT
// can act on it; on ArduPilot the mission also marks wall following with
// MAV_CMD_DO_SEND_SCRIPT_MESSAGE (217) items an on-board Lua script receives.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "corridor/core/modes.h"
#include "corridor/core/result.h"
#include "corridor/mission/geo_frame.h"
#include "corridor/search/plan.h"

namespace corridor::mission {

enum class Firmware { kArduPilot, kPx4 };
enum class AltitudeReference { kRelativeToHome, kMeanSeaLevel };
enum class MissionEnd { kLand, kReturnToLaunch };

// MAV_AUTOPILOT of QGroundControl's `firmwareType`: ArduPilot 3, PX4 12.
int mav_autopilot(Firmware firmware);

// MAVLink numbers used by the mission (common.xml, ardupilotmega.xml).
namespace mav {
inline constexpr int kFrameGlobal = 0;             // MAV_FRAME_GLOBAL: altitude above MSL
inline constexpr int kFrameMission = 2;            // MAV_FRAME_MISSION: no position
inline constexpr int kFrameGlobalRelativeAlt = 3;  // altitude above home
inline constexpr int kCmdNavWaypoint = 16;
inline constexpr int kCmdNavReturnToLaunch = 20;
inline constexpr int kCmdNavLand = 21;
inline constexpr int kCmdNavTakeoff = 22;
inline constexpr int kCmdDoChangeSpeed = 178;
inline constexpr int kCmdDoSendScriptMessage = 217;  // ArduPilot
inline constexpr int kCmdDoAuxFunction = 218;        // ArduPilot
inline constexpr int kCmdSetEkfSourceSet = 42007;    // ArduPilot command, not a mission item
inline constexpr int kAuxFunctionEkfSourceSet = 90;  // RCx_OPTION 90
inline constexpr int kVehicleQuadrotor = 2;          // MAV_TYPE_QUADROTOR
}  // namespace mav

// Which EKF3 source set (1..3, EK3_SRCn_*) each navigation mode flies on; none: leave the set the
// vehicle is on. Defaults: gps 1, optical_flow 2, landmark 3, ins none (docs/missions.md).
struct SourceSetTable {
  // Indexed by NavigationMode: ins, gps, optical_flow, landmark.
  std::array<std::optional<int>, kNavigationModeCount> source_set{std::nullopt, 1, 2, 3};
  std::optional<int> of(NavigationMode mode) const { return source_set[std::size_t(mode)]; }
};
// "gps=1,optical_flow=2,landmark=3,ins=keep": any subset, over the defaults.
Result<SourceSetTable> parse_source_set_table(const std::string& text);

struct MissionOptions {
  Firmware firmware = Firmware::kArduPilot;
  AltitudeReference altitude = AltitudeReference::kRelativeToHome;
  MissionEnd end = MissionEnd::kLand;
  SourceSetTable source_sets;
  // Height of the take-off ground in the plan's local frame (home is under the start at this z).
  double home_z_m = 0.0;
  // ArduPilot: mark wall-following stretches with DO_SEND_SCRIPT_MESSAGE items (a board built
  // without Lua scripting refuses them at upload).
  bool script_markers = true;
  // Floor of the acceptance radius: autopilots treat 0 as "their default".
  double min_acceptance_radius_m = 0.5;
};

// One MAVLink mission item; NaN params are "unset" (null in a .plan file).
struct MissionItem {
  int seq = 0;  // 1.. (0 is home)
  int command = 0;
  int frame = mav::kFrameMission;
  std::array<double, 7> params{};
  bool auto_continue = true;
};

// A stretch of the plan a companion computer acts on: its waypoints are the items first_seq ..
// last_seq (the vehicle flies the stretch while MISSION_CURRENT is in that range).
struct MissionSegment {
  std::string name;  // "wall_following_1", "navigation_2_optical_flow"
  std::string kind;  // "wall_following" or "navigation"
  std::string mode;  // the guidance or navigation mode
  int first_seq = 0;
  int last_seq = 0;
  int first_node = 0;  // smoothed-path node indices of the stretch's ends
  int last_node = 0;
  double start_time_s = 0.0;
  double end_time_s = 0.0;
  std::optional<int> source_set;  // navigation stretches on ArduPilot
  // Wall following: the followed face at the stretch's first edge.
  Vec3 wall_normal = Vec3::Zero();
  double wall_distance_m = 0.0;
};

// A node of the smoothed path on the Earth.
struct PlacedNode {
  GeoPoint point;                     // height in the frame's datum
  std::optional<double> ellipsoid_m;  // WGS84 ellipsoidal height, when the geoid is available
  std::optional<double> msl_m;        // mean sea level height (EGM96 or NAP)
  double above_home_m = 0.0;
};

struct Mission {
  GeoPoint home;  // under the start, at home_z_m
  std::optional<double> home_msl_m;
  double cruise_speed_mps = 0.0;  // the plan's mean ground speed
  std::vector<MissionItem> items;
  std::vector<MissionSegment> segments;
  std::vector<PlacedNode> nodes;  // the smoothed path's nodes, placed
  std::string altitude_datum;     // "above home (...)" or "above mean sea level (EGM96)"
};

// Checks the plan (found, at least two finite nodes with increasing times) and places it.
Result<std::vector<PlacedNode>> place_path(const Plan& plan, const GeoFrame& frame,
                                           double home_z_m);
Result<Mission> build_mission(const Plan& plan, const GeoFrame& frame,
                              const MissionOptions& options);

// The 2-sigma semi-axes of a 3 x 3 position covariance block, largest first, metres.
Vec3 two_sigma_semi_axes(const Mat3& covariance);

}  // namespace corridor::mission
