// The files `corridor export` writes (docs/formats.md, "Exports"; docs/missions.md):
//  - qgc-plan: QGroundControl's JSON plan (fileType Plan, version 1; mission version 2 with
//    firmwareType, vehicleType, cruiseSpeed, hoverSpeed, plannedHomePosition and SimpleItems of
//    exactly seven params; geoFence version 2 and rallyPoints version 2, empty), as
//    QGroundControl's PlanMasterController / MissionController / MissionItem loaders read it. The
//    segments a companion computer acts on are in the top-level key "corridor", which
//    QGroundControl ignores.
//  - wpl: "QGC WPL 110" text, one tab-separated line of 12 fields per item, home as item 0.
//  - geojson: an RFC 7946 FeatureCollection ([lon, lat, h], h above the WGS84 ellipsoid): one
//    LineString per stretch of constant navigation and guidance mode, the 2-sigma execution
//    corridor's footprint as one Polygon per edge, the start and the goal as Points.
//  - kml: OGC KML 2.2, the same stretches styled by mode, altitudeMode absolute (mean sea level).
//  - csv: one row per node: time, lat, lon, the three heights, modes, the 2-sigma semi-axes.
// Every writer returns the whole text, so a caller writes nothing when any step fails.
#pragma once

#include <optional>
#include <string>

#include "corridor/core/result.h"
#include "corridor/mission/mission.h"

namespace corridor::mission {

enum class ExportFormat { kQgcPlan, kWpl, kGeoJson, kKml, kCsv };

// "qgc-plan", "wpl", "geojson", "kml", "csv"
const char* to_string(ExportFormat format);
std::optional<ExportFormat> parse_export_format(const std::string& name);
// .plan, .waypoints or .txt, .geojson, .kml, .csv (case-insensitive)
std::optional<ExportFormat> format_from_extension(const std::string& path);

// What every format needs: the plan, where it is, and the mission options (only the mission
// formats use firmware, end and source sets).
struct ExportInput {
  const Plan* plan = nullptr;
  const GeoFrame* frame = nullptr;
  MissionOptions options;
};

Result<std::string> export_plan(const ExportInput& input, ExportFormat format);

std::string qgc_plan_text(const Plan& plan, const GeoFrame& frame, const Mission& mission,
                          const MissionOptions& options);
std::string wpl_text(const Mission& mission, const MissionOptions& options);
Result<std::string> geojson_text(const Plan& plan, const GeoFrame& frame, const Mission& mission);
Result<std::string> kml_text(const Plan& plan, const GeoFrame& frame, const Mission& mission);
std::string csv_text(const Plan& plan, const GeoFrame& frame, const Mission& mission);

// Writes `text` to `path` through a temporary file in the same folder renamed over it, so that
// `path` is either the whole new file or untouched.
Status write_file_atomically(const std::string& path, const std::string& text);

}  // namespace corridor::mission
