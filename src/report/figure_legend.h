// The legend beneath the plan and availability figures: a grid of swatches (a line in a mode's
// style, a filled box, the corridor's outline, the obstacle-height ramp, the markers) with their
// labels, filled column by column so that groups stay together.
#pragma once

#include <cairo.h>

#include <string>
#include <vector>

#include "corridor/report/figures.h"
#include "figure_style.h"

namespace corridor::report_detail {

inline constexpr double kLegendColumnPx = 322.0;
inline constexpr double kLegendRowPx = 22.0;
inline constexpr double kLegendPaddingPx = 16.0;

enum class Swatch { kLine, kFill, kOutline, kRamp, kStart, kGoal, kLandmark, kWaypoint };

struct LegendItem {
  Swatch kind = Swatch::kLine;
  Rgb colour;
  std::string label;
  double line_width = kThickLinePx;  // kLine
  bool dashed = false;               // kLine
  double alpha = 1.0;                // kFill
};

// Rows of the legend grid for `items` entries across `width_px`.
int legend_rows(int items, double width_px);
// The height the legend of `items` entries takes across `width_px`, padding included.
double legend_height(int items, double width_px);
// A rule at `top`, then the items in columns of kLegendColumnPx.
void draw_legend(cairo_t* cr, const std::vector<LegendItem>& items, double top, double width);

}  // namespace corridor::report_detail
