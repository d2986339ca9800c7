// CityJSON readers: CityJSON 1.0, 1.1, 2.0 files and CityJSONSeq (`.jsonl`) streams into a
// `CityModel` (city_model.h; docs/formats.md "City maps and georeferenced scenarios").
//
// What is read:
// - `vertices` with the `transform` applied (required from 1.1 on, optional in 1.0): every
//   coordinate finite and within +-1e8 m, every scale non-zero.
// - `Solid`, `MultiSolid`, `CompositeSolid` geometries become `CitySolid`s (one per solid, all
//   its shells); a `MultiSurface` / `CompositeSurface` becomes a solid when it is closed as seen
//   from above (see below), else flat surfaces. Other geometry types (`MultiPoint`,
//   `MultiLineString`, `GeometryInstance`) are skipped and counted in no obstacle.
// - `Building` and `BuildingPart` (its `parents` kept) are labelled building; terrain-like types
//   (`LandUse`, `Road`, `Railway`, `TransportSquare`, `WaterBody`, `TINRelief`, `Waterway`) are
//   ground (FlatRole::kGround); every other type (`Bridge`, `PlantCover`, `GenericCityObject`,
//   `CityFurniture`, extension types `+...`) is an obstacle labelled other.
// - The LoD: `lod` option, else the highest present per object. An object without the
//   requested LoD uses its highest one (counted in `CityModel::lod_fallbacks`); a LoD present
//   in no object is an error. LoD "0" geometry never bounds a volume (outlines only).
// - CRS: `metadata.referenceSystem` in the forms "https://www.opengis.net/def/crs/EPSG/0/7415",
//   "http://www.opengis.net/def/crs/EPSG/0/7415", "urn:ogc:def:crs:EPSG::7415" (also with a
//   version "EPSG:8.6:7415"), "EPSG:7415"; normalized to "EPSG:7415".
// - Ground height of an object: the mean height of the GroundSurface polygons of the geometry
//   used, else attribute `h_maaiveld` / `b3_h_maaiveld` (of the object, else of its parent),
//   else the lowest vertex of the geometry used. `measured_height_m` from `b3_h_dak_max` or
//   `measuredHeight`.
// - Closed shells: a real shell is rarely watertight edge by edge (walls missing or split, LoD1
//   solids without a floor), but the voxelizer only needs it closed along vertical lines. The
//   xy outline of a solid's non-vertical surfaces (edges split at T-junctions within 5 mm) must
//   cancel out: each piece covered an even number of times. Up to 5 % unmatched length is
//   closed; a building solid without a floor (but with walls), or with up to 50 % unmatched, is
//   open but repairable (listed in `CityModel::open_solid_objects`; the voxelizer fills its open
//   columns over the solid's full height); beyond that it is "not closed": an error.
//   Delfshaven: 846 of 853 closed, 7 repairable (up to 48 %); Delft: 160 without floors.
//
// Hostile input gets one message "FILE: object ID: what is wrong" (or "FILE:LINE: ..." for
// .jsonl): a file larger than `max_file_bytes` is refused before it is read, nesting deeper than
// `max_nesting_depth` before it is parsed; vertex indices out of range, zero scale, empty or
// unclosed solids, non-finite or huge coordinates, wrong JSON types and missing keys are all
// errors (ErrorCode::kInvalidInput; kIo when the file cannot be read).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "corridor/city/city_model.h"
#include "corridor/core/result.h"

namespace corridor::city {

struct CityReadOptions {
  std::optional<std::string> lod;      // e.g. "2.2", as written in the file
  std::optional<PlanarBounds> bounds;  // keep only objects whose x/y box meets it (source CRS)
  std::uint64_t max_file_bytes = std::uint64_t(512) << 20;  // 512 MiB
  int max_nesting_depth = 64;  // CityJSON needs 7 (MultiSolid boundaries)
};

// Parses CityJSON text; `source_name` names it in messages and in `CityModel::source_file`.
Result<CityModel> parse_cityjson(std::string_view text, const std::string& source_name,
                                 const CityReadOptions& options = {});
// Parses CityJSONSeq text: the first line a "CityJSON" header (transform, metadata, no
// objects), each further non-empty line a "CityJSONFeature" with its own vertices.
Result<CityModel> parse_cityjson_seq(std::string_view text, const std::string& source_name,
                                     const CityReadOptions& options = {});
// Reads a file: `.jsonl` is CityJSONSeq, anything else CityJSON.
Result<CityModel> read_cityjson(const std::string& path, const CityReadOptions& options = {});

// "EPSG:7415" from the referenceSystem forms above; nullopt for any other text.
std::optional<std::string> parse_crs_reference(std::string_view text);

}  // namespace corridor::city
