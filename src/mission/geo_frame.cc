#include "corridor/mission/geo_frame.h"

#include <proj.h>

#include <GeographicLib/LocalCartesian.hpp>
#include <cmath>
#include <cstdio>
#include <utility>

namespace corridor::mission {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegToRad = kPi / 180.0;
// A georeference whose origin_crs and origin_lat_lon_h disagree by more than this is refused.
constexpr double kOriginAgreementM = 1.0;
constexpr double kMetresPerDegreeLat = 111320.0;

std::string format_number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.10g", v);
  return text;
}

}  // namespace

HeightDatum parse_height_datum(const std::string& name) {
  if (name == "WGS84") return HeightDatum::kWgs84Ellipsoid;
  if (name == "EGM96" || name == "MSL") return HeightDatum::kEgm96;
  if (name == "NAP") return HeightDatum::kNap;
  return HeightDatum::kUnrelated;
}

struct GeoFrame::Impl {
  PJ_CONTEXT* context = nullptr;
  PJ* crs_to_wgs84 = nullptr;  // kCrs: source CRS (x, y) -> (lon, lat) degrees, normalized axes
  PJ* geoid = nullptr;         // (lon, lat) radians, orthometric z -> ellipsoidal z (+N)
  std::string geoid_error;
  Vec3 origin_crs = Vec3::Zero();
  std::optional<GeographicLib::LocalCartesian> enu;  // kEnu
  double origin_height_m = 0.0;                      // kEnu: the origin's height in the datum

  Impl() : context(proj_context_create()) {
    // The geoid pipeline names its grid, so a missing grid fails here instead of PROJ silently
    // choosing a "ballpark" transformation that keeps the height unchanged.
    geoid = proj_create(context, "+proj=vgridshift +grids=egm96_15.gtx +multiplier=1");
    if (geoid == nullptr) {
      geoid_error = std::string("the EGM96 geoid grid egm96_15.gtx cannot be opened (") +
                    proj_context_errno_string(context, proj_context_errno(context)) +
                    "; Debian package proj-data)";
    }
  }
  ~Impl() {
    if (geoid != nullptr) proj_destroy(geoid);
    if (crs_to_wgs84 != nullptr) proj_destroy(crs_to_wgs84);
    proj_context_destroy(context);
  }
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;
};

GeoFrame::GeoFrame(std::unique_ptr<Impl> impl, std::string datum_name, LocalFrame frame,
                   std::string description)
    : impl_(std::move(impl)),
      datum_(parse_height_datum(datum_name)),
      datum_name_(std::move(datum_name)),
      frame_(frame),
      description_(std::move(description)) {}
GeoFrame::GeoFrame(GeoFrame&&) noexcept = default;
GeoFrame& GeoFrame::operator=(GeoFrame&&) noexcept = default;
GeoFrame::~GeoFrame() = default;

Result<GeoFrame> GeoFrame::from_origin(double lat_deg, double lon_deg, double height_m) {
  if (!std::isfinite(lat_deg) || !std::isfinite(lon_deg) || !std::isfinite(height_m) ||
      std::abs(lat_deg) > 90.0 || std::abs(lon_deg) > 180.0) {
    return make_error(ErrorCode::kInvalidInput,
                      "--origin: expected LAT,LON,ALT with a latitude in [-90, 90], a longitude "
                      "in [-180, 180] and a finite height (metres above the WGS84 ellipsoid)");
  }
  auto impl = std::make_unique<Impl>();
  impl->enu.emplace(lat_deg, lon_deg, height_m);
  impl->origin_height_m = height_m;
  return GeoFrame(std::move(impl), "WGS84", LocalFrame::kEnu,
                  "--origin " + format_number(lat_deg) + "," + format_number(lon_deg) + "," +
                      format_number(height_m) +
                      " (east-north-up; heights above the WGS84 "
                      "ellipsoid)");
}

