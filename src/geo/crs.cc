#include "corridor/geo/crs.h"

#include <proj.h>

#include <cmath>
#include <mutex>
#include <optional>
#include <string_view>

namespace corridor::geo {
namespace {

// Owning handles: PROJ objects are freed with proj_destroy, the context last.
struct PjDeleter {
  void operator()(PJ* p) const { proj_destroy(p); }
};
using PjPtr = std::unique_ptr<PJ, PjDeleter>;
struct ContextDeleter {
  void operator()(PJ_CONTEXT* c) const { proj_context_destroy(c); }
};
using ContextPtr = std::unique_ptr<PJ_CONTEXT, ContextDeleter>;

std::string proj_error(PJ_CONTEXT* ctx) {
  const int code = proj_context_errno(ctx);
  if (code == 0) return "no reason given";
  const char* text = proj_context_errno_string(ctx, code);
  return text != nullptr ? std::string(text) : "error " + std::to_string(code);
}

bool is_horizontal_type(PJ_TYPE type) {
  return type == PJ_TYPE_PROJECTED_CRS || type == PJ_TYPE_GEOGRAPHIC_2D_CRS ||
         type == PJ_TYPE_GEOGRAPHIC_3D_CRS;
}

// "NAP height" -> "NAP", "EGM96 height" -> "EGM96": the short name the plan files use.
std::string short_vertical_name(std::string name) {
  constexpr std::string_view kSuffix = " height";
  if (name.size() > kSuffix.size() &&
      std::string_view(name).substr(name.size() - kSuffix.size()) == kSuffix) {
    name.resize(name.size() - kSuffix.size());
  }
  return name;
}

Error invalid(const std::string& message) { return make_error(ErrorCode::kInvalidInput, message); }

}  // namespace

struct CrsConverter::Impl {
  ContextPtr context;
  PjPtr source;          // the CRS as given
  PjPtr horizontal;      // its horizontal part (the CRS itself when it is 2D)
  PjPtr to_wgs84;        // horizontal -> EPSG:4326, normalised to (x/lon, y/lat) on both sides
  PjPtr to_ellipsoidal;  // source -> EPSG:4979 (lon, lat, h); null when there is no real one
  std::string no_ellipsoidal_reason;
  bool ellipsoidal_searched = false;  // to_ellipsoidal is looked for on first use
  CrsInfo info;
  mutable std::mutex mutex;  // PROJ contexts are not thread-safe
};

void CrsConverter::prepare_ellipsoidal() const {
  Impl& impl = *impl_;
  if (impl.ellipsoidal_searched) return;
  impl.ellipsoidal_searched = true;
  PJ_CONTEXT* ctx = impl.context.get();
  const std::string quoted = "'" + impl.info.name + "'";
  if (!impl.info.has_vertical) {
    impl.no_ellipsoidal_reason = "CRS " + quoted + " has no vertical datum";
  } else {
    PjPtr wgs84_3d(proj_create(ctx, "EPSG:4979"));
    PJ_OPERATION_FACTORY_CONTEXT* factory = proj_create_operation_factory_context(ctx, nullptr);
    proj_operation_factory_context_set_grid_availability_use(
        ctx, factory, PROJ_GRID_AVAILABILITY_DISCARD_OPERATION_IF_MISSING_GRID);
    proj_operation_factory_context_set_spatial_criterion(
        ctx, factory, PROJ_SPATIAL_CRITERION_PARTIAL_INTERSECTION);
    PJ_OBJ_LIST* ops = proj_create_operations(ctx, impl.source.get(), wgs84_3d.get(), factory);
    const int count = ops != nullptr ? proj_list_get_count(ops) : 0;
    for (int i = 0; i < count && !impl.to_ellipsoidal; ++i) {
      PjPtr op(proj_list_get(ctx, ops, i));
      if (!op || proj_coordoperation_has_ballpark_transformation(ctx, op.get()) != 0) continue;
      impl.to_ellipsoidal.reset(proj_normalize_for_visualization(ctx, op.get()));
    }
    if (ops != nullptr) proj_list_destroy(ops);
    proj_operation_factory_context_destroy(factory);
    if (!impl.to_ellipsoidal) {
      impl.no_ellipsoidal_reason =
          "PROJ has no transformation from " + impl.info.vertical_datum +
          " heights to WGS84 ellipsoidal heights here (its geoid grid is not installed, e.g. "
          "nl_nsgi_nlgeo2018.tif for NAP; PROJ would keep the height unchanged, tens of metres "
          "wrong), so heights stay in " +
          impl.info.vertical_datum;
    }
  }
}

CrsConverter::CrsConverter(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
CrsConverter::CrsConverter(CrsConverter&&) noexcept = default;
CrsConverter& CrsConverter::operator=(CrsConverter&&) noexcept = default;
CrsConverter::~CrsConverter() = default;

const CrsInfo& CrsConverter::info() const { return impl_->info; }

Result<CrsConverter> CrsConverter::create(const std::string& crs) {
  auto impl = std::make_unique<Impl>();
  impl->context.reset(proj_context_create());
  if (!impl->context) return make_error(ErrorCode::kInternal, "cannot create a PROJ context");
  PJ_CONTEXT* ctx = impl->context.get();
  proj_log_level(ctx, PJ_LOG_NONE);  // errors are reported through Result, not PROJ's stderr
  const std::string quoted = "'" + crs + "'";
  const std::string examples =
      "expected a CRS PROJ knows, e.g. EPSG:7415 (RD New + NAP), EPSG:28992 (RD New), "
      "EPSG:32632 (UTM zone 32N), EPSG:2056 (LV95) or EPSG:4326 (WGS84)";
  if (crs.empty()) return invalid("empty CRS name: " + examples);

  impl->source.reset(proj_create(ctx, crs.c_str()));
  if (!impl->source) {
    return invalid("unknown CRS " + quoted + " (PROJ: " + proj_error(ctx) + "): " + examples);
  }
  const PJ_TYPE type = proj_get_type(impl->source.get());
  if (type == PJ_TYPE_COMPOUND_CRS) {
    impl->horizontal.reset(proj_crs_get_sub_crs(ctx, impl->source.get(), 0));
    PjPtr vertical(proj_crs_get_sub_crs(ctx, impl->source.get(), 1));
    if (!impl->horizontal || !vertical ||
        !is_horizontal_type(proj_get_type(impl->horizontal.get()))) {
      return invalid("CRS " + quoted + " is a compound CRS without a projected or geographic " +
                     "horizontal part: " + examples);
    }
    impl->info.has_vertical = true;
    const char* name = proj_get_name(vertical.get());
    impl->info.vertical_datum = short_vertical_name(name != nullptr ? name : "");
  } else if (is_horizontal_type(type)) {
    impl->horizontal.reset(proj_clone(ctx, impl->source.get()));
    if (type == PJ_TYPE_GEOGRAPHIC_3D_CRS) {
      impl->info.has_vertical = true;
      impl->info.vertical_datum = "WGS84 ellipsoid";
    }
  } else {
    return invalid("CRS " + quoted + " is not a projected or geographic CRS (a map needs " +
                   "horizontal coordinates): " + examples);
  }
  const PJ_TYPE horizontal_type = proj_get_type(impl->horizontal.get());
  impl->info.name = crs;
  const char* proj_name = proj_get_name(impl->source.get());
  impl->info.proj_name = proj_name != nullptr ? proj_name : crs;
  impl->info.geographic = horizontal_type != PJ_TYPE_PROJECTED_CRS;

  // A projected local frame is the CRS's own axes in metres: refuse feet and the like.
  if (!impl->info.geographic) {
    PjPtr cs(proj_crs_get_coordinate_system(ctx, impl->horizontal.get()));
    double to_metres = 0.0;
    if (!cs ||
        proj_cs_get_axis_info(ctx, cs.get(), 0, nullptr, nullptr, nullptr, &to_metres, nullptr,
                              nullptr, nullptr) == 0 ||
        std::abs(to_metres - 1.0) > 1e-12) {
      return invalid("CRS " + quoted + " does not have metre axes (unit factor " +
                     std::to_string(to_metres) + "): the planner's lattice is in metres; " +
                     examples);
    }
  }

  // Horizontal conversion to WGS84, longitude first on both sides (always_xy).
  PjPtr raw(proj_create_crs_to_crs_from_pj(
      ctx, impl->horizontal.get(), PjPtr(proj_create(ctx, "EPSG:4326")).get(), nullptr, nullptr));
  if (!raw) {
    return invalid("PROJ cannot convert CRS " + quoted + " to WGS84 (" + proj_error(ctx) + ")");
  }
  impl->to_wgs84.reset(proj_normalize_for_visualization(ctx, raw.get()));
  if (!impl->to_wgs84) {
    return invalid("PROJ cannot convert CRS " + quoted + " to WGS84 (" + proj_error(ctx) + ")");
  }

  return CrsConverter(std::move(impl));
}

// One horizontal conversion through `to_wgs84` (forward: CRS -> lon/lat; else back); nullopt
// with PROJ's reason in `problem` when the point cannot be converted.
std::optional<Vec2> CrsConverter::horizontal(const Vec2& in, bool forward,
                                             std::string& problem) const {
  const std::lock_guard lock(impl_->mutex);
  proj_errno_reset(impl_->to_wgs84.get());
  const PJ_COORD out = proj_trans(impl_->to_wgs84.get(), forward ? PJ_FWD : PJ_INV,
                                  proj_coord(in.x(), in.y(), 0.0, 0.0));
  if (!std::isfinite(out.xy.x) || !std::isfinite(out.xy.y) || out.xy.x == HUGE_VAL) {
    problem = proj_error(impl_->context.get());
    return std::nullopt;
  }
  return Vec2(out.xy.x, out.xy.y);
}

Result<Vec2> CrsConverter::to_lat_lon(const Vec2& xy_crs) const {
  if (!xy_crs.allFinite()) return invalid("cannot convert a non-finite coordinate to WGS84");
  std::string problem;
  const std::optional<Vec2> lon_lat = horizontal(xy_crs, true, problem);
  if (!lon_lat) {
    return invalid("cannot convert (" + std::to_string(xy_crs.x()) + ", " +
                   std::to_string(xy_crs.y()) + ") in " + impl_->info.name + " to WGS84 (" +
                   problem + ")");
  }
  return Vec2(lon_lat->y(), lon_lat->x());
}

Result<Vec2> CrsConverter::from_lat_lon(const Vec2& lat_lon_deg) const {
  const std::string where = "latitude " + std::to_string(lat_lon_deg.x()) + ", longitude " +
                            std::to_string(lat_lon_deg.y());
  if (!lat_lon_deg.allFinite() || std::abs(lat_lon_deg.x()) > 90.0 ||
      std::abs(lat_lon_deg.y()) > 180.0) {
    return invalid(where +
                   " is not a WGS84 position (latitude in [-90, 90], longitude in [-180, 180])");
  }
  std::string problem;
  const std::optional<Vec2> xy = horizontal({lat_lon_deg.y(), lat_lon_deg.x()}, false, problem);
  if (!xy)
    return invalid("cannot convert " + where + " to " + impl_->info.name + " (" + problem + ")");
  return *xy;
}

Result<double> CrsConverter::ellipsoidal_height(const Vec3& xyz_crs) const {
  const std::lock_guard lock(impl_->mutex);
  prepare_ellipsoidal();
  if (!impl_->to_ellipsoidal) return invalid(impl_->no_ellipsoidal_reason);
  PJ_COORD in = proj_coord(xyz_crs.x(), xyz_crs.y(), xyz_crs.z(), 0.0);
  const PJ_COORD out = proj_trans(impl_->to_ellipsoidal.get(), PJ_FWD, in);
  if (!std::isfinite(out.xyz.z) || out.xyz.z == HUGE_VAL) {
    return invalid("cannot convert the height of (" + std::to_string(xyz_crs.x()) + ", " +
                   std::to_string(xyz_crs.y()) + ") in " + impl_->info.name +
                   " to a WGS84 ellipsoidal height (" + proj_error(impl_->context.get()) + ")");
  }
  return out.xyz.z;
}

}  // namespace corridor::geo
