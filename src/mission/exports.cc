#include "corridor/mission/exports.h"

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "corridor/core/files.h"

namespace corridor::mission {

const char* to_string(ExportFormat format) {
  switch (format) {
    case ExportFormat::kQgcPlan:
      return "qgc-plan";
    case ExportFormat::kWpl:
      return "wpl";
    case ExportFormat::kGeoJson:
      return "geojson";
    case ExportFormat::kKml:
      return "kml";
    case ExportFormat::kCsv:
      return "csv";
  }
  return "qgc-plan";
}

std::optional<ExportFormat> parse_export_format(const std::string& name) {
  for (ExportFormat f : {ExportFormat::kQgcPlan, ExportFormat::kWpl, ExportFormat::kGeoJson,
                         ExportFormat::kKml, ExportFormat::kCsv}) {
    if (name == to_string(f)) return f;
  }
  return std::nullopt;
}

std::optional<ExportFormat> format_from_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  if (ext == ".plan") return ExportFormat::kQgcPlan;
  if (ext == ".waypoints" || ext == ".txt") return ExportFormat::kWpl;
  if (ext == ".geojson") return ExportFormat::kGeoJson;
  if (ext == ".kml") return ExportFormat::kKml;
  if (ext == ".csv") return ExportFormat::kCsv;
  return std::nullopt;
}

Result<std::string> export_plan(const ExportInput& input, ExportFormat format) {
  auto mission = build_mission(*input.plan, *input.frame, input.options);
  if (!mission) return mission.error();
  // The mission formats give home an absolute altitude (plannedHomePosition, WPL item 0).
  // A plan whose datum has no relation to sea level gets 0 there (the autopilot sets home's
  // altitude when it arms); one whose relation is known but failed (no geoid grid) is refused.
  if ((format == ExportFormat::kQgcPlan || format == ExportFormat::kWpl) && !mission->home_msl_m &&
      input.frame->height_datum() != HeightDatum::kUnrelated) {
    return make_error(ErrorCode::kInvalidInput,
                      std::string(to_string(format)) +
                          " needs home's height above mean sea level: " +
                          input.frame->mean_sea_level_height_m(mission->home).error().message);
  }
  switch (format) {
    case ExportFormat::kQgcPlan:
      return qgc_plan_text(*input.plan, *input.frame, *mission, input.options);
    case ExportFormat::kWpl:
      return wpl_text(*mission, input.options);
    case ExportFormat::kGeoJson:
      return geojson_text(*input.plan, *input.frame, *mission);
    case ExportFormat::kKml:
      return kml_text(*input.plan, *input.frame, *mission);
    case ExportFormat::kCsv:
      return csv_text(*input.plan, *input.frame, *mission);
  }
  return make_error(ErrorCode::kInternal, "unknown export format");
}

Status write_file_atomically(const std::string& path, const std::string& text) {
  // One writer for every file corridor writes (core/files.h): temporary file, fsync, rename, no
  // links followed.
  return corridor::write_file_atomically(path, std::string_view(text));
}

}  // namespace corridor::mission
