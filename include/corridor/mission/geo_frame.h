// A plan placed on the Earth (docs/formats.md, "City maps and georeferenced scenarios" and
// "Exports").
//
// A `GeoFrame` maps the planner's local frame to WGS84 latitude and longitude and back, and says
// in which datum every height is:
//  - `local_frame: crs` (a projected source CRS such as RD New): CRS coordinates are
//    origin_crs + position exactly; PROJ converts the horizontal part to WGS84. Heights are
//    origin_crs.z + z in the georeference's `height_datum`.
//  - `local_frame: enu` (a geographic source, or `corridor export --origin LAT,LON,ALT`): east,
//    north, up at the origin through GeographicLib's LocalCartesian; the origin's height is in the
//    height datum, and a local point's height is LocalCartesian's height above that origin's
//    level surface (the datum surface is taken parallel to the ellipsoid over the few kilometres
//    of a plan: the geoid tilts by ~1e-5, 1 cm per km).
//
// Height datums. Every height carries its datum, and conversions between datums are explicit:
//  - "WGS84": heights above the WGS84 ellipsoid (what GeoJSON wants, and `--origin`'s ALT).
//  - "EGM96": heights above the EGM96 geoid, the mean-sea-level surface of GPS receivers and of
//    MAVLink's MAV_FRAME_GLOBAL (AMSL) altitudes.
//  - "NAP" (EPSG:5709, the height part of EPSG:7415): Dutch mean sea level. PROJ in Debian 12 has
//    no NAP grid, so an NAP height is never silently an ellipsoidal one: it is used as the mean
//    sea level height as it is (NAP and EGM96 differ by decimetres in the Netherlands), and its
//    ellipsoidal height is NAP + N_EGM96, which `HeightConversion::kNapAsEgm96` marks as such.
//  - "MSL": a mean sea level the source does not name further (OSM with map.ground_amsl): used
//    as EGM96.
//  - any other name ("ground", "unstated", ...): heights with no known relation to the ellipsoid
//    or to mean sea level. Differences of heights (altitudes above home) are still exact; the
//    ellipsoidal and mean-sea-level heights are refused with the datum's name.
// The EGM96 undulation comes from PROJ's egm96_15.gtx (Debian proj-data).
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "corridor/core/georeference.h"
#include "corridor/core/result.h"
#include "corridor/core/types.h"
#include "corridor/geo/geo_frame.h"

namespace corridor::mission {

// How a height in the frame's datum relates to the ellipsoid and to mean sea level.
enum class HeightDatum {
  kWgs84Ellipsoid,  // "WGS84"
  kEgm96,           // "EGM96", "MSL"
  kNap,             // "NAP": mean sea level as it is; ellipsoidal via EGM96 (approximate)
  kUnrelated,       // anything else: only height differences are meaningful
};

HeightDatum parse_height_datum(const std::string& name);

// A point on the Earth: WGS84 degrees, and its height in the frame's datum.
struct GeoPoint {
  double lat_deg = 0.0;
  double lon_deg = 0.0;
  double height_m = 0.0;  // in GeoFrame::height_datum()
};

// The position part is geo::GeoFrame's (the planner's own local frame); this adds the height
// datums, the geoid and the description the exports print.
class GeoFrame {
 public:
  // From a plan's georeference; checks that origin_crs and origin_lat_lon_h agree (1 m).
  static Result<GeoFrame> from_georeference(const Georeference& georeference);
  // `--origin`: local (0, 0, 0) at this WGS84 point (degrees, height above the ellipsoid), axes
  // east, north, up.
  static Result<GeoFrame> from_origin(double lat_deg, double lon_deg, double height_m);

  GeoFrame(GeoFrame&&) noexcept;
  GeoFrame& operator=(GeoFrame&&) noexcept;
  ~GeoFrame();

  GeoPoint to_geodetic(const Vec3& local) const;
  Vec3 to_local(const GeoPoint& point) const;

  HeightDatum height_datum() const { return datum_; }
  // The datum's name as the plan states it ("NAP", "WGS84", "ground" ...).
  const std::string& height_datum_name() const { return datum_name_; }
  LocalFrame local_frame() const { return frame_.local_frame(); }
  // "EPSG:7415 (RD New + NAP), local frame crs" or "--origin 51.9,4.45,0 (WGS84 ellipsoid), enu".
  const std::string& description() const { return description_; }

  // The EGM96 geoid height N at a point (ellipsoidal = orthometric + N); an error when the grid
  // egm96_15.gtx cannot be opened.
  Result<double> egm96_undulation_m(double lat_deg, double lon_deg) const;
  // The point's height above the WGS84 ellipsoid, and above mean sea level (EGM96, or NAP for an
  // NAP frame).
  Result<double> ellipsoidal_height_m(const GeoPoint& point) const;
  Result<double> mean_sea_level_height_m(const GeoPoint& point) const;
  // The name of the datum mean_sea_level_height_m is in: "EGM96" or "NAP".
  const char* mean_sea_level_datum() const;

 private:
  struct Geoid;
  explicit GeoFrame(geo::GeoFrame frame, std::string datum_name, std::string description);
  // An error naming the datum when its heights relate to neither the ellipsoid nor sea level.
  Status related_heights() const;
  geo::GeoFrame frame_;
  std::unique_ptr<Geoid> geoid_;
  HeightDatum datum_ = HeightDatum::kWgs84Ellipsoid;
  std::string datum_name_;
  std::string description_;
};

}  // namespace corridor::mission
