#include "corridor/geo/geo_frame.h"

#include <GeographicLib/LocalCartesian.hpp>
#include <cmath>

namespace corridor::geo {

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
  if (!enu_) return crs_->to_lat_lon((georeference_.origin_crs + p_local).head<2>());
  double lat = 0.0, lon = 0.0, h = 0.0;
  enu_->cartesian.Reverse(p_local.x(), p_local.y(), p_local.z(), lat, lon, h);
  return Vec2(lat, lon);
}

}  // namespace corridor::geo
