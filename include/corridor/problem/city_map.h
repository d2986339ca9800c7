// A scenario map read from a city file (docs/formats.md, "City maps and georeferenced scenarios"):
// the `map.source` of a scenario, voxelized onto the scenario's lattice in the local frame.
//
// The scenario reader builds it (src/io/city_map_reader.cc): it reads the file by format
// (CityJSON, CityJSONSeq, OpenStreetMap, OctoMap), fixes the CRS (`map.crs`, else the file's),
// cuts `bounds`, places the local frame at the lattice's min corner on the lowest ground in
// bounds (geo/geo_frame.h), maps the model into that frame and voxelizes it
// (city/voxelize.h). `build_occupancy_map` starts from `map`, then adds the scenario's boxes
// and its operating limits.
#pragma once

#include <map>
#include <memory>
#include <string>

#include "corridor/city/city_model.h"
#include "corridor/geo/geo_frame.h"
#include "corridor/map/lattice.h"
#include "corridor/problem/scenario.h"

namespace corridor {

struct CityMap {
  std::string source_file;   // the city file as opened (resolved against the scenario's folder)
  std::string format;        // "cityjson", "cityjsonseq", "osm", "octomap"
  std::string crs;           // the CRS used ("EPSG:7415"); empty for a local OctoMap
  std::string crs_origin;    // where it came from: "map.crs", "the file", "none"
  std::string height_datum;  // datum of every height ("NAP", "MSL", "ground" ...)
  std::shared_ptr<const geo::GeoFrame> frame;  // null when not georeferenced
  Vec3 origin_source = Vec3::Zero();           // node (0, 0, 0) in source coordinates (CRS or tree)
  city::CityModel model;                       // the objects kept by `bounds`, in the local frame
  OccupancyMap map{LatticeGeometry{}};  // voxelized labels and terrain on the scenario's lattice
  // What the reader counted besides the model's own counts (OctoMap leaves, resampling).
  std::map<std::string, long long> notes;
};

// Applies the operating limits to `map`: nodes above the ceiling, below the floor (but not
// ground) or inside a no-fly volume become `other`.
void apply_airspace_limits(OccupancyMap& map, const AirspaceLimits& limits);

// Whether the local point (x, y) lies inside `polygon` (even-odd rule; boundary counts inside).
bool inside_polygon(const std::vector<Vec2>& polygon, const Vec2& p);

}  // namespace corridor
