// The report figures' common look, above the Cairo vocabulary of drawing.h: the page layout
// (panel widths, plot margins, header and axis room), the inks and line widths, the markers of
// start, goal and landmarks, labels with a halo, the header line, the projection of the world onto
// a view, and the obstacle shading of a top view. The plan figure (plan_figure.cc), the
// availability figure (availability_figure.cc) and the simulation figure (simulation_figure.cc)
// draw with these, so that a reader of one figure reads the others.
#pragma once

#include <cairo.h>

#include <string>
#include <string_view>

#include "corridor/core/types.h"
#include "corridor/map/lattice.h"
#include "corridor/problem/scenario.h"
#include "corridor/report/figures.h"
#include "drawing.h"

namespace corridor::report_detail {

// Layout, pixels. A panel is one column of the plan figure or one cell of the availability grid.
inline constexpr int kPanelWidthPx = 700;
inline constexpr double kPlotLeftPx = 74.0;  // room for the v tick labels and the axis label
inline constexpr double kPlotRightPx = 20.0;
inline constexpr double kPlotWidthPx = kPanelWidthPx - kPlotLeftPx - kPlotRightPx;
inline constexpr double kMaxTopPlotPx = 720.0;
inline constexpr double kFigureHeaderPx = 44.0;
inline constexpr double kAxisMarginPx = 52.0;  // below a plot: ticks, their labels, the axis label

inline constexpr double kThickLinePx = 4.0;
inline constexpr double kThinLinePx = 1.6;
inline constexpr double kOutlinePx = 1.3;

inline constexpr Rgb kInk{0, 0, 0};
inline constexpr Rgb kMutedInk{90, 90, 90};
inline constexpr Rgb kAlert{190, 20, 20};
inline constexpr Rgb kLandmarkMarker{148, 103, 189};

// The outer boundary of the lattice's node cells, m.
struct LatticeSpan {
  double x_lo, x_hi, y_lo, y_hi, z_lo, z_hi;
};
LatticeSpan lattice_span(const LatticeGeometry& g);

// The layer k of the highest occupied non-ground node of column (i, j), or -1 for none.
int highest_obstacle_layer(const OccupancyMap& map, int i, int j);
// obstacle_top_colour of that layer as a fraction of the lattice's height.
Rgb obstacle_colour_of_layer(const LatticeGeometry& g, int k);

// A view: a box and the orthographic projection of the world onto its (h, v) plane.
struct View {
  ViewBox box;
  Eigen::Matrix<double, 2, 3> projection = Eigen::Matrix<double, 2, 3>::Zero();
  Vec2 offset = Vec2::Zero();

  Vec2 world(const Vec3& p) const { return projection * p + offset; }
  Vec2 pixel(const Vec3& p) const {
    const Vec2 w = world(p);
    return box.to_pixel(w.x(), w.y());
  }
  // Shadow on the view plane of the ellipsoid of shape M: A M A^T, in pixels.
  Mat2 pixel_shape(const Mat3& M) const {
    return to_pixel_shape(box, projection * M * projection.transpose());
  }
};
View top_view(const ViewBox& box);                             // h = x, v = y
View side_view(const ViewBox& box, const SideViewAxis& axis);  // h = axis.abscissa, v = z

void clip_to(cairo_t* cr, const ViewBox& box);

// `dash_phase_px`: how far into the dash pattern the line starts, so that a run of short edges
// continues one pattern instead of restarting it (and looking solid) at every node.
void set_line_style(cairo_t* cr, double width_px, bool dashed, double dash_phase_px = 0.0);

void draw_start_marker(cairo_t* cr, const Vec2& p);
void draw_goal_marker(cairo_t* cr, const Vec2& p);
void draw_landmark_marker(cairo_t* cr, const Vec2& p);
// Landmarks lie on the ground: they go beneath everything flown over them.
void draw_landmarks(cairo_t* cr, const View& view, const Scenario& scenario);
// Start and goal markers, labelled "start" and "goal" when `labelled`.
void draw_endpoints(cairo_t* cr, const View& view, const Scenario& scenario, bool labelled);

// The figure's header line, bold, fitted to the width.
void draw_header(cairo_t* cr, const std::string& header, int width_px);

// "12.3 m": a length rounded to a decimetre.
std::string metres(double value);

}  // namespace corridor::report_detail
