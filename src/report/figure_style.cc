#include "figure_style.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "corridor/core/mode_descriptor.h"

namespace corridor {

Rgb navigation_colour(NavigationMode mode) {
  const std::array<std::uint8_t, 3>& rgb = descriptor(mode).colour;
  return {rgb[0], rgb[1], rgb[2]};
}

Rgb obstacle_top_colour(double fraction) {
  const double t = std::isfinite(fraction) ? std::clamp(fraction, 0.0, 1.0) : 1.0;
  const auto grey = std::uint8_t(std::lround(215.0 - 125.0 * t));
  return {grey, grey, grey};
}

namespace report_detail {
namespace {

// Fills the current path with `fill`, then strokes it solid in ink.
void fill_and_outline(cairo_t* cr, const Rgb& fill, double line_width_px) {
  set_colour(cr, fill);
  cairo_fill_preserve(cr);
  set_colour(cr, kInk);
  cairo_set_dash(cr, nullptr, 0, 0.0);
  cairo_set_line_width(cr, line_width_px);
  cairo_stroke(cr);
}

// Text with a white halo, readable over any layer.
void draw_label(cairo_t* cr, double x, double y, std::string_view text, double size_px,
                Align align = Align::kLeft) {
  const double offsets[][2] = {{-1, 0},  {1, 0}, {0, -1}, {0, 1},
                               {-1, -1}, {1, 1}, {-1, 1}, {1, -1}};
  set_colour(cr, palette::kBackground);
  for (const auto& o : offsets) draw_text(cr, x + o[0], y + o[1], text, size_px, align, true);
  set_colour(cr, kInk);
  draw_text(cr, x, y, text, size_px, align, true);
}

// A marker's label goes to its right, or to its left where the plot ends.
void draw_marker_label(cairo_t* cr, const ViewBox& box, const Vec2& p, std::string_view text) {
  constexpr double kSizePx = 12.0;
  constexpr double kGapPx = 11.0;
  const double width = text_width(cr, text, kSizePx, true);
  if (p.x() + kGapPx + width + 2.0 <= box.left_px + box.width_px) {
    draw_label(cr, p.x() + kGapPx, p.y() + 4.0, text, kSizePx);
  } else {
    draw_label(cr, p.x() - kGapPx, p.y() + 4.0, text, kSizePx, Align::kRight);
  }
}

}  // namespace

LatticeSpan lattice_span(const LatticeGeometry& g) {
  const Vec3 lo = g.origin - 0.5 * g.resolution;
  const Vec3 hi =
      g.position(NodeIndex{g.size.i - 1, g.size.j - 1, g.size.k - 1}) + 0.5 * g.resolution;
  return {lo.x(), hi.x(), lo.y(), hi.y(), lo.z(), hi.z()};
}

int highest_obstacle_layer(const OccupancyMap& map, int i, int j) {
  for (int k = map.geometry().size.k - 1; k >= 0; --k) {
    const Label label = map.label(NodeIndex{i, j, k});
    if (is_occupied(label) && label != Label::kGround) return k;
  }
  return -1;
}

Rgb obstacle_colour_of_layer(const LatticeGeometry& g, int k) {
  const double k_span = std::max(1, g.size.k - 1);
  return obstacle_top_colour(k / k_span);
}

View top_view(const ViewBox& box) {
  View view;
  view.box = box;
  view.projection(0, 0) = 1.0;
  view.projection(1, 1) = 1.0;
  return view;
}

View side_view(const ViewBox& box, const SideViewAxis& axis) {
  View view;
  view.box = box;
  view.projection(0, 0) = axis.direction.x();
  view.projection(0, 1) = axis.direction.y();
  view.projection(1, 2) = 1.0;
  view.offset = Vec2(-axis.direction.dot(axis.origin), 0.0);
  return view;
}

void clip_to(cairo_t* cr, const ViewBox& box) {
  cairo_rectangle(cr, box.left_px, box.top_px, box.width_px, box.height_px);
  cairo_clip(cr);
}

void set_line_style(cairo_t* cr, double width_px, bool dashed, double dash_phase_px) {
  cairo_set_line_width(cr, width_px);
  if (dashed) {
    const double dashes[] = {3.5 * width_px + 4.0, 2.0 * width_px + 3.0};
    cairo_set_dash(cr, dashes, 2, dash_phase_px);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
  } else {
    cairo_set_dash(cr, nullptr, 0, 0.0);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  }
}

void draw_start_marker(cairo_t* cr, const Vec2& p) {
  cairo_new_path(cr);
  cairo_arc(cr, p.x(), p.y(), 7.0, 0.0, 2.0 * std::numbers::pi);
  fill_and_outline(cr, palette::kBackground, 2.0);
  cairo_arc(cr, p.x(), p.y(), 2.8, 0.0, 2.0 * std::numbers::pi);
  cairo_fill(cr);
}

void draw_goal_marker(cairo_t* cr, const Vec2& p) {
  cairo_new_path(cr);
  cairo_rectangle(cr, p.x() - 6.5, p.y() - 6.5, 13.0, 13.0);
  fill_and_outline(cr, palette::kBackground, 2.0);
  cairo_rectangle(cr, p.x() - 2.5, p.y() - 2.5, 5.0, 5.0);
  cairo_fill(cr);
}

void draw_landmark_marker(cairo_t* cr, const Vec2& p) {
  cairo_new_path(cr);
  cairo_move_to(cr, p.x(), p.y() - 6.5);
  cairo_line_to(cr, p.x() + 6.0, p.y() + 4.5);
  cairo_line_to(cr, p.x() - 6.0, p.y() + 4.5);
  cairo_close_path(cr);
  fill_and_outline(cr, kLandmarkMarker, 1.2);
}

void draw_landmarks(cairo_t* cr, const View& view, const Scenario& scenario) {
  for (const Vec3& landmark : scenario.landmarks) draw_landmark_marker(cr, view.pixel(landmark));
}

void draw_endpoints(cairo_t* cr, const View& view, const Scenario& scenario, bool labelled) {
  const Vec2 start = view.pixel(scenario.start);
  const Vec2 goal = view.pixel(scenario.goal);
  draw_start_marker(cr, start);
  draw_goal_marker(cr, goal);
  if (labelled) {
    draw_marker_label(cr, view.box, start, "start");
    draw_marker_label(cr, view.box, goal, "goal");
  }
}

void draw_header(cairo_t* cr, const std::string& header, int width_px) {
  set_colour(cr, kInk);
  const double size = fitted_size(cr, header, 20.0, width_px - 32.0, true);
  draw_text(cr, 16.0, 29.0, header, size, Align::kLeft, true);
}

std::string metres(double value) { return format_tick(std::round(value * 10.0) / 10.0) + " m"; }

}  // namespace report_detail
}  // namespace corridor
