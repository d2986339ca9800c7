// QGroundControl's .plan and the QGC WPL 110 text: the mission formats.
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "corridor/mission/exports.h"

namespace corridor::mission {
namespace {

using Json = nlohmann::ordered_json;

// A param as QGroundControl stores it: NaN ("unset") is null.
Json param_json(double v) { return std::isnan(v) ? Json() : Json(v); }

Json segment_json(const MissionSegment& s) {
  Json j;
  j["name"] = s.name;
  j["kind"] = s.kind;
  j["mode"] = s.mode;
  j["first_seq"] = s.first_seq;
  j["last_seq"] = s.last_seq;
  j["first_node"] = s.first_node;
  j["last_node"] = s.last_node;
  j["start_time_s"] = s.start_time_s;
  j["end_time_s"] = s.end_time_s;
  if (s.kind == "navigation") {
    j["ekf_source_set"] = s.source_set ? Json(*s.source_set) : Json();
  } else {
    j["wall_normal"] = Json::array({s.wall_normal.x(), s.wall_normal.y(), s.wall_normal.z()});
    j["wall_distance_m"] = s.wall_distance_m;
  }
  return j;
}

}  // namespace

std::string qgc_plan_text(const Plan& plan, const GeoFrame& frame, const Mission& mission,
                          const MissionOptions& options) {
  Json items = Json::array();
  for (const MissionItem& item : mission.items) {
    Json j;
    j["autoContinue"] = item.auto_continue;
    j["command"] = item.command;
    j["doJumpId"] = item.seq;
    j["frame"] = item.frame;
    Json params = Json::array();
    for (double p : item.params) params.push_back(param_json(p));
    j["params"] = std::move(params);
    j["type"] = "SimpleItem";
    items.push_back(std::move(j));
  }
  Json m;
  m["cruiseSpeed"] = mission.cruise_speed_mps;
  m["firmwareType"] = mav_autopilot(options.firmware);
  m["hoverSpeed"] = mission.cruise_speed_mps;
  m["items"] = std::move(items);
  m["plannedHomePosition"] =
      Json::array({mission.home.lat_deg, mission.home.lon_deg, mission.home_msl_m.value_or(0.0)});
  m["vehicleType"] = mav::kVehicleQuadrotor;
  m["version"] = 2;

  Json sets = Json::object();
  for (int mode = 0; mode < kNavigationModeCount; ++mode) {
    const auto set = options.source_sets.source_set[std::size_t(mode)];
    // A registered extension is listed once it is given a set (the paper's modes always are).
    if (mode >= kPaperNavigationModeCount && !set) continue;
    sets[std::string(to_string(NavigationMode(mode)))] = set ? Json(*set) : Json("keep");
  }
  Json segments = Json::array();
  for (const auto& s : mission.segments) segments.push_back(segment_json(s));
  Json side;
  side["format"] = "corridor-mission/1";
  side["scenario"] = plan.scenario;
  side["modes"] = plan.modes;
  side["frame"] = frame.description();
  side["altitudes"] = mission.altitude_datum;
  // plannedHomePosition's altitude is 0 when the plan's datum has no relation to sea level (the
  // autopilot sets home's altitude itself when it arms; relative altitudes are unaffected).
  side["home_msl_datum"] = mission.home_msl_m ? Json(frame.mean_sea_level_datum()) : Json();
  side["ekf_source_sets"] = options.firmware == Firmware::kArduPilot ? sets : Json();
  side["segments"] = std::move(segments);

  Json j;
  j["fileType"] = "Plan";
  j["geoFence"] = {{"circles", Json::array()}, {"polygons", Json::array()}, {"version", 2}};
  j["groundStation"] = "corridor";
  j["mission"] = std::move(m);
  j["rallyPoints"] = {{"points", Json::array()}, {"version", 2}};
  j["version"] = 1;
  j["corridor"] = std::move(side);
  return j.dump(4) + "\n";
}

std::string wpl_text(const Mission& mission, const MissionOptions& options) {
  // ArduPilot ignores the yaw param of these items; PX4 reads 0 as "face north", so a PX4 file
  // keeps QGroundControl's NaN ("nan", which QGroundControl's reader parses as NaN).
  const bool px4 = options.firmware == Firmware::kPx4;
  std::string text = "QGC WPL 110\n";
  char line[512];
  const auto number = [&](double v, const char* format) -> std::string {
    if (std::isnan(v)) return px4 ? "nan" : "0";
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, format, v);
    return buffer;
  };
  // Item 0: home, absolute (MAV_FRAME_GLOBAL), as ArduPilot and QGroundControl write it.
  std::snprintf(line, sizeof line, "0\t1\t0\t16\t0\t0\t0\t0\t%.10f\t%.10f\t%.3f\t1\n",
                mission.home.lat_deg, mission.home.lon_deg, mission.home_msl_m.value_or(0.0));
  text += line;
  for (const MissionItem& item : mission.items) {
    std::string fields = std::to_string(item.seq) + "\t0\t" + std::to_string(item.frame) + "\t" +
                         std::to_string(item.command);
    for (int p = 0; p < 4; ++p) fields += "\t" + number(item.params[p], "%.8g");
    fields += "\t" + number(item.params[4], "%.10f");
    fields += "\t" + number(item.params[5], "%.10f");
    fields += "\t" + number(item.params[6], "%.3f");
    fields += item.auto_continue ? "\t1\n" : "\t0\n";
    text += fields;
  }
  return text;
}

}  // namespace corridor::mission
