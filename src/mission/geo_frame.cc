#include "corridor/mission/geo_frame.h"

#include <proj.h>

#include <cmath>
#include <cstdio>
#include <utility>

namespace corridor::mission {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegToRad = kPi / 180.0;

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

// The EGM96 geoid through PROJ: (lon, lat) radians, orthometric z -> ellipsoidal z (+N).
struct GeoFrame::Geoid {
  PJ_CONTEXT* context = nullptr;
  PJ* transform = nullptr;
  std::string error;

  Geoid() : context(proj_context_create()) {
    // The geoid pipeline names its grid, so a missing grid fails here instead of PROJ silently
    // choosing a "ballpark" transformation that keeps the height unchanged.
    transform = proj_create(context, "+proj=vgridshift +grids=egm96_15.gtx +multiplier=1");
    if (transform == nullptr) {
      error = std::string("the EGM96 geoid grid egm96_15.gtx cannot be opened (") +
              proj_context_errno_string(context, proj_context_errno(context)) +
              "; Debian package proj-data)";
    }
  }
  ~Geoid() {
    if (transform != nullptr) proj_destroy(transform);
    proj_context_destroy(context);
  }
  Geoid(const Geoid&) = delete;
  Geoid& operator=(const Geoid&) = delete;
};

GeoFrame::GeoFrame(geo::GeoFrame frame, std::string datum_name, std::string description)
    : frame_(std::move(frame)),
      geoid_(std::make_unique<Geoid>()),
      datum_(parse_height_datum(datum_name)),
      datum_name_(std::move(datum_name)),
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
  Result<geo::GeoFrame> frame = geo::GeoFrame::enu_at(lat_deg, lon_deg, height_m, "WGS84");
  if (!frame) return frame.error();
  return GeoFrame(std::move(*frame), "WGS84",
                  "--origin " + format_number(lat_deg) + "," + format_number(lon_deg) + "," +
                      format_number(height_m) +
                      " (east-north-up; heights above the WGS84 "
                      "ellipsoid)");
}

Result<GeoFrame> GeoFrame::from_georeference(const Georeference& g) {
  Result<geo::GeoFrame> frame = geo::GeoFrame::from_georeference(g);
  if (!frame) return frame.error();
  return GeoFrame(std::move(*frame), g.height_datum,
                  g.crs + ", local frame " + std::string(to_string(g.local_frame)) +
                      ", heights in " + g.height_datum);
}

GeoPoint GeoFrame::to_geodetic(const Vec3& local) const {
  // Outside the CRS's domain: not-a-number degrees, which the callers name (mission.cc).
  const Result<Vec3> p = frame_.local_to_lat_lon_h(local);
  if (!p) return {NAN, NAN, NAN};
  return {p->x(), p->y(), p->z()};
}

Vec3 GeoFrame::to_local(const GeoPoint& point) const {
  const Result<Vec3> p =
      frame_.lat_lon_to_local(Vec2(point.lat_deg, point.lon_deg), point.height_m);
  return p ? *p : Vec3::Constant(NAN);
}

Result<double> GeoFrame::egm96_undulation_m(double lat_deg, double lon_deg) const {
  if (geoid_->transform == nullptr) return make_error(ErrorCode::kIo, geoid_->error);
  const PJ_COORD out = proj_trans(geoid_->transform, PJ_FWD,
                                  proj_coord(lon_deg * kDegToRad, lat_deg * kDegToRad, 0, 0));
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
