// Where a plan's local frame sits on the Earth (docs/formats.md, "City maps and georeferenced
// scenarios"). A scenario read from a city file carries one; a plan file records it as its
// `georeference` object, and every node then adds its WGS84 `lat_lon`.
//
// Frames: for a projected source CRS (metres: RD New, UTM, LV95) the local frame is the CRS's own
// axes translated to `origin_crs` (`LocalFrame::kCrs`: CRS coordinates = origin_crs + position,
// exactly); for a geographic source (OSM, a WGS84 CityJSON) it is east-north-up at
// `origin_lat_lon_h` (`LocalFrame::kEnu`, GeographicLib's LocalCartesian). Every height
// (origin_crs.z, origin_lat_lon_h.z and so every node's z) is in `height_datum`.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "corridor/core/types.h"

namespace corridor {

enum class LocalFrame { kCrs, kEnu };

// "crs", "enu"
inline std::string_view to_string(LocalFrame frame) {
  return frame == LocalFrame::kCrs ? "crs" : "enu";
}
inline std::optional<LocalFrame> parse_local_frame(std::string_view name) {
  if (name == "crs") return LocalFrame::kCrs;
  if (name == "enu") return LocalFrame::kEnu;
  return std::nullopt;
}

struct Georeference {
  std::string crs;                          // the source CRS, e.g. "EPSG:7415"
  Vec3 origin_crs = Vec3::Zero();           // the local origin in the source CRS (x, y, height)
  Vec3 origin_lat_lon_h = Vec3::Zero();     // the same point: WGS84 degrees, height in the datum
  std::string height_datum;                 // datum of every height: "NAP", "EGM96", "WGS84" ...
  LocalFrame local_frame = LocalFrame::kCrs;
};

}  // namespace corridor
