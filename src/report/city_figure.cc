#include "corridor/report/city_figure.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "corridor/problem/city_map.h"
#include "drawing.h"

namespace corridor::report {
namespace {

using report_detail::Align;
using report_detail::draw_text;
using report_detail::mix;
using report_detail::set_colour;

constexpr Rgb kLow{255, 240, 170};  // the lowest buildings
constexpr Rgb kHigh{170, 20, 20};   // the tallest
constexpr Rgb kOtherLow{200, 235, 190};
constexpr Rgb kOtherHigh{40, 120, 50};
constexpr Rgb kGroundLow{240, 240, 240};
constexpr Rgb kGroundHigh{165, 165, 165};
constexpr Rgb kOutline{20, 40, 140};
constexpr Rgb kNoFly{220, 0, 120};

std::string metres(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.0f m", v);
  return text;
}

// A surface whose outer ring has (nearly) no extent in plan view.
bool is_vertical(const city::CitySurface& s) {
  if (s.outer.size() < 3) return true;
  double twice_area = 0.0;
  for (std::size_t a = 0, b = s.outer.size() - 1; a < s.outer.size(); b = a++) {
    twice_area += s.outer[b].x() * s.outer[a].y() - s.outer[a].x() * s.outer[b].y();
  }
  return std::abs(twice_area) < 1e-6;
}

void ring_path(cairo_t* cr, const ViewBox& box, const std::vector<Vec3>& ring) {
  report_detail::append_polyline(cr, box, ring);
  cairo_close_path(cr);
}

void draw_outlines(cairo_t* cr, const ViewBox& box, const city::CityModel& model) {
  set_colour(cr, kOutline, 0.9);
  cairo_set_line_width(cr, 0.8);
  for (const city::CityObject& object : model.objects) {
    for (const city::CitySolid& solid : object.solids) {
      const bool has_ground = std::any_of(
          solid.surfaces.begin(), solid.surfaces.end(),
          [](const city::CitySurface& s) { return s.semantic == city::SurfaceSemantic::kGround; });
      for (const city::CitySurface& s : solid.surfaces) {
        if (has_ground ? s.semantic != city::SurfaceSemantic::kGround : is_vertical(s)) continue;
        ring_path(cr, box, s.outer);
        for (const std::vector<Vec3>& hole : s.inner) ring_path(cr, box, hole);
      }
    }
  }
  cairo_stroke(cr);
}

void draw_marker(cairo_t* cr, const ViewBox& box, const Vec3& p, const char* name) {
  const Vec2 px = box.to_pixel(p.x(), p.y());
  set_colour(cr, Rgb{0, 0, 0});
  cairo_arc(cr, px.x(), px.y(), 5.0, 0.0, 2.0 * M_PI);
  cairo_fill(cr);
  set_colour(cr, Rgb{255, 255, 255});
  cairo_arc(cr, px.x(), px.y(), 2.5, 0.0, 2.0 * M_PI);
  cairo_fill(cr);
  set_colour(cr, Rgb{0, 0, 0});
  draw_text(cr, px.x() + 8.0, px.y() - 6.0, name, 13.0, Align::kLeft, true);
}

std::string limit_text(const char* name, const HeightLimit& h, double origin_z,
                       const std::string& datum) {
  char text[96];
  if (h.above_ground) {
    std::snprintf(text, sizeof text, "%s %.0f m above ground", name, h.z);
  } else {
    std::snprintf(text, sizeof text, "%s %.1f m %s", name, h.z + origin_z, datum.c_str());
  }
  return text;
}

}  // namespace

Status render_city_figure(const PlanningSession& session, const std::string& png_path) {
  const Scenario& s = session.scenario();
  if (!s.city) {
    return make_error(ErrorCode::kInvalidInput,
                      s.source + ": --figure draws city maps (map.source); this scenario has none");
  }
  const CityMap& city = *s.city;
  const OccupancyMap map = build_occupancy_map(s, /*with_limits=*/false);
  const LatticeGeometry& g = map.geometry();

  // Per column: the highest obstacle node above its terrain, and its label.
  std::vector<double> height(g.column_count(), 0.0);
  std::vector<Label> top_label(g.column_count(), Label::kGround);
  double tallest = 1.0, terrain_lo = HUGE_VAL, terrain_hi = -HUGE_VAL;
  for (int j = 0; j < g.size.j; ++j) {
    for (int i = 0; i < g.size.i; ++i) {
      const double terrain = map.terrain_elevation(i, j);
      const double t = std::isfinite(terrain) ? terrain : g.origin.z();
      terrain_lo = std::min(terrain_lo, t);
      terrain_hi = std::max(terrain_hi, t);
      for (int k = g.size.k - 1; k >= 0; --k) {
        const Label l = map.label(g.id({i, j, k}));
        if (l != Label::kBuilding && l != Label::kOther) continue;
        const std::size_t c = g.column(i, j);
        height[c] = g.origin.z() + k * g.resolution.z() - t;
        top_label[c] = l;
        tallest = std::max(tallest, height[c]);
        break;
      }
    }
  }

  const double width_m = (g.size.i - 1) * g.resolution.x() + g.resolution.x();
  const double depth_m = (g.size.j - 1) * g.resolution.y() + g.resolution.y();
  const double scale = std::min(1100.0 / width_m, 800.0 / depth_m);
  ViewBox box;
  box.left_px = 70.0;
  box.top_px = 70.0;
  box.width_px = width_m * scale;
  box.height_px = depth_m * scale;
  box.h_min_m = g.origin.x() - 0.5 * g.resolution.x();
  box.h_max_m = box.h_min_m + width_m;
  box.v_min_m = g.origin.y() - 0.5 * g.resolution.y();
  box.v_max_m = box.v_min_m + depth_m;
  const int legend_px = 190;
  Result<report_detail::Canvas> canvas = report_detail::make_canvas(
      int(box.left_px + box.width_px) + legend_px, int(box.top_px + box.height_px) + 70);
  if (!canvas) return canvas.error();
  cairo_t* cr = canvas->cr();

  report_detail::Raster raster(g.size.i, g.size.j);
  for (int j = 0; j < g.size.j; ++j) {
    for (int i = 0; i < g.size.i; ++i) {
      const std::size_t c = g.column(i, j);
      const double terrain = map.terrain_elevation(i, j);
      const double t = std::isfinite(terrain) ? terrain : g.origin.z();
      Rgb colour;
      if (top_label[c] == Label::kBuilding) {
        colour = mix(kLow, kHigh, std::sqrt(std::clamp(height[c] / tallest, 0.0, 1.0)));
      } else if (top_label[c] == Label::kOther) {
        colour = mix(kOtherLow, kOtherHigh, std::clamp(height[c] / tallest, 0.0, 1.0));
      } else {
        // Terrain differences below 0.5 m are not shown (an ENU frame's curvature drop alone
        // is millimetres).
        const double span = std::max(terrain_hi - terrain_lo, 0.5);
        colour = mix(kGroundLow, kGroundHigh, (t - terrain_lo) / span);
      }
      raster.set(i, g.size.j - 1 - j, colour);
    }
  }
  raster.draw(cr, box);
  cairo_save(cr);
  cairo_rectangle(cr, box.left_px, box.top_px, box.width_px, box.height_px);
  cairo_clip(cr);
  draw_outlines(cr, box, city.model);
  set_colour(cr, kNoFly);
  cairo_set_line_width(cr, 2.0);
  for (const NoFlyZone& zone : s.limits.no_fly) {
    for (std::size_t a = 0; a < zone.polygon.size(); ++a) {
      const Vec2 p = box.to_pixel(zone.polygon[a].x(), zone.polygon[a].y());
      if (a == 0) {
        cairo_move_to(cr, p.x(), p.y());
      } else {
        cairo_line_to(cr, p.x(), p.y());
      }
    }
    cairo_close_path(cr);
    cairo_stroke_preserve(cr);
    set_colour(cr, kNoFly, 0.15);
    cairo_fill(cr);
    set_colour(cr, kNoFly);
  }
  draw_marker(cr, box, s.start, "start");
  draw_marker(cr, box, s.goal, "goal");
  cairo_restore(cr);
  report_detail::draw_axes(cr, box, "x (m, local)", "y (m, local)");

  // Title: what was read, where it is.
  set_colour(cr, Rgb{0, 0, 0});
  std::string title = s.name + ": " + city.format + " " + city.model.version + ", " +
                      std::to_string(city.model.objects.size()) + " objects, voxelized at " +
                      report_detail::format_tick(g.resolution.x()) + " x " +
                      report_detail::format_tick(g.resolution.y()) + " x " +
                      report_detail::format_tick(g.resolution.z()) + " m";
  draw_text(cr, box.left_px, 26.0, title, 16.0, Align::kLeft, true);
  std::string where;
  if (s.georeference) {
    const Georeference& geo = *s.georeference;
    char text[256];
    std::snprintf(text, sizeof text,
                  "%s, local frame %s, origin (%.2f, %.2f, %.2f) = %.6f N %.6f E, heights %s",
                  geo.crs.c_str(), std::string(to_string(geo.local_frame)).c_str(),
                  geo.origin_crs.x(), geo.origin_crs.y(), geo.origin_crs.z(),
                  geo.origin_lat_lon_h.x(), geo.origin_lat_lon_h.y(), geo.height_datum.c_str());
    where = text;
  } else {
    where = "not georeferenced (local coordinates of the source)";
  }
  const double origin_z = s.georeference ? s.georeference->origin_crs.z() : 0.0;
  if (s.limits.ceiling)
    where += "; " + limit_text("ceiling", *s.limits.ceiling, origin_z, city.height_datum);
  if (s.limits.floor)
    where += "; " + limit_text("floor", *s.limits.floor, origin_z, city.height_datum);
  draw_text(cr, box.left_px, 48.0, where, 12.0);

  // Legend: the height ramp and the line styles.
  const double lx = box.left_px + box.width_px + 30.0;
  double ly = box.top_px + 10.0;
  draw_text(cr, lx, ly, "top of obstacles", 12.0, Align::kLeft, true);
  draw_text(cr, lx, ly + 15.0, "above the ground", 12.0, Align::kLeft, true);
  ly += 28.0;
  const double bar_h = 200.0;
  for (int p = 0; p < int(bar_h); ++p) {
    const double f = 1.0 - p / bar_h;
    set_colour(cr, mix(kLow, kHigh, std::sqrt(f)));
    cairo_rectangle(cr, lx, ly + p, 22.0, 1.0);
    cairo_fill(cr);
  }
  set_colour(cr, Rgb{0, 0, 0});
  for (int t = 0; t <= 4; ++t) {
    const double f = t / 4.0;
    draw_text(cr, lx + 30.0, ly + (1.0 - std::sqrt(f)) * bar_h + 4.0, metres(f * tallest), 11.0);
  }
  ly += bar_h + 30.0;
  auto swatch = [&](const Rgb& c, const char* text) {
    set_colour(cr, c);
    cairo_rectangle(cr, lx, ly - 10.0, 22.0, 12.0);
    cairo_fill(cr);
    set_colour(cr, Rgb{0, 0, 0});
    draw_text(cr, lx + 30.0, ly, text, 11.0);
    ly += 20.0;
  };
  swatch(mix(kOtherLow, kOtherHigh, 0.5), "other obstacle");
  swatch(kGroundLow, "ground (low)");
  swatch(kGroundHigh, "ground (high)");
  set_colour(cr, kOutline);
  cairo_set_line_width(cr, 1.5);
  cairo_move_to(cr, lx, ly - 4.0);
  cairo_line_to(cr, lx + 22.0, ly - 4.0);
  cairo_stroke(cr);
  set_colour(cr, Rgb{0, 0, 0});
  draw_text(cr, lx + 30.0, ly, "source outline", 11.0);
  ly += 20.0;
  if (!s.limits.no_fly.empty()) {
    set_colour(cr, kNoFly);
    cairo_rectangle(cr, lx, ly - 10.0, 22.0, 12.0);
    cairo_stroke(cr);
    set_colour(cr, Rgb{0, 0, 0});
    draw_text(cr, lx + 30.0, ly, "no-fly zone", 11.0);
  }
  return report_detail::write_png(*canvas, png_path);
}

}  // namespace corridor::report
