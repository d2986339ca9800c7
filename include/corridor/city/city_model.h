// The city model: what every city reader produces and the voxelizer consumes (docs/formats.md, "City
// maps and georeferenced scenarios"; issue 13).
//
// A city file (CityJSON, CityJSONSeq, OpenStreetMap ...) is read into a `CityModel`: a list of
// `CityObject`s, each with the volumes that make it an obstacle. A volume is a `CitySolid`: a
// set of planar `CitySurface`s (polygons with holes) that together bound it; a point is inside
// the solid when a ray from it crosses those surfaces an odd number of times. A solid's outer
// shell and its inner shells (cavities) are simply all listed in `surfaces`, so the parity rule
// gives cavities for free. Readers produce solids closed along vertical lines (every vertical
// line crosses their non-vertical surfaces an even number of times), up to the defects real
// data has, which they list in `CityModel::open_solid_objects` and the voxelizer repairs
// conservatively (voxelize.h). A reader that builds volumes itself (OSM extrusion) must emit
// closed ones: a floor, a roof and one wall per ring edge, holes as inner rings.
//
// Geometry that bounds no volume (LoD0 footprints, roads, land use, water surfaces) is kept in
// `CityObject::flat_surfaces`: never an obstacle, but drawn in figures and used for the ground
// height of the columns it covers.
//
// Coordinates are doubles in the source CRS (CityJSON: the `transform` already applied), heights
// in the source's height datum (NAP for EPSG:7415). Before voxelizing, the model is mapped into
// the lattice's local frame (metres) with `translate` (projected CRS: subtract `origin_crs`) or
// `transform` (any point map, e.g. geographic -> ENU).
//
// Ground height: an object's `ground_z` says where its foot is and `ground_source` where that
// came from (GroundSurface semantics of the geometry used, an attribute such as `h_maaiveld` /
// `b3_h_maaiveld`, or the lowest vertex of its geometry). The voxelizer turns that into the
// terrain of every column (see voxelize.h).
#pragma once

#include <cstddef>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "corridor/core/types.h"
#include "corridor/map/lattice.h"

