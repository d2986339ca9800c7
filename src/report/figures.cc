#include "corridor/report/figures.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <numbers>
#include <optional>
#include <string_view>
#include <utility>

#include "corridor/core/mode_descriptor.h"
#include "corridor/safety/safety.h"
#include "drawing.h"

namespace corridor {
namespace {

using report_detail::Align;
using report_detail::Canvas;
using report_detail::draw_text;
using report_detail::format_fixed;
using report_detail::format_grouped;
using report_detail::Raster;
using report_detail::set_colour;

// Layout, pixels. A panel is one column of the plan figure or one cell of the availability grid.
constexpr int kPanelWidthPx = 700;
constexpr double kPlotLeftPx = 74.0;  // room for the v tick labels and the axis label
constexpr double kPlotRightPx = 20.0;
constexpr double kPlotWidthPx = kPanelWidthPx - kPlotLeftPx - kPlotRightPx;
constexpr double kMaxTopPlotPx = 720.0;
constexpr double kMinSidePlotPx = 190.0;  // below this the side view is exaggerated vertically
constexpr double kMaxSidePlotPx = 400.0;
constexpr int kMaxExaggeration = 5;
constexpr double kFigureHeaderPx = 44.0;
constexpr double kPanelTitlePx = 70.0;
constexpr double kViewCaptionPx = 24.0;
constexpr double kAxisMarginPx = 52.0;  // below a plot: ticks, their labels, the axis label
constexpr double kLegendColumnPx = 322.0;
constexpr double kLegendRowPx = 22.0;
constexpr double kLegendPaddingPx = 16.0;

constexpr double kThickLinePx = 4.0;
constexpr double kThinLinePx = 1.6;
constexpr double kOutlinePx = 1.3;

constexpr Rgb kInk{0, 0, 0};
constexpr Rgb kMutedInk{90, 90, 90};
constexpr Rgb kAlert{190, 20, 20};
constexpr Rgb kLandmarkMarker{148, 103, 189};

struct LatticeSpan {
  double x_lo, x_hi, y_lo, y_hi, z_lo, z_hi;  // node cells' outer boundary, m
};

LatticeSpan lattice_span(const LatticeGeometry& g) {
  const Vec3 lo = g.origin - 0.5 * g.resolution;
  const Vec3 hi =
      g.position(NodeIndex{g.size.i - 1, g.size.j - 1, g.size.k - 1}) + 0.5 * g.resolution;
  return {lo.x(), hi.x(), lo.y(), hi.y(), lo.z(), hi.z()};
}

SideViewAxis side_view_axis(const Scenario& scenario) {
  SideViewAxis axis;
  Vec2 d = scenario.goal.head<2>() - scenario.start.head<2>();
  if (!d.allFinite() || d.norm() < 1e-9) {
    axis.direction = Vec2::UnitY();
    axis.label = "y (m)";
    return axis;
  }
  d.normalize();
  constexpr double kAligned = 1e-9;
  if (std::abs(d.x()) < kAligned) {
    axis.direction = Vec2(0.0, d.y() > 0 ? 1.0 : -1.0);
    axis.label = d.y() > 0 ? "y (m)" : "\u2212y (m)";
  } else if (std::abs(d.y()) < kAligned) {
    axis.direction = Vec2(d.x() > 0 ? 1.0 : -1.0, 0.0);
    axis.label = d.x() > 0 ? "x (m)" : "\u2212x (m)";
  } else {
    axis.direction = d;
    axis.origin = scenario.start.head<2>();
    axis.label = "distance from the start toward the goal (m)";
  }
  return axis;
}

bool axis_aligned(const SideViewAxis& axis) {
  return axis.direction.x() == 0.0 || axis.direction.y() == 0.0;
}

// The side view's columns: bins along the abscissa. For an axis-aligned plane they are the
// lattice cells themselves; otherwise half the finer horizontal resolution.
struct SideBins {
  double s_min = 0.0;
  double width = 1.0;
  int count = 1;
  double s_max() const { return s_min + width * count; }
};

SideBins side_bins(const LatticeGeometry& g, const SideViewAxis& axis) {
  const LatticeSpan span = lattice_span(g);
  double s_lo = HUGE_VAL;  // HUGE_VAL, not INFINITY: a double, not a float, infinity
  double s_hi = -HUGE_VAL;
  for (const double x : {span.x_lo, span.x_hi}) {
    for (const double y : {span.y_lo, span.y_hi}) {
      const double s = axis.abscissa(Vec3(x, y, 0.0));
      s_lo = std::min(s_lo, s);
      s_hi = std::max(s_hi, s);
    }
  }
  SideBins bins;
  bins.s_min = s_lo;
  if (axis_aligned(axis)) {
    bins.width = axis.direction.x() != 0.0 ? g.resolution.x() : g.resolution.y();
    bins.count = std::max(1, int(std::lround((s_hi - s_lo) / bins.width)));
  } else {
    bins.width = 0.5 * std::min(g.resolution.x(), g.resolution.y());
    bins.count = std::max(1, int(std::ceil((s_hi - s_lo) / bins.width - 1e-9)));
  }
  return bins;
}

int flight_layer(const Scenario& scenario, const LatticeGeometry& g) {
  const NodeIndex n = g.nearest_unclamped(scenario.start);
  return std::clamp(n.k, 0, g.size.k - 1);
}

// Rows of the legend grid for `items` entries across `width_px`.
int legend_rows(int items, double width_px) {
  const int columns = std::max(1, int((width_px - 2.0 * kLegendPaddingPx) / kLegendColumnPx));
  return (items + columns - 1) / columns;
}

// ---------------------------------------------------------------------------------------------
// Views: a box and the orthographic projection of the world onto its (h, v) plane.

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
    return report_detail::to_pixel_shape(box, projection * M * projection.transpose());
  }
};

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

