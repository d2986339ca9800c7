// Coordinate reference systems through PROJ: naming a CRS, and converting between it and WGS84
// (docs/formats.md, "City maps and georeferenced scenarios").
//
// Axis order is always x = easting (or longitude), y = northing (or latitude) on the source side,
// whatever the EPSG definition says (PROJ's "always_xy" normalisation): EPSG:4326 is officially
// latitude first, and a city file, an OSM node and a plan all write longitude first except where
// a key says `lat_lon`. WGS84 results are returned as (latitude, longitude) degrees, named so.
//
// Heights. A compound CRS (EPSG:7415 = RD New + NAP height) states its vertical datum; a 2D CRS
// (EPSG:32632, EPSG:4326) does not, and its heights are whatever the source file or the scenario
// says. Heights are never converted to WGS84 ellipsoidal heights silently: `ellipsoidal_height`
// refuses when PROJ would only use a "ballpark" vertical transformation, which keeps the number
// unchanged. This is what PROJ 9.1 in Debian 12 does for NAP (the nl_nsgi_nlgeo2018 geoid grid is
// not shipped), about 43 m wrong near Delft; every height the planner writes therefore stays in
// the source's own datum and is labelled with it (`height_datum`).
//
// Thread safety: a CrsConverter may be used from several threads (PROJ calls are serialised by
// an internal mutex; a PROJ context is not thread-safe).
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "corridor/core/result.h"
#include "corridor/core/types.h"

namespace corridor::geo {

// What a CRS is, in the words the planner needs.
struct CrsInfo {
  std::string name;            // as the user wrote it, e.g. "EPSG:7415"
  std::string proj_name;       // PROJ's name, e.g. "Amersfoort / RD New + NAP height"
  bool geographic = false;     // degrees (longitude, latitude): the local frame is ENU
  bool has_vertical = false;   // a compound CRS with a vertical part
  std::string vertical_datum;  // short name of that vertical CRS: "NAP", "EGM96"; empty if none
};

class CrsConverter {
 public:
  // Parses `crs` ("EPSG:7415", a PROJ string, WKT) and prepares the conversions to and from WGS84.
  // A name PROJ does not know, a CRS that is neither projected nor geographic (a vertical or
  // geocentric CRS), or one PROJ cannot relate to WGS84 is refused with one message naming it.
  static Result<CrsConverter> create(const std::string& crs);

  CrsConverter(CrsConverter&&) noexcept;
  CrsConverter& operator=(CrsConverter&&) noexcept;
  ~CrsConverter();

  const CrsInfo& info() const;

  // Source-CRS (x, y) (metres; longitude, latitude degrees for a geographic CRS) to WGS84
  // (latitude, longitude) degrees, and back. An error when PROJ cannot convert the point (outside
  // the projection's domain, not finite).
  Result<Vec2> to_lat_lon(const Vec2& xy_crs) const;
  Result<Vec2> from_lat_lon(const Vec2& lat_lon_deg) const;

  // WGS84 ellipsoidal height of a source-CRS point (x, y, height in the source's vertical datum).
  // Refused, with the reason, when the CRS has no vertical datum or when PROJ has no real
  // (non-ballpark) transformation for it, e.g. NAP without its geoid grid.
  Result<double> ellipsoidal_height(const Vec3& xyz_crs) const;

 private:
  struct Impl;
  explicit CrsConverter(std::unique_ptr<Impl> impl);
  // Finds a real (non-ballpark) operation to WGS84 ellipsoidal heights, once; under the mutex.
  void prepare_ellipsoidal() const;
  std::optional<Vec2> horizontal(const Vec2& in, bool forward, std::string& problem) const;
  std::unique_ptr<Impl> impl_;
};

}  // namespace corridor::geo