namespace corridor::city {

// What a surface is, from the source's semantics (CityJSON `semantics`, OSM: built by the
// extrusion). kUnknown where the source says nothing.
enum class SurfaceSemantic : std::uint8_t { kUnknown, kGround, kWall, kRoof, kOther };
// "unknown", "ground", "wall", "roof", "other"
std::string_view to_string(SurfaceSemantic semantic);

// A planar polygon: `outer` ring and `inner` rings (holes), each ring listed once (the first
// vertex is not repeated at the end), at least 3 vertices per ring.
struct CitySurface {
  std::vector<Vec3> outer;
  std::vector<std::vector<Vec3>> inner;
  SurfaceSemantic semantic = SurfaceSemantic::kUnknown;
};

// A volume: every surface of its closed shells (outer shell first, then cavities).
struct CitySolid {
  std::vector<CitySurface> surfaces;
};

// What an object's `flat_surfaces` are to the voxelizer.
enum class FlatRole : std::uint8_t {
  kOutline,  // LoD0 footprints / roof outlines: drawn, never obstacles, not ground
  kGround,   // terrain-like objects (Road, LandUse, WaterBody, TINRelief ...): the ground itself
  kSheet,    // open surfaces of any other object (a bridge deck, a GenericCityObject):
             // obstacles as a one-node-thick sheet where a vertical line crosses them
};

// Where an object's ground height came from.
enum class GroundSource : std::uint8_t {
  kNone,           // not known
  kGroundSurface,  // the mean height of the GroundSurface polygons of the geometry used
  kAttribute,      // an attribute of the source (`h_maaiveld`, `b3_h_maaiveld`, OSM: none)
  kLowestVertex,   // the lowest vertex of the geometry used (no semantics, no attribute)
  kFlatSurface,    // a terrain-like object (road, land use, water ...): its own surfaces
};
// "none", "ground_surface", "attribute", "lowest_vertex", "flat_surface"
std::string_view to_string(GroundSource source);

struct CityObject {
  std::string id;                  // the source's id (CityJSON key, OSM "way/123")
  std::string type;                // the source's type as written ("Building", "BuildingPart",
                                   // "Bridge", "PlantCover", OSM "building")
  std::string parent_id;           // BuildingPart: the Building it belongs to; else empty
  Label label = Label::kBuilding;  // kBuilding for Building/BuildingPart, kOther otherwise
  std::string lod;                 // LoD of the geometry used, as written ("2.2"); empty if none
  std::vector<CitySolid> solids;   // the volumes (union of them is the obstacle)
  std::vector<CitySurface> flat_surfaces;  // geometry bounding no volume (see top)
  FlatRole flat_role = FlatRole::kOutline;
  std::optional<double> ground_z;  // source height datum
  GroundSource ground_source = GroundSource::kNone;
  std::optional<double> measured_height_m;  // a height the source states (e.g. OSM `height`,
                                            // 3DBAG `b3_h_dak_max` - ground), for reports
  std::string height_source;                // OSM: "height", "levels", "default"; else empty
};

// Axis-aligned box of the model's coordinates (source CRS or local frame, as the model is).
struct CityBox {
  Vec3 min = Vec3::Zero();
  Vec3 max = Vec3::Zero();
  bool empty = true;
  void add(const Vec3& p);
};

// A horizontal cut, x/y in the source CRS: an object is kept when its geometry's x/y box
// intersects it (objects are kept whole; the voxelizer only fills inside the lattice anyway).
struct PlanarBounds {
  Vec2 min = Vec2::Zero();
  Vec2 max = Vec2::Zero();
  bool intersects(const CityBox& box) const {
    return !box.empty && box.min.x() <= max.x() && box.max.x() >= min.x() &&
           box.min.y() <= max.y() && box.max.y() >= min.y();
  }
};

struct CityModel {
  std::string source_file;                   // path as given to the reader
  std::string format;                        // "cityjson", "cityjsonseq", "osm", "octomap"
  std::string version;                       // format version as written ("2.0", "0.6")
  std::optional<std::string> crs;            // "EPSG:7415" when the file states one, normalized
  std::string crs_as_written;                // e.g. "https://www.opengis.net/def/crs/EPSG/0/7415"
  std::vector<CityObject> objects;           // kept objects (after `bounds`), in file order
  std::vector<std::string> lods_present;     // every LoD in the file, sorted
  std::map<std::string, int> count_by_type;  // kept objects per type as written
  std::map<std::string, int> count_by_ground_source;  // kept objects per to_string(GroundSource)
  std::map<std::string, int> count_by_height_source;  // OSM: buildings per height source
  int objects_outside_bounds = 0;                     // dropped by the `bounds` cut
  int objects_without_volume = 0;                     // kept, but with flat surfaces only
  int lod_fallbacks = 0;  // objects without the requested LoD: highest one used
  // Ids of objects with a solid open along some vertical lines (a missing floor or roof face;
  // repaired by the voxelizer, see voxelize.h), file order.
  std::vector<std::string> open_solid_objects;
  CityBox box;  // of every kept object's geometry

  std::size_t building_count() const;  // objects labelled kBuilding with at least one solid
};

// Box of one object's geometry (solids and flat surfaces).
CityBox object_box(const CityObject& object);
// Recomputes `model.box` from the objects.
void update_box(CityModel& model);

// Maps every coordinate of the model (and its box) by `map`, e.g. a CRS -> local frame
// conversion. `translate(model, -origin_crs)` is the projected-CRS case (exact, cheap).
void transform(CityModel& model, const std::function<Vec3(const Vec3&)>& map);
void translate(CityModel& model, const Vec3& offset);

}  // namespace corridor::city