// ---------------------------------------------------------------------------------------------
// Map layers.

// Top view: obstacle columns by top height over the GPS-denied free nodes of `layer`.
Raster top_view_raster(const PlanningSession& session, int layer) {
  const OccupancyMap& map = session.map();
  const LatticeGeometry& g = map.geometry();
  Raster raster(g.size.i, g.size.j);
  const double k_span = std::max(1, g.size.k - 1);
  for (int j = 0; j < g.size.j; ++j) {
    for (int i = 0; i < g.size.i; ++i) {
      const int row = g.size.j - 1 - j;
      int top = -1;
      for (int k = g.size.k - 1; k >= 0; --k) {
        const Label label = map.label(NodeIndex{i, j, k});
        if (is_occupied(label) && label != Label::kGround) {
          top = k;
          break;
        }
      }
      if (top >= 0) {
        raster.set(i, row, obstacle_top_colour(top / k_span));
        continue;
      }
      const NodeId node = g.id(NodeIndex{i, j, layer});
      if (!map.occupied(node) && !session.availability().available(node, NavigationMode::kGps)) {
        raster.set(i, row, palette::kGpsDenied);
      }
    }
  }
  return raster;
}

// Side view: every node projected along the plane's normal; an obstacle cut by the plane wins
// over the silhouette behind it, which wins over the ground.
Raster side_view_raster(const PlanningSession& session, const SideViewAxis& axis,
                        const SideBins& bins) {
  const OccupancyMap& map = session.map();
  const LatticeGeometry& g = map.geometry();
  Raster raster(bins.count, g.size.k);
  std::vector<std::uint8_t> priority(std::size_t(bins.count) * std::size_t(g.size.k), 0);
  const Vec2 u = axis.direction;
  const Vec2 normal(-u.y(), u.x());
  const double half_width =
      0.5 * (std::abs(u.x()) * g.resolution.x() + std::abs(u.y()) * g.resolution.y());
  const double half_depth =
      0.5 * (std::abs(normal.x()) * g.resolution.x() + std::abs(normal.y()) * g.resolution.y());
  const Vec2 plane_point = session.scenario().start.head<2>();
  constexpr double kSlack = 1e-9;  // a cell touching a bin boundary does not spill into the next
  for (int k = 0; k < g.size.k; ++k) {
    const int row = g.size.k - 1 - k;
    for (int j = 0; j < g.size.j; ++j) {
      for (int i = 0; i < g.size.i; ++i) {
        const NodeIndex n{i, j, k};
        const Label label = map.label(n);
        if (!is_occupied(label)) continue;
        const Vec3 p = g.position(n);
        std::uint8_t level = 1;
        Rgb colour = palette::kGround;
        if (label != Label::kGround) {
          const bool in_plane =
              std::abs(normal.dot(p.head<2>() - plane_point)) <= half_depth + kSlack;
          level = in_plane ? 3 : 2;
          colour = in_plane ? palette::kSideInPlane : palette::kSideSilhouette;
        }
        const double s = axis.abscissa(p);
        const int first =
            std::max(0, int(std::floor((s - half_width - bins.s_min) / bins.width + kSlack)));
        const int last =
            std::min(bins.count - 1,
                     int(std::ceil((s + half_width - bins.s_min) / bins.width - kSlack)) - 1);
        for (int c = first; c <= last; ++c) {
          std::uint8_t& cell = priority[std::size_t(row) * std::size_t(bins.count) + c];
          if (level <= cell) continue;
          cell = level;
          raster.set(c, row, colour);
        }
      }
    }
  }
  return raster;
}

// ---------------------------------------------------------------------------------------------
// Plans.