Result<GeoFrame> GeoFrame::from_georeference(const Georeference& g) {
  auto impl = std::make_unique<Impl>();
  const std::string description = g.crs + ", local frame " + std::string(to_string(g.local_frame)) +
                                  ", heights in " + g.height_datum;
  if (g.local_frame == LocalFrame::kEnu) {
    const Vec3& o = g.origin_lat_lon_h;
    // LocalCartesian wants the origin's ellipsoidal height only for the curvature of the level
    // surface, which a datum offset of tens of metres changes by micrometres over a plan.
    impl->enu.emplace(o.x(), o.y(), o.z());
    impl->origin_height_m = o.z();
    return GeoFrame(std::move(impl), g.height_datum, LocalFrame::kEnu, description);
  }

  PJ* source = proj_create(impl->context, g.crs.c_str());
  if (source == nullptr) {
    return make_error(
        ErrorCode::kInvalidInput,
        "georeference.crs: PROJ does not know '" + g.crs + "' (" +
            proj_context_errno_string(impl->context, proj_context_errno(impl->context)) + ")");
  }
  // A compound CRS (EPSG:7415 = RD New + NAP height): only its horizontal part is converted; the
  // height stays in its own datum (see the header).
  PJ* horizontal = source;
  if (proj_get_type(source) == PJ_TYPE_COMPOUND_CRS) {
    horizontal = proj_crs_get_sub_crs(impl->context, source, 0);
    proj_destroy(source);
  }
  if (horizontal == nullptr || proj_get_type(horizontal) != PJ_TYPE_PROJECTED_CRS) {
    if (horizontal != nullptr) proj_destroy(horizontal);
    return make_error(
        ErrorCode::kInvalidInput,
        "georeference: local_frame crs needs a projected CRS (metres), '" + g.crs + "' is not one");
  }
  PJ* wgs84 = proj_create(impl->context, "EPSG:4326");
  PJ* transform =
      proj_create_crs_to_crs_from_pj(impl->context, horizontal, wgs84, nullptr, nullptr);
  proj_destroy(horizontal);
  proj_destroy(wgs84);
  if (transform == nullptr) {
    return make_error(
        ErrorCode::kInvalidInput,
        "georeference.crs: PROJ finds no transformation from '" + g.crs + "' to WGS84");
  }
  impl->crs_to_wgs84 = proj_normalize_for_visualization(impl->context, transform);
  proj_destroy(transform);
  if (impl->crs_to_wgs84 == nullptr) {
    return make_error(ErrorCode::kInternal, "PROJ cannot normalize the axis order of " + g.crs);
  }
  impl->origin_crs = g.origin_crs;
  GeoFrame frame(std::move(impl), g.height_datum, LocalFrame::kCrs, description);

  // The georeference states the origin twice; a plan whose two agree by less than a metre is
  // one whose every lat_lon can be trusted to be where the plan's positions are.
  const GeoPoint origin = frame.to_geodetic(Vec3::Zero());
  const double north_m = (origin.lat_deg - g.origin_lat_lon_h.x()) * kMetresPerDegreeLat;
  const double east_m = (origin.lon_deg - g.origin_lat_lon_h.y()) * kMetresPerDegreeLat *
                        std::cos(origin.lat_deg * kDegToRad);
  if (!std::isfinite(origin.lat_deg) || std::hypot(north_m, east_m) > kOriginAgreementM) {
    return make_error(
        ErrorCode::kInvalidInput,
        "georeference: origin_crs converts to lat/lon " + format_number(origin.lat_deg) + ", " +
            format_number(origin.lon_deg) + " with PROJ, but origin_lat_lon_h says " +
            format_number(g.origin_lat_lon_h.x()) + ", " + format_number(g.origin_lat_lon_h.y()) +
            " (" + format_number(std::hypot(north_m, east_m)) + " m apart; expected within 1 m)");
  }
  return frame;
}

GeoPoint GeoFrame::to_geodetic(const Vec3& local) const {
  GeoPoint point;
  if (frame_ == LocalFrame::kEnu) {
    double lat = 0.0, lon = 0.0, h = 0.0;
    impl_->enu->Reverse(local.x(), local.y(), local.z(), lat, lon, h);
    point = {lat, lon, h};
    return point;
  }
  const Vec3 crs = impl_->origin_crs + local;
  const PJ_COORD out = proj_trans(impl_->crs_to_wgs84, PJ_FWD, proj_coord(crs.x(), crs.y(), 0, 0));
  point.lon_deg = out.xy.x;
  point.lat_deg = out.xy.y;
  point.height_m = crs.z();
  return point;
}

Vec3 GeoFrame::to_local(const GeoPoint& point) const {
  if (frame_ == LocalFrame::kEnu) {
    double x = 0.0, y = 0.0, z = 0.0;
    impl_->enu->Forward(point.lat_deg, point.lon_deg, point.height_m, x, y, z);
    return {x, y, z};
  }
  const PJ_COORD out =
      proj_trans(impl_->crs_to_wgs84, PJ_INV, proj_coord(point.lon_deg, point.lat_deg, 0, 0));
  return Vec3(out.xy.x, out.xy.y, point.height_m) - impl_->origin_crs;
}

Result<double> GeoFrame::egm96_undulation_m(double lat_deg, double lon_deg) const {
  if (impl_->geoid == nullptr) return make_error(ErrorCode::kIo, impl_->geoid_error);
  const PJ_COORD out =
      proj_trans(impl_->geoid, PJ_FWD, proj_coord(lon_deg * kDegToRad, lat_deg * kDegToRad, 0, 0));
  if (!std::isfinite(out.xyz.z) || out.xyz.z == HUGE_VAL) {
    return make_error(
        ErrorCode::kInvalidInput,
        "the EGM96 grid has no value at " + format_number(lat_deg) + ", " + format_number(lon_deg));
  }
  return out.xyz.z;
}

Status GeoFrame::related_heights() const {
  if (datum_ != HeightDatum::kUnrelated) return Ok{};
  return make_error(ErrorCode::kInvalidInput,
                    "the plan's heights are in '" + datum_name_ +
                        "', which has no known relation to the WGS84 ellipsoid or to mean sea "
                        "level (corridor relates WGS84, EGM96, MSL and NAP); altitudes above home "
                        "(--altitude relative) still work");
}

Result<double> GeoFrame::ellipsoidal_height_m(const GeoPoint& point) const {
  if (auto related = related_heights(); !related) return related.error();
  if (datum_ == HeightDatum::kWgs84Ellipsoid) return point.height_m;
  auto n = egm96_undulation_m(point.lat_deg, point.lon_deg);
  if (!n) return n.error();
  return point.height_m + *n;
}

Result<double> GeoFrame::mean_sea_level_height_m(const GeoPoint& point) const {
  if (auto related = related_heights(); !related) return related.error();
  if (datum_ != HeightDatum::kWgs84Ellipsoid) return point.height_m;
  auto n = egm96_undulation_m(point.lat_deg, point.lon_deg);
  if (!n) return n.error();
  return point.height_m - *n;
}

const char* GeoFrame::mean_sea_level_datum() const {
  return datum_ == HeightDatum::kNap ? "NAP" : "EGM96";
}

}  // namespace corridor::mission
