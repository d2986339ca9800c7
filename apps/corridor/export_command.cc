// `corridor export PLAN --format F -o FILE`: the plan as a mission (QGroundControl .plan, QGC WPL
// 110) or a map (GeoJSON, KML, CSV); docs/formats.md "Exports", docs/missions.md.
#include <cstdio>
#include <memory>
#include <optional>
#include <sstream>

#include "commands.h"
#include "corridor/core/files.h"
#include "corridor/io/plan_io.h"
#include "corridor/mission/exports.h"

namespace corridor::app {
namespace {

struct ExportFlags {
  std::string plan;
  std::string format;  // empty: from the output's extension
  std::string output;
  std::string origin;  // LAT,LON,ALT
  std::string altitude = "relative";
  std::string firmware = "ardupilot";
  std::string end = "land";
  std::string source_sets;
  std::string wall_markers = "script";
  double home_z_m = 0.0;
};

int bad_input(const std::string& message) {
  std::fprintf(stderr, "corridor export: %s\n", message.c_str());
  return kExitBadInput;
}

std::optional<Vec3> parse_origin(const std::string& text) {
  std::stringstream in(text);
  Vec3 v;
  char comma1 = 0, comma2 = 0;
  if (!(in >> v.x() >> comma1 >> v.y() >> comma2 >> v.z()) || comma1 != ',' || comma2 != ',') {
    return std::nullopt;
  }
  in >> std::ws;
  if (!in.eof()) return std::nullopt;
  return v;
}

int run_export(const ExportFlags& flags) {
  using namespace corridor::mission;
  std::optional<ExportFormat> format = flags.format.empty() ? format_from_extension(flags.output)
                                                            : parse_export_format(flags.format);
  if (!format) {
    return bad_input(flags.format.empty()
                         ? "-o " + flags.output +
                               ": cannot tell the format from the extension (expected .plan, "
                               ".waypoints, .txt, .geojson, .kml or .csv), give --format"
                         : "--format: expected qgc-plan, wpl, geojson, kml or csv, got '" +
                               flags.format + "'");
  }
  MissionOptions options;
  options.altitude = flags.altitude == "amsl" ? AltitudeReference::kMeanSeaLevel
                                              : AltitudeReference::kRelativeToHome;
  options.firmware = flags.firmware == "px4" ? Firmware::kPx4 : Firmware::kArduPilot;
  options.end = flags.end == "rtl" ? MissionEnd::kReturnToLaunch : MissionEnd::kLand;
  options.home_z_m = flags.home_z_m;
  options.script_markers = flags.wall_markers == "script";
  if (!flags.source_sets.empty()) {
    auto table = parse_source_set_table(flags.source_sets);
    if (!table) return bad_input(table.error().message);
    options.source_sets = *table;
  }

  if (Status s = refuse_overwriting_inputs(flags.output, {flags.plan}, "-o"); !s) {
    std::fprintf(stderr, "%s\n", s.error().message.c_str());
    return kExitBadInput;
  }
  auto plan = read_plan(flags.plan);
  if (!plan) {
    std::fprintf(stderr, "%s\n", plan.error().message.c_str());
    return kExitBadInput;
  }
  std::optional<Result<GeoFrame>> frame;
  if (plan->georeference) {
    if (!flags.origin.empty()) {
      return bad_input(flags.plan + ": the plan is georeferenced (" + plan->georeference->crs +
                       "); --origin is only for plans without a georeference");
    }
    frame.emplace(GeoFrame::from_georeference(*plan->georeference));
  } else {
    if (flags.origin.empty()) {
      return bad_input(flags.plan +
                       ": the plan has no georeference (a scenario without a CRS); give --origin "
                       "LAT,LON,ALT for its local (0, 0, 0): WGS84 degrees and metres above the "
                       "WGS84 ellipsoid");
    }
    const auto origin = parse_origin(flags.origin);
    if (!origin) {
      return bad_input("--origin: expected LAT,LON,ALT (three numbers), got '" + flags.origin +
                       "'");
    }
    frame.emplace(GeoFrame::from_origin(origin->x(), origin->y(), origin->z()));
  }
  if (!*frame) return bad_input(flags.plan + ": " + frame->error().message);

  ExportInput input;
  input.plan = &*plan;
  input.frame = &frame->value();
  input.options = options;
  auto text = export_plan(input, *format);
  if (!text) return bad_input(flags.plan + ": " + text.error().message);
  if (Status written = write_file_atomically(flags.output, *text); !written) {
    std::fprintf(stderr, "corridor export: %s\n", written.error().message.c_str());
    return kExitIo;
  }
  std::printf("wrote      %s (%s)\n", flags.output.c_str(), to_string(*format));
  return kExitOk;
}

}  // namespace

void add_export_command(CLI::App& app) {
  auto flags = std::make_shared<ExportFlags>();
  auto* cmd = app.add_subcommand(
      "export",
      "Write a plan as a mission (QGroundControl .plan, QGC WPL 110) or a map (GeoJSON, KML, "
      "CSV); nothing is written on failure (exit 1 bad input, 4 cannot write). See "
      "docs/missions.md.");
  cmd->add_option("plan", flags->plan, "Plan file (corridor-plan/1 JSON)")->required();
  cmd->add_option("-o,--output", flags->output, "The file to write")->required();
  cmd->add_option("--format", flags->format,
                  "qgc-plan, wpl, geojson, kml or csv (default: from the extension: .plan, "
                  ".waypoints/.txt, .geojson, .kml, .csv)");
  cmd->add_option("--origin", flags->origin,
                  "LAT,LON,ALT of the local (0, 0, 0) for a plan without a georeference: WGS84 "
                  "degrees, metres above the WGS84 ellipsoid; axes east, north, up");
  cmd->add_option("--altitude", flags->altitude,
                  "Mission altitudes: relative (above home, MAV_FRAME_GLOBAL_RELATIVE_ALT) or amsl "
                  "(above mean sea level: EGM96, or NAP for an NAP plan; MAV_FRAME_GLOBAL)")
      ->check(CLI::IsMember({"relative", "amsl"}))
      ->capture_default_str();
  cmd->add_option("--firmware", flags->firmware,
                  "ardupilot (EKF source sets as DO_AUX_FUNCTION items) or px4")
      ->check(CLI::IsMember({"ardupilot", "px4"}))
      ->capture_default_str();
  cmd->add_option("--end", flags->end, "After the goal: land (there) or rtl (return to launch)")
      ->check(CLI::IsMember({"land", "rtl"}))
      ->capture_default_str();
  cmd->add_option("--ekf-source-sets", flags->source_sets,
                  "ArduPilot EKF3 source set per navigation mode, e.g. "
                  "gps=1,optical_flow=2,landmark=3,ins=keep (the default)");
  cmd->add_option("--wall-markers", flags->wall_markers,
                  "ArduPilot: mark wall-following stretches with DO_SEND_SCRIPT_MESSAGE items for "
                  "an on-board Lua script (script), or not (none: boards without scripting)")
      ->check(CLI::IsMember({"script", "none"}))
      ->capture_default_str();
  cmd->add_option("--home-z", flags->home_z_m,
                  "Height of the take-off ground in the plan's local frame, metres (home is under "
                  "the start at this height)")
      ->capture_default_str();
  cmd->callback([flags] { command_exit_code() = run_export(*flags); });
}

}  // namespace corridor::app
