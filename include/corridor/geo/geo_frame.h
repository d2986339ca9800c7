// The planner's local frame on the Earth (docs/formats.md, "City maps and georeferenced
// scenarios").
//
// Node (0, 0, 0) of a city scenario's lattice sits at `origin_crs`: the lattice's min corner on
// the lowest ground, in the source CRS (x, y, height in the source's height datum).
//  - Projected source CRS (RD New, UTM, LV95): the local axes are the CRS's own grid axes,
//    translated: CRS coordinates = origin_crs + position, exactly (`LocalFrame::kCrs`). Grid north
//    is not true north (0.7 degrees near Rotterdam in RD New), which is why the local frame is not
//    called ENU there.
//  - Geographic source CRS (OSM, a WGS84 CityJSON): east-north-up at the origin through
//    GeographicLib's LocalCartesian on the WGS84 ellipsoid (`LocalFrame::kEnu`). Heights enter
//    LocalCartesian as they are in the height datum, with the origin's height in the same datum:
//    over a city the geoid undulation changes by centimetres, so the local z is the height
//    above the origin to that accuracy (its Earth-curvature drop, 8 cm at 1 km, included).
// Every height (origin_crs.z, origin_lat_lon_h.z, every local z + origin z) is in
// `height_datum`; see crs.h for why it is never silently converted to ellipsoidal heights.
//
// Thread safety: const methods may run concurrently.
#pragma once

#include <memory>
#include <string>

#include "corridor/core/georeference.h"
#include "corridor/core/result.h"
#include "corridor/core/types.h"
#include "corridor/geo/crs.h"

namespace corridor::geo {

class GeoFrame {
 public:
  // `origin_crs`: source-CRS (x, y, height); for a geographic CRS x is longitude and y latitude.
  static Result<GeoFrame> create(std::shared_ptr<const CrsConverter> crs, const Vec3& origin_crs,
                                 std::string height_datum);
  // The frame a plan's georeference states (docs/formats.md, "Exports"): the CRS by its name, an
  // ENU frame's origin at origin_lat_lon_h as written. Refused: a CRS PROJ does not know, a `crs`
  // local frame whose CRS is not projected, origin_crs and origin_lat_lon_h more than 1 m apart.
  static Result<GeoFrame> from_georeference(const Georeference& georeference);
  // East-north-up at a WGS84 point (`corridor export --origin`): the source CRS is WGS84 itself
  // (EPSG:4326, x longitude, y latitude) and heights are in `height_datum`.
  static Result<GeoFrame> enu_at(double lat_deg, double lon_deg, double height,
                                 std::string height_datum);

  const Georeference& georeference() const { return georeference_; }
  const CrsConverter& crs() const { return *crs_; }
  LocalFrame local_frame() const { return georeference_.local_frame; }

  // Source-CRS (x, y, height) to local (x, y, z) metres, and back.
  Result<Vec3> crs_to_local(const Vec3& p_crs) const;
  Result<Vec3> local_to_crs(const Vec3& p_local) const;
  // WGS84 (latitude, longitude) degrees and a height in the height datum to local, and back.
  Result<Vec3> lat_lon_to_local(const Vec2& lat_lon_deg, double height) const;
  Result<Vec2> local_to_lat_lon(const Vec3& p_local) const;
  // The same with the point's height in the height datum: (latitude, longitude, height).
  Result<Vec3> local_to_lat_lon_h(const Vec3& p_local) const;

 private:
  GeoFrame() = default;
  std::shared_ptr<const CrsConverter> crs_;
  Georeference georeference_;
  struct Enu;
  std::shared_ptr<const Enu> enu_;  // the LocalCartesian of a geographic source
};

}  // namespace corridor::geo
