// OpenStreetMap buildings as a city model (issue 13; docs/formats.md "City maps and georeferenced
// scenarios"): XML (`.osm`, `.osm.bz2`, `.osm.gz`) and PBF (`.pbf`, `.osm.pbf`) through
// libosmium.
//
// Every closed way and every multipolygon relation tagged `building=*` or `building:part=*` is
// assembled into an area (libosmium's area assembler: outer and inner rings) and extruded into a
// prism: floor, roof and one vertical wall per ring edge, a closed shell as city_model.h asks.
// The model stays in the source CRS, EPSG:4326 with longitude as x and latitude as y (degrees)
// and z in metres; the scenario reader maps it to east-north-up afterwards (geo_frame.h), where
// the walls stay planar to well under a millimetre over a building's size.
//
// Height of each building, in this order (the model counts buildings per source,
// `count_by_height_source`):
//   "height"   the `height` tag (metres; "12", "12 m", "12.5m"; feet are refused as unparsable);
//   "levels"   `building:levels` x `level_height` (default 3 m) plus `roof:height` (metres);
//   "default"  the scenario's `default_building_height`.
// `min_height` (or `building:min_level` x level_height) raises the floor (bridges, parts over
// passages). OSM has no terrain: the ground is flat at `ground_z` for every building.
//
// A building way whose nodes are not in the file (an extract cut through it) is refused with one
// message naming the way and the missing node: a building silently left out would be a hole in
// the obstacles. Other ways with missing nodes (streets cut by the extract) are only counted.
// Building ways that are not closed rings are counted and skipped; a closed way the area
// assembler refuses (a self-intersecting outline) is extruded from its ring as drawn and counted
// (`outlines_as_drawn`): a building is never silently lost.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "corridor/city/city_model.h"
#include "corridor/core/result.h"

namespace corridor::city {

struct OsmReadOptions {
  double default_building_height_m = 10.0;
  double level_height_m = 3.0;
  double ground_z = 0.0;               // height of the (flat) ground, in the height datum
  std::optional<PlanarBounds> bounds;  // longitude / latitude box; objects are kept whole
  // read_osm refuses larger files unread (and FIFOs, devices: core/files.h).
  std::uint64_t max_file_bytes = std::uint64_t(512) << 20;  // 512 MiB
};

struct OsmReadStats {
  long long nodes = 0, ways = 0, relations = 0;
  long long buildings_not_closed = 0;     // building ways that are not rings
  long long areas_failed = 0;             // areas without a usable ring (not extruded)
  long long outlines_as_drawn = 0;        // closed ways the assembler refused (e.g. a self-
                                          // intersecting outline), extruded as drawn
  long long incomplete_relations = 0;     // multipolygon relations with members missing
  long long ways_with_missing_nodes = 0;  // non-building ways cut by the extract
  long long height_unparsable = 0;        // `height` tags that are not metres
};

// Reads `path`; `format_hint` "osm" or empty (the file extension decides XML, bz2, gz or PBF).
Result<CityModel> read_osm(const std::string& path, const OsmReadOptions& options,
                           OsmReadStats* stats = nullptr);

// The same from data in memory: `format` "osm" (XML) or "pbf"; `source_name` names it in
// messages (the fuzz target's entry point).
Result<CityModel> parse_osm(std::string_view data, const std::string& source_name,
                            const std::string& format, const OsmReadOptions& options,
                            OsmReadStats* stats = nullptr);

// The number in an OSM length tag, in metres ("12", "12 m", "12.5m"), or nullopt.
std::optional<double> parse_osm_metres(const char* text);

}  // namespace corridor::city