// The 2-sigma corridor (translucent fill) and the augmented corridor (outline of the union),
// sampled at most a pixel apart along each edge.
void draw_corridor(cairo_t* cr, const View& view, const PlanPath& path, const Mat3& S) {
  if (path.nodes.empty()) return;
  std::vector<Vec2> centres;
  std::vector<Mat2> two_sigma;
  std::vector<Mat2> augmented;
  const auto add = [&](const Vec3& centre, const Mat3& E_X, const Mat3& M) {
    centres.push_back(view.pixel(centre));
    two_sigma.push_back(view.pixel_shape(4.0 * E_X));
    augmented.push_back(view.pixel_shape(M));
  };
  const auto position_block = [](const PlanNode& node) -> Mat3 {
    return node.E.topLeftCorner<3, 3>();
  };
  const PlanNode& first = path.nodes.front();
  add(first.position, position_block(first), augmented_shape(position_block(first), S));
  for (std::size_t n = 1; n < path.nodes.size(); ++n) {
    const PlanNode& a = path.nodes[n - 1];
    const PlanNode& b = path.nodes[n];
    const Mat3 E_a = position_block(a);
    const Mat3 E_b = position_block(b);
    const Mat3 M_a = augmented_shape(E_a, S);
    const Mat3 M_b = augmented_shape(E_b, S);
    const double pixel_length = (view.pixel(b.position) - view.pixel(a.position)).norm();
    const int steps = std::clamp(int(std::ceil(pixel_length)), 1, 100000);
    for (int s = 1; s <= steps; ++s) {
      const double t = double(s) / steps;
      add((1.0 - t) * a.position + t * b.position, (1.0 - t) * E_a + t * E_b,
          (1.0 - t) * M_a + t * M_b);
    }
  }

  cairo_save(cr);
  cairo_set_fill_rule(cr, CAIRO_FILL_RULE_WINDING);
  cairo_new_path(cr);
  for (std::size_t n = 0; n < centres.size(); ++n) {
    report_detail::append_ellipse(cr, centres[n], two_sigma[n]);
  }
  set_colour(cr, palette::kCorridorFill, palette::kCorridorAlpha);
  cairo_fill(cr);

  // The union's outline: stroke every ellipse twice as wide, then erase what lies inside any.
  cairo_push_group(cr);
  cairo_new_path(cr);
  for (std::size_t n = 0; n < centres.size(); ++n) {
    report_detail::append_ellipse(cr, centres[n], augmented[n]);
  }
  set_colour(cr, palette::kAugmentedOutline);
  cairo_set_line_width(cr, 2.0 * kOutlinePx);
  cairo_stroke_preserve(cr);
  cairo_set_operator(cr, CAIRO_OPERATOR_DEST_OUT);
  cairo_set_source_rgba(cr, 0.0, 0.0, 0.0, 1.0);
  cairo_fill(cr);
  cairo_pop_group_to_source(cr);
  cairo_set_operator(cr, CAIRO_OPERATOR_OVER);
  cairo_paint(cr);
  cairo_restore(cr);
}

