#include "corridor/geo/geo_frame.h"

#include <GeographicLib/LocalCartesian.hpp>
#include <cmath>
#include <cstdio>
#include <numbers>

namespace corridor::geo {
namespace {

// A georeference whose origin_crs and origin_lat_lon_h disagree by more than this is refused.
constexpr double kOriginAgreementM = 1.0;
constexpr double kMetresPerDegreeLat = 111320.0;

std::string format_number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.10g", v);
  return text;
}

}  // namespace

struct GeoFrame::Enu {
  GeographicLib::LocalCartesian cartesian;
};

Result<GeoFrame> GeoFrame::create(std::shared_ptr<const CrsConverter> crs, const Vec3& origin_crs,
                                  std::string height_datum) {
  if (!origin_crs.allFinite()) {
    return make_error(ErrorCode::kInvalidInput, "the local origin is not a finite coordinate");
  }
  GeoFrame frame;
  const Result<Vec2> lat_lon = crs->to_lat_lon(origin_crs.head<2>());
  if (!lat_lon) return lat_lon.error();
  frame.georeference_.crs = crs->info().name;
  frame.georeference_.origin_crs = origin_crs;
  frame.georeference_.origin_lat_lon_h = Vec3(lat_lon->x(), lat_lon->y(), origin_crs.z());
  frame.georeference_.height_datum = std::move(height_datum);
  frame.georeference_.local_frame = crs->info().geographic ? LocalFrame::kEnu : LocalFrame::kCrs;
  if (crs->info().geographic) {
    frame.enu_ = std::make_shared<const Enu>(
        Enu{GeographicLib::LocalCartesian(lat_lon->x(), lat_lon->y(), origin_crs.z())});
  }
  frame.crs_ = std::move(crs);
  return frame;
}

Result<GeoFrame> GeoFrame::from_georeference(const Georeference& g) {
  Result<CrsConverter> crs = CrsConverter::create(g.crs);
  if (!crs) return make_error(crs.error().code, "georeference.crs: " + crs.error().message);
  if (g.local_frame == LocalFrame::kCrs && crs->info().geographic) {
    return make_error(
        ErrorCode::kInvalidInput,
        "georeference: local_frame crs needs a projected CRS (metres), '" + g.crs + "' is not one");
  }
  GeoFrame frame;
  frame.georeference_ = g;
  frame.crs_ = std::make_shared<const CrsConverter>(std::move(*crs));
  if (g.local_frame == LocalFrame::kEnu) {
    // LocalCartesian wants the origin's ellipsoidal height only for the curvature of the level
    // surface, which a datum offset of tens of metres changes by micrometres over a plan.
    const Vec3& o = g.origin_lat_lon_h;
    frame.enu_ =
        std::make_shared<const Enu>(Enu{GeographicLib::LocalCartesian(o.x(), o.y(), o.z())});
    return frame;
  }
  // The georeference states the origin twice; a plan whose two agree by less than a metre is
  // one whose every lat_lon can be trusted to be where the plan's positions are.
  const Result<Vec2> origin = frame.crs_->to_lat_lon(g.origin_crs.head<2>());
  const double lat = origin ? origin->x() : NAN;
  const double lon = origin ? origin->y() : NAN;
  const double north_m = (lat - g.origin_lat_lon_h.x()) * kMetresPerDegreeLat;
  const double east_m = (lon - g.origin_lat_lon_h.y()) * kMetresPerDegreeLat *
                        std::cos(lat * std::numbers::pi / 180.0);
  if (!std::isfinite(lat) || std::hypot(north_m, east_m) > kOriginAgreementM) {
    return make_error(
        ErrorCode::kInvalidInput,
        "georeference: origin_crs converts to lat/lon " + format_number(lat) + ", " +
            format_number(lon) + " with PROJ, but origin_lat_lon_h says " +
            format_number(g.origin_lat_lon_h.x()) + ", " + format_number(g.origin_lat_lon_h.y()) +
            " (" + format_number(std::hypot(north_m, east_m)) + " m apart; expected within 1 m)");
  }
  return frame;
}

Result<GeoFrame> GeoFrame::enu_at(double lat_deg, double lon_deg, double height,
                                  std::string height_datum) {
  Georeference g;
  g.crs = "EPSG:4326";
  g.origin_crs = Vec3(lon_deg, lat_deg, height);
  g.origin_lat_lon_h = Vec3(lat_deg, lon_deg, height);
  g.height_datum = std::move(height_datum);
  g.local_frame = LocalFrame::kEnu;
  return from_georeference(g);
}

Result<Vec3> GeoFrame::crs_to_local(const Vec3& p_crs) const {
  if (!enu_) return Vec3(p_crs - georeference_.origin_crs);
  const Result<Vec2> lat_lon = crs_->to_lat_lon(p_crs.head<2>());
  if (!lat_lon) return lat_lon.error();
  return lat_lon_to_local(*lat_lon, p_crs.z());
}

Result<Vec3> GeoFrame::local_to_crs(const Vec3& p_local) const {
  if (!enu_) return Vec3(georeference_.origin_crs + p_local);
  double lat = 0.0, lon = 0.0, h = 0.0;
  enu_->cartesian.Reverse(p_local.x(), p_local.y(), p_local.z(), lat, lon, h);
  const Result<Vec2> xy = crs_->from_lat_lon(Vec2(lat, lon));
  if (!xy) return xy.error();
  return Vec3(xy->x(), xy->y(), h);
}

Result<Vec3> GeoFrame::lat_lon_to_local(const Vec2& lat_lon_deg, double height) const {
  if (!enu_) {
    const Result<Vec2> xy = crs_->from_lat_lon(lat_lon_deg);
    if (!xy) return xy.error();
    return Vec3(Vec3(xy->x(), xy->y(), height) - georeference_.origin_crs);
  }
  if (!lat_lon_deg.allFinite() || std::abs(lat_lon_deg.x()) > 90.0 ||
      std::abs(lat_lon_deg.y()) > 180.0 || !std::isfinite(height)) {
    return make_error(ErrorCode::kInvalidInput,
                      "not a WGS84 position: latitude " + std::to_string(lat_lon_deg.x()) +
                          ", longitude " + std::to_string(lat_lon_deg.y()));
  }
  Vec3 local;
  enu_->cartesian.Forward(lat_lon_deg.x(), lat_lon_deg.y(), height, local.x(), local.y(),
                          local.z());
  return local;
}

Result<Vec2> GeoFrame::local_to_lat_lon(const Vec3& p_local) const {
  const Result<Vec3> lat_lon_h = local_to_lat_lon_h(p_local);
  if (!lat_lon_h) return lat_lon_h.error();
  return Vec2(lat_lon_h->head<2>());
}

Result<Vec3> GeoFrame::local_to_lat_lon_h(const Vec3& p_local) const {
  if (!enu_) {
    const Vec3 p_crs = georeference_.origin_crs + p_local;
    const Result<Vec2> lat_lon = crs_->to_lat_lon(p_crs.head<2>());
    if (!lat_lon) return lat_lon.error();
    return Vec3(lat_lon->x(), lat_lon->y(), p_crs.z());
  }
  double lat = 0.0, lon = 0.0, h = 0.0;
  enu_->cartesian.Reverse(p_local.x(), p_local.y(), p_local.z(), lat, lon, h);
  return Vec3(lat, lon, h);
}

}  // namespace corridor::geo
