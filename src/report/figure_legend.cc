#include "figure_legend.h"

#include <algorithm>
#include <numbers>

namespace corridor::report_detail {
namespace {

int legend_columns(double width_px) {
  return std::max(1, int((width_px - 2.0 * kLegendPaddingPx) / kLegendColumnPx));
}

void draw_swatch(cairo_t* cr, const LegendItem& item, double x, double y_mid) {
  constexpr double kWidth = 38.0;
  cairo_save(cr);
  cairo_new_path(cr);
  switch (item.kind) {
    case Swatch::kLine:
      set_colour(cr, item.colour);
      set_line_style(cr, item.line_width, item.dashed);
      cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
      cairo_move_to(cr, x, y_mid);
      cairo_line_to(cr, x + kWidth, y_mid);
      cairo_stroke(cr);
      break;
    case Swatch::kFill:
      cairo_rectangle(cr, x, y_mid - 7.0, kWidth, 14.0);
      set_colour(cr, item.colour, item.alpha);
      cairo_fill_preserve(cr);
      set_colour(cr, kMutedInk);
      cairo_set_line_width(cr, 0.8);
      cairo_stroke(cr);
      break;
    case Swatch::kOutline:
      cairo_rectangle(cr, x, y_mid - 7.0, kWidth, 14.0);
      set_colour(cr, palette::kCorridorFill, palette::kCorridorAlpha);
      cairo_fill_preserve(cr);
      set_colour(cr, item.colour);
      cairo_set_line_width(cr, kOutlinePx);
      cairo_stroke(cr);
      break;
    case Swatch::kRamp: {
      constexpr int kSteps = 8;
      for (int s = 0; s < kSteps; ++s) {
        cairo_rectangle(cr, x + kWidth * s / kSteps, y_mid - 7.0, kWidth / kSteps + 0.5, 14.0);
        set_colour(cr, obstacle_top_colour(double(s) / (kSteps - 1)));
        cairo_fill(cr);
      }
      break;
    }
    case Swatch::kStart:
      draw_start_marker(cr, Vec2(x + kWidth / 2.0, y_mid));
      break;
    case Swatch::kGoal:
      draw_goal_marker(cr, Vec2(x + kWidth / 2.0, y_mid));
      break;
    case Swatch::kLandmark:
      draw_landmark_marker(cr, Vec2(x + kWidth / 2.0, y_mid));
      break;
    case Swatch::kWaypoint:
      set_colour(cr, Rgb{110, 110, 110});
      set_line_style(cr, kThickLinePx, false);
      cairo_move_to(cr, x, y_mid);
      cairo_line_to(cr, x + kWidth, y_mid);
      cairo_stroke(cr);
      cairo_set_line_width(cr, 1.2);
      cairo_arc(cr, x + kWidth / 2.0, y_mid, 2.8, 0.0, 2.0 * std::numbers::pi);
      set_colour(cr, palette::kBackground);
      cairo_fill_preserve(cr);
      set_colour(cr, kInk);
      cairo_stroke(cr);
      break;
  }
  cairo_restore(cr);
}

}  // namespace

int legend_rows(int items, double width_px) {
  const int columns = legend_columns(width_px);
  return (items + columns - 1) / columns;
}

double legend_height(int items, double width_px) {
  return 2.0 * kLegendPaddingPx + legend_rows(items, width_px) * kLegendRowPx;
}

void draw_legend(cairo_t* cr, const std::vector<LegendItem>& items, double top, double width) {
  const int columns = legend_columns(width);
  const int rows = legend_rows(int(items.size()), width);
  set_colour(cr, kMutedInk);
  cairo_set_line_width(cr, 1.0);
  cairo_move_to(cr, kLegendPaddingPx, top);
  cairo_line_to(cr, width - kLegendPaddingPx, top);
  cairo_stroke(cr);
  for (std::size_t n = 0; n < items.size(); ++n) {
    const int column = int(n) / rows;
    const int row = int(n) % rows;
    if (column >= columns) break;
    const double x = kLegendPaddingPx + column * kLegendColumnPx;
    const double y_mid = top + kLegendPaddingPx + row * kLegendRowPx + kLegendRowPx / 2.0;
    draw_swatch(cr, items[n], x, y_mid);
    set_colour(cr, kInk);
    draw_text(cr, x + 48.0, y_mid + 4.5, items[n].label, 12.5);
  }
}

}  // namespace corridor::report_detail