// `dash_phase_px`: how far into the dash pattern the line starts, so that a run of short edges
// continues one pattern instead of restarting it (and looking solid) at every node.
void set_line_style(cairo_t* cr, double width_px, bool dashed, double dash_phase_px = 0.0) {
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

// Each edge in the colour of its navigation mode, dashed under wall following.
void draw_path(cairo_t* cr, const View& view, const PlanPath& path, double width_px) {
  cairo_save(cr);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  double dash_phase = 0.0;
  for (std::size_t n = 1; n < path.nodes.size(); ++n) {
    const PlanNode& a = path.nodes[n - 1];
    const PlanNode& b = path.nodes[n];
    const bool dashed = b.guidance == GuidanceMode::kWallFollowing;
    if (!dashed) dash_phase = 0.0;
    set_colour(cr, b.navigation ? navigation_colour(*b.navigation) : kInk);
    set_line_style(cr, width_px, dashed, dash_phase);
    const Vec2 pa = view.pixel(a.position);
    const Vec2 pb = view.pixel(b.position);
    cairo_move_to(cr, pa.x(), pa.y());
    cairo_line_to(cr, pb.x(), pb.y());
    cairo_stroke(cr);
    if (dashed) dash_phase += (pb - pa).norm();
  }
  cairo_restore(cr);
}

// Small rings at the smoothed path's inner waypoints, thinned out where they would crowd the line
// (a lattice path that smoothing could not shorten has a waypoint every cell).
void draw_waypoints(cairo_t* cr, const View& view, const PlanPath& path) {
  constexpr double kMinSpacingPx = 20.0;
  if (path.nodes.size() < 3) return;
  cairo_save(cr);
  cairo_set_dash(cr, nullptr, 0, 0.0);
  cairo_set_line_width(cr, 1.2);
  Vec2 last = view.pixel(path.nodes.front().position);
  const Vec2 end = view.pixel(path.nodes.back().position);
  for (std::size_t n = 1; n + 1 < path.nodes.size(); ++n) {
    const Vec2 p = view.pixel(path.nodes[n].position);
    if ((p - last).norm() < kMinSpacingPx || (p - end).norm() < kMinSpacingPx) continue;
    last = p;
    cairo_new_path(cr);
    cairo_arc(cr, p.x(), p.y(), 2.8, 0.0, 2.0 * std::numbers::pi);
    set_colour(cr, palette::kBackground);
    cairo_fill_preserve(cr);
    set_colour(cr, kInk);
    cairo_stroke(cr);
  }
  cairo_restore(cr);
}

void draw_start_marker(cairo_t* cr, const Vec2& p) {
  cairo_new_path(cr);
  cairo_arc(cr, p.x(), p.y(), 7.0, 0.0, 2.0 * std::numbers::pi);
  set_colour(cr, palette::kBackground);
  cairo_fill_preserve(cr);
  set_colour(cr, kInk);
  cairo_set_dash(cr, nullptr, 0, 0.0);
  cairo_set_line_width(cr, 2.0);
  cairo_stroke(cr);
  cairo_arc(cr, p.x(), p.y(), 2.8, 0.0, 2.0 * std::numbers::pi);
  cairo_fill(cr);
}

void draw_goal_marker(cairo_t* cr, const Vec2& p) {
  cairo_new_path(cr);
  cairo_rectangle(cr, p.x() - 6.5, p.y() - 6.5, 13.0, 13.0);
  set_colour(cr, palette::kBackground);
  cairo_fill_preserve(cr);
  set_colour(cr, kInk);
  cairo_set_dash(cr, nullptr, 0, 0.0);
  cairo_set_line_width(cr, 2.0);
  cairo_stroke(cr);
  cairo_rectangle(cr, p.x() - 2.5, p.y() - 2.5, 5.0, 5.0);
  cairo_fill(cr);
}

void draw_landmark_marker(cairo_t* cr, const Vec2& p) {
  cairo_new_path(cr);
  cairo_move_to(cr, p.x(), p.y() - 6.5);
  cairo_line_to(cr, p.x() + 6.0, p.y() + 4.5);
  cairo_line_to(cr, p.x() - 6.0, p.y() + 4.5);
  cairo_close_path(cr);
  set_colour(cr, kLandmarkMarker);
  cairo_fill_preserve(cr);
  set_colour(cr, kInk);
  cairo_set_dash(cr, nullptr, 0, 0.0);
  cairo_set_line_width(cr, 1.2);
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

// Landmarks lie on the ground: they go beneath everything flown over them.
void draw_landmarks(cairo_t* cr, const View& view, const Scenario& scenario) {
  for (const Vec3& landmark : scenario.landmarks) draw_landmark_marker(cr, view.pixel(landmark));
}

// A marker's label goes to its right, or to its left where the plot ends.
void draw_marker_label(cairo_t* cr, const ViewBox& box, const Vec2& p, std::string_view text) {
  constexpr double kSizePx = 12.0;
  constexpr double kGapPx = 11.0;
  const double width = report_detail::text_width(cr, text, kSizePx, true);
  if (p.x() + kGapPx + width + 2.0 <= box.left_px + box.width_px) {
    draw_label(cr, p.x() + kGapPx, p.y() + 4.0, text, kSizePx);
  } else {
    draw_label(cr, p.x() - kGapPx, p.y() + 4.0, text, kSizePx, Align::kRight);
  }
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
  const double size = report_detail::fitted_size(cr, header, 20.0, width_px - 32.0, true);
  draw_text(cr, 16.0, 29.0, header, size, Align::kLeft, true);
}

std::string status_text(PlanStatus status) {
  std::string text(to_string(status));
  std::replace(text.begin(), text.end(), '_', ' ');
  return text;
}

// A boxed note in the middle of a view: why there is no plan to draw.
void draw_failure_note(cairo_t* cr, const ViewBox& box, const Plan& plan) {
  const double width = std::min(box.width_px - 40.0, 460.0);
  std::vector<std::string> lines = report_detail::wrap_text(
      cr, plan.message.empty() ? "(no message)" : plan.message, 13.0, width - 24.0);
  constexpr std::size_t kMaxLines = 12;
  if (lines.size() > kMaxLines) {
    lines.resize(kMaxLines);
    lines.back() += " ...";
  }
  const double height = 48.0 + 18.0 * double(lines.size());
  const double left = box.left_px + (box.width_px - width) / 2.0;
  const double top = box.top_px + (box.height_px - height) / 2.0;
  cairo_new_path(cr);
  cairo_rectangle(cr, left, top, width, height);
  set_colour(cr, palette::kBackground, 0.94);
  cairo_fill_preserve(cr);
  set_colour(cr, kAlert);
  cairo_set_dash(cr, nullptr, 0, 0.0);
  cairo_set_line_width(cr, 2.0);
  cairo_stroke(cr);
  draw_text(cr, left + width / 2.0, top + 27.0, "not found: " + status_text(plan.status), 16.0,
            Align::kCentre, true);
  set_colour(cr, kInk);
  for (std::size_t n = 0; n < lines.size(); ++n) {
    draw_text(cr, left + 12.0, top + 50.0 + 18.0 * double(n), lines[n], 13.0);
  }
}

const PlanPath& corridor_path(const Plan& plan) {
  return plan.smoothed.empty() ? plan.raw : plan.smoothed;
}

void draw_plan_view(cairo_t* cr, const PlanningSession& session, const View& view,
                    const Raster& raster, const Plan& plan, bool top) {
  const Mat3 S = safety_shape(session.scenario().vehicle.safety_distance);
  cairo_save(cr);
  clip_to(cr, view.box);
  raster.draw(cr, view.box);
  draw_landmarks(cr, view, session.scenario());
  draw_corridor(cr, view, corridor_path(plan), S);
  // The raw path beneath: it shows where smoothing cut corners; the flown plan stays on top.
  draw_path(cr, view, plan.raw, kThinLinePx);
  draw_path(cr, view, plan.smoothed, kThickLinePx);
  draw_waypoints(cr, view, plan.smoothed);
  draw_endpoints(cr, view, session.scenario(), top);
  cairo_restore(cr);
  if (top && plan.status != PlanStatus::kFound) draw_failure_note(cr, view.box, plan);
}

void draw_panel_title(cairo_t* cr, double left, double top, const PlanPanel& panel) {
  const Plan& plan = *panel.plan;
  const std::string title =
      !panel.title.empty() ? panel.title : (!plan.modes.empty() ? plan.modes : "plan");
  set_colour(cr, kInk);
  const double width = kPanelWidthPx - 32.0;
  draw_text(cr, left, top + 22.0, title, report_detail::fitted_size(cr, title, 18.0, width, true),
            Align::kLeft, true);
  const bool found = plan.status == PlanStatus::kFound;
  set_colour(cr, found ? kInk : kAlert);
  std::string line = status_text(plan.status);
  if (found || !plan.smoothed.empty()) {
    line += "  \u00b7  cost " + format_grouped(plan.smoothed.cost_m3) +
            " m\u00b3  \u00b7  length " + format_fixed(plan.smoothed.length_m, 1) +
            " m  \u00b7  flight time " + format_fixed(plan.smoothed.flight_time_s(), 1) + " s";
  }
  draw_text(cr, left, top + 43.0, line, report_detail::fitted_size(cr, line, 14.0, width, !found),
            Align::kLeft, !found);
  set_colour(cr, kMutedInk);
  std::string detail;
  if (!plan.raw.empty()) {
    detail = "raw lattice path: " + std::to_string(plan.raw.nodes.size()) + " nodes, cost " +
             format_grouped(plan.raw.cost_m3) + " m\u00b3, length " +
             format_fixed(plan.raw.length_m, 1) + " m";
    if (!plan.smoothed.empty()) {
      detail += "; smoothed: " + std::to_string(plan.smoothed.nodes.size()) + " waypoints";
    }
  } else {
    detail = "no path to draw";
  }
  draw_text(cr, left, top + 62.0, detail, report_detail::fitted_size(cr, detail, 12.5, width));
}

// ---------------------------------------------------------------------------------------------
// Legend.

enum class Swatch { kLine, kFill, kOutline, kRamp, kStart, kGoal, kLandmark, kWaypoint };

struct LegendItem {
  Swatch kind = Swatch::kLine;
  Rgb colour;
  std::string label;
  double line_width = kThickLinePx;
  bool dashed = false;
  double alpha = 1.0;
};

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

// Items in columns of kLegendColumnPx, filled column by column so that groups stay together.
void draw_legend(cairo_t* cr, const std::vector<LegendItem>& items, double top, double width) {
  const int columns = std::max(1, int((width - 2.0 * kLegendPaddingPx) / kLegendColumnPx));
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

std::string metres(double value) {
  return report_detail::format_tick(std::round(value * 10.0) / 10.0) + " m";
}

std::vector<LegendItem> plan_legend(const PlanningSession& session, int layer) {
  const LatticeGeometry& g = session.map().geometry();
  const Vec3& s = session.scenario().vehicle.safety_distance;
  const Rgb grey{110, 110, 110};
  std::vector<LegendItem> items;
  const auto line = [&](Rgb colour, std::string label, double width, bool dashed) {
    items.push_back({Swatch::kLine, colour, std::move(label), width, dashed});
  };
  const auto fill = [&](Swatch kind, Rgb colour, std::string label, double alpha = 1.0) {
    items.push_back({kind, colour, std::move(label), 0.0, false, alpha});
  };
  for (int m = 0; m < kNavigationModeCount; ++m) {
    const auto mode = NavigationMode(m);
    if (m >= kPaperNavigationModeCount && !session.scenario().modes.has(mode)) continue;
    line(navigation_colour(mode), "navigation: " + std::string(descriptor(mode).label),
         kThickLinePx, false);
  }
  line(kInk, "solid: waypoint tracking guidance", kThickLinePx, false);
  line(kInk, "dashed: wall-following guidance", kThickLinePx, true);
  line(grey, "thick: smoothed path (flight plan)", kThickLinePx, false);
  line(grey, "thin: raw lattice path", kThinLinePx, false);
  fill(Swatch::kWaypoint, kInk, "waypoint of the smoothed path");
  fill(Swatch::kFill, palette::kCorridorFill, "2\u03c3 execution corridor (E)",
       palette::kCorridorAlpha);
  fill(Swatch::kOutline, palette::kAugmentedOutline,
       "augmented corridor: 2\u03c3 \u2295 safety " + report_detail::format_tick(s.x()) + "/" +
           report_detail::format_tick(s.y()) + "/" + report_detail::format_tick(s.z()) + " m");
  fill(Swatch::kFill, palette::kGpsDenied,
       "top: GPS denied at flight level z = " + metres(g.position(NodeIndex{0, 0, layer}).z()));
  fill(Swatch::kRamp, kInk,
       "top: obstacle top height " + metres(g.origin.z()) + " \u2192 " +
           metres(g.position(NodeIndex{0, 0, g.size.k - 1}).z()));
  fill(Swatch::kFill, palette::kSideSilhouette, "side: obstacle silhouette");
  fill(Swatch::kFill, palette::kSideInPlane, "side: obstacle in the start\u2013goal plane");
  fill(Swatch::kFill, palette::kGround, "side: ground");
  fill(Swatch::kLandmark, kInk, "landmark");
  fill(Swatch::kStart, kInk, "start");
  fill(Swatch::kGoal, kInk, "goal");
  return items;
}

Status check_panels(const PlanningSession& session, std::span<const PlanPanel> panels) {
  if (panels.empty()) {
    return make_error(ErrorCode::kInvalidInput, "a plan figure needs at least one panel");
  }
  for (std::size_t n = 0; n < panels.size(); ++n) {
    const Plan* plan = panels[n].plan;
    if (plan == nullptr) {
      return make_error(ErrorCode::kInvalidInput,
                        "plan figure panel " + std::to_string(n + 1) + " has no plan");
    }
    if (!plan->scenario.empty() && plan->scenario != session.scenario().name) {
      return make_error(ErrorCode::kInvalidInput, "plan figure panel " + std::to_string(n + 1) +
                                                      " holds a plan of scenario '" +
                                                      plan->scenario + "', not of '" +
                                                      session.scenario().name + "'");
    }
  }
  return Ok{};
}

Status render_plan_figure_unchecked(const PlanningSession& session,
                                    std::span<const PlanPanel> panels,
                                    const std::string& png_path) {
  const PlanFigureLayout layout = plan_figure_layout(session, panels.size());
  Result<Canvas> canvas = report_detail::make_canvas(layout.width_px, layout.height_px);
  if (!canvas) return canvas.error();
  cairo_t* cr = canvas->cr();
  const Scenario& scenario = session.scenario();
  const LatticeGeometry& g = session.map().geometry();

  std::string header = scenario.name + ": navigation and guidance strategy plans";
  const ExecutionModelKind model = panels.front().plan->execution_model;
  const bool same_model = std::all_of(panels.begin(), panels.end(), [&](const PlanPanel& p) {
    return p.plan->execution_model == model;
  });
  if (same_model) header += " (execution model: " + std::string(to_string(model)) + ")";
  draw_header(cr, header, layout.width_px);

  const Raster top_raster = top_view_raster(session, layout.flight_layer);
  const SideBins bins = side_bins(g, layout.side_axis);
  const Raster side_raster = side_view_raster(session, layout.side_axis, bins);
  const double flight_z = g.position(NodeIndex{0, 0, layout.flight_layer}).z();
  std::string side_caption = "side view: projection on the vertical plane through start and goal";
  if (layout.vertical_exaggeration > 1) {
    side_caption += ", vertical scale \u00d7" + std::to_string(layout.vertical_exaggeration);
  }

  for (std::size_t n = 0; n < panels.size(); ++n) {
    const PlanFigureLayout::Panel& boxes = layout.panels[n];
    const Plan& plan = *panels[n].plan;
    const double panel_left = double(n) * kPanelWidthPx;
    draw_panel_title(cr, panel_left + 16.0, kFigureHeaderPx, panels[n]);

    set_colour(cr, kInk);
    draw_text(cr, boxes.top.left_px, boxes.top.top_px - 8.0,
              "top view (GPS-denied shading at the flight level z = " + metres(flight_z) + ")",
              13.0);
    draw_plan_view(cr, session, top_view(boxes.top), top_raster, plan, true);
    report_detail::draw_axes(cr, boxes.top, "x (m)", "y (m)");

    set_colour(cr, kInk);
    draw_text(cr, boxes.side.left_px, boxes.side.top_px - 8.0, side_caption, 13.0);
    draw_plan_view(cr, session, side_view(boxes.side, layout.side_axis), side_raster, plan, false);
    report_detail::draw_axes(cr, boxes.side, layout.side_axis.label, "z (m)");

    if (n > 0) {  // a faint rule between panels
      set_colour(cr, Rgb{210, 210, 210});
      cairo_set_line_width(cr, 1.0);
      cairo_move_to(cr, panel_left + 0.5, kFigureHeaderPx);
      cairo_line_to(cr, panel_left + 0.5, boxes.side.top_px + boxes.side.height_px + 40.0);
      cairo_stroke(cr);
    }
  }
  const std::vector<LegendItem> legend = plan_legend(session, layout.flight_layer);
  double legend_top = 0.0;
  for (const auto& panel : layout.panels) {
    legend_top = std::max(legend_top, panel.side.top_px + panel.side.height_px + kAxisMarginPx);
  }
  draw_legend(cr, legend, legend_top, layout.width_px);
  return report_detail::write_png(*canvas, png_path);
}

// ---------------------------------------------------------------------------------------------
// Availability.

bool panel_available(const PlanningSession& session, const AvailabilityPanel& panel, NodeId node) {
  const AvailabilityMaps& maps = session.availability();
  return panel.navigation ? maps.available(node, *panel.navigation) : maps.wall_in_range(node);
}

std::string availability_title(const AvailabilityPanel& panel) {
  if (!panel.navigation) return "wall following";
  return std::string(descriptor(*panel.navigation).availability_title);
}

std::string availability_rule(const PlanningSession& session, const AvailabilityPanel& panel) {
  if (!panel.navigation) {
    return "a building face within " +
           report_detail::format_tick(session.availability().params().wall_range) + " m";
  }
  if (*panel.navigation == NavigationMode::kGps) {  // the threshold is worth reading off the figure
    return "sky-view angle above " +
           report_detail::format_tick(session.availability().params().gps_sky_view_deg) + "\u00b0";
  }
  return std::string(descriptor(*panel.navigation).availability_rule);
}

double availability_share(const PlanningSession& session, const AvailabilityPanel& panel, int k) {
  const AvailabilityMaps& maps = session.availability();
  return panel.navigation ? maps.layer_share(k, *panel.navigation, session.map())
                          : maps.layer_share_wall(k, session.map());
}

Status render_availability_figure_unchecked(const PlanningSession& session, int layer_k,
                                            const std::string& png_path) {
  const AvailabilityFigureLayout layout = availability_figure_layout(session);
  Result<Canvas> canvas = report_detail::make_canvas(layout.width_px, layout.height_px);
  if (!canvas) return canvas.error();
  cairo_t* cr = canvas->cr();
  const Scenario& scenario = session.scenario();
  const OccupancyMap& map = session.map();
  const LatticeGeometry& g = map.geometry();

  const double z = g.position(NodeIndex{0, 0, layer_k}).z();
  std::string header = scenario.name +
                       ": mode availability at layer k = " + std::to_string(layer_k) +
                       ", altitude z = " + metres(z);
  if (scenario.terrain_elevation) {
    header += " (" + metres(z - *scenario.terrain_elevation) + " above the terrain)";
  }
  draw_header(cr, header, layout.width_px);

  for (std::size_t p = 0; p < layout.panels.size(); ++p) {
    const AvailabilityPanel& panel = layout.kinds[p];
    const ViewBox& box = layout.panels[p];
    const Rgb available = availability_colour(panel);
    Raster raster(g.size.i, g.size.j);
    for (int j = 0; j < g.size.j; ++j) {
      for (int i = 0; i < g.size.i; ++i) {
        const NodeId node = g.id(NodeIndex{i, j, layer_k});
        const Rgb colour = map.occupied(node)                      ? palette::kOccupied
                           : panel_available(session, panel, node) ? available
                                                                   : palette::kUnavailable;
        raster.set(i, g.size.j - 1 - j, colour);
      }
    }
    const View view = top_view(box);
    cairo_save(cr);
    clip_to(cr, box);
    raster.draw(cr, box);
    draw_landmarks(cr, view, scenario);
    draw_endpoints(cr, view, scenario, true);
    cairo_restore(cr);
    report_detail::draw_axes(cr, box, "x (m)", "y (m)");

    const double title_y = box.top_px - 34.0;
    cairo_new_path(cr);
    cairo_rectangle(cr, box.left_px, title_y - 14.0, 26.0, 16.0);
    set_colour(cr, available);
    cairo_fill_preserve(cr);
    set_colour(cr, kMutedInk);
    cairo_set_line_width(cr, 0.8);
    cairo_stroke(cr);
    set_colour(cr, kInk);
    const std::string title = availability_title(panel) + ": " + availability_rule(session, panel);
    const double title_width = kPanelWidthPx - kPlotLeftPx - 34.0 - 8.0;
    draw_text(cr, box.left_px + 34.0, title_y, title,
              report_detail::fitted_size(cr, title, 16.0, title_width, true), Align::kLeft, true);
    set_colour(cr, kMutedInk);
    std::string share = "available at " +
                        format_fixed(100.0 * availability_share(session, panel, layer_k), 1) +
                        " % of the layer's free nodes";
    if (panel.navigation && descriptor(*panel.navigation).reads_landmarks &&
        scenario.landmarks.empty()) {
      share += " (the scenario has no landmarks)";
    }
    draw_text(cr, box.left_px + 34.0, title_y + 20.0, share, 13.0);
  }

  std::vector<LegendItem> legend;
  legend.push_back({Swatch::kFill, availability_colour(layout.kinds.front()),
                    "mode available (panel's colour)", 0.0, false, 1.0});
  legend.push_back({Swatch::kFill, palette::kUnavailable, "free, mode not available", 0.0});
  legend.push_back({Swatch::kFill, palette::kOccupied, "occupied at this layer", 0.0});
  legend.push_back({Swatch::kLandmark, kInk, "landmark (projected)", 0.0});
  legend.push_back({Swatch::kStart, kInk, "start (projected)", 0.0});
  legend.push_back({Swatch::kGoal, kInk, "goal (projected)", 0.0});
  double legend_top = 0.0;
  for (const ViewBox& box : layout.panels) {
    legend_top = std::max(legend_top, box.top_px + box.height_px + kAxisMarginPx);
  }
  draw_legend(cr, legend, legend_top, layout.width_px);
  return report_detail::write_png(*canvas, png_path);
}

}  // namespace

// ---------------------------------------------------------------------------------------------

Rgb navigation_colour(NavigationMode mode) {
  const std::array<std::uint8_t, 3>& rgb = descriptor(mode).colour;
  return {rgb[0], rgb[1], rgb[2]};
}

Rgb obstacle_top_colour(double fraction) {
  const double t = std::isfinite(fraction) ? std::clamp(fraction, 0.0, 1.0) : 1.0;
  const auto grey = std::uint8_t(std::lround(215.0 - 125.0 * t));
  return {grey, grey, grey};
}

std::vector<AvailabilityPanel> availability_panels(const Scenario& scenario) {
  std::vector<AvailabilityPanel> panels;
  for (int m = 0; m < kNavigationModeCount; ++m) {
    const auto mode = NavigationMode(m);
    if (descriptor(mode).availability_title.empty()) continue;
    if (m >= kPaperNavigationModeCount && !scenario.modes.has(mode)) continue;
    panels.push_back({mode});
  }
  panels.push_back({std::nullopt});
  return panels;
}

Rgb availability_colour(const AvailabilityPanel& panel) {
  const Rgb base =
      panel.navigation ? navigation_colour(*panel.navigation) : palette::kWallFollowing;
  return report_detail::mix(base, palette::kBackground, 0.45);
}

PlanFigureLayout plan_figure_layout(const PlanningSession& session, std::size_t panel_count) {
  const LatticeGeometry& g = session.map().geometry();
  const LatticeSpan span = lattice_span(g);
  PlanFigureLayout layout;
  layout.side_axis = side_view_axis(session.scenario());
  layout.flight_layer = flight_layer(session.scenario(), g);
  const SideBins bins = side_bins(g, layout.side_axis);

  const double x_span = span.x_hi - span.x_lo;
  const double y_span = span.y_hi - span.y_lo;
  const double z_span = span.z_hi - span.z_lo;
  const double s_span = bins.s_max() - bins.s_min;
  const double top_scale = std::min(kPlotWidthPx / x_span, kMaxTopPlotPx / y_span);
  double side_scale = kPlotWidthPx / s_span;
  const double natural_height = z_span * side_scale;
  layout.vertical_exaggeration =
      std::clamp(int(std::ceil(kMinSidePlotPx / natural_height - 1e-9)), 1, kMaxExaggeration);
  double side_height = natural_height * layout.vertical_exaggeration;
  if (side_height > kMaxSidePlotPx) {
    side_scale *= kMaxSidePlotPx / side_height;
    side_height = kMaxSidePlotPx;
  }

  const double top_top = kFigureHeaderPx + kPanelTitlePx + kViewCaptionPx;
  const double top_height = y_span * top_scale;
  const double side_top = top_top + top_height + kAxisMarginPx + kViewCaptionPx;
  for (std::size_t n = 0; n < panel_count; ++n) {
    const double left = double(n) * kPanelWidthPx + kPlotLeftPx;
    PlanFigureLayout::Panel panel;
    panel.top = {left,      top_top,   x_span * top_scale, top_height,
                 span.x_lo, span.x_hi, span.y_lo,          span.y_hi};
    panel.side = {left,       side_top,     s_span * side_scale, side_height,
                  bins.s_min, bins.s_max(), span.z_lo,           span.z_hi};
    layout.panels.push_back(panel);
  }
  const double width = double(std::max<std::size_t>(panel_count, 1)) * kPanelWidthPx;
  const double legend_height =
      2.0 * kLegendPaddingPx +
      legend_rows(int(plan_legend(session, layout.flight_layer).size()), width) * kLegendRowPx;
  layout.width_px = int(width);
  layout.height_px = int(std::ceil(side_top + side_height + kAxisMarginPx + legend_height));
  return layout;
}

AvailabilityFigureLayout availability_figure_layout(const PlanningSession& session) {
  const LatticeGeometry& g = session.map().geometry();
  const LatticeSpan span = lattice_span(g);
  const double x_span = span.x_hi - span.x_lo;
  const double y_span = span.y_hi - span.y_lo;
  const double scale = std::min(kPlotWidthPx / x_span, kMaxTopPlotPx / y_span);
  const double height = y_span * scale;
  constexpr double kTitlePx = 62.0;
  AvailabilityFigureLayout layout;
  layout.kinds = availability_panels(session.scenario());
  layout.panels.resize(layout.kinds.size());
  for (std::size_t panel = 0; panel < layout.kinds.size(); ++panel) {
    // Two panels a row: the row is the whole part of panel / 2.
    const std::size_t row_index = panel / 2;
    const double column = double(panel % 2);
    const double row = double(row_index);
    const double top = kFigureHeaderPx + kTitlePx + row * (kTitlePx + height + kAxisMarginPx);
    layout.panels[panel] = {column * kPanelWidthPx + kPlotLeftPx,
                            top,
                            x_span * scale,
                            height,
                            span.x_lo,
                            span.x_hi,
                            span.y_lo,
                            span.y_hi};
  }
  const double width = 2.0 * kPanelWidthPx;
  const double bottom = layout.panels.back().top_px + height + kAxisMarginPx;
  layout.width_px = int(width);
  layout.height_px =
      int(std::ceil(bottom + 2.0 * kLegendPaddingPx + legend_rows(6, width) * kLegendRowPx));
  return layout;
}

Status render_plan_figure(const PlanningSession& session, std::span<const PlanPanel> panels,
                          const std::string& png_path) {
  if (Status checked = check_panels(session, panels); !checked) return checked;
  try {
    return render_plan_figure_unchecked(session, panels, png_path);
  } catch (const std::exception& e) {  // allocation failure: report, never throw
    return make_error(ErrorCode::kInternal, std::string("plan figure: ") + e.what());
  }
}

Status render_availability_figure(const PlanningSession& session, int layer_k,
                                  const std::string& png_path) {
  const int layers = session.map().geometry().size.k;
  if (layer_k < 0 || layer_k >= layers) {
    return make_error(ErrorCode::kInvalidInput,
                      "availability figure: layer k = " + std::to_string(layer_k) +
                          " is outside the map (0 to " + std::to_string(layers - 1) + ")");
  }
  try {
    return render_availability_figure_unchecked(session, layer_k, png_path);
  } catch (const std::exception& e) {
    return make_error(ErrorCode::kInternal, std::string("availability figure: ") + e.what());
  }
}

}  // namespace corridor
