#include <algorithm>
#include <array>
#include <cmath>
#include <exception>
#include <numbers>
#include <string_view>
#include <utility>

#include "corridor/core/mode_descriptor.h"
#include "corridor/report/figures.h"
#include "corridor/safety/safety.h"
#include "drawing.h"
#include "figure_legend.h"
#include "figure_style.h"

// The plan figure (figures.h): one panel per plan, a top view above a side view.

namespace corridor {
// The figures' shared vocabulary (drawing.h, figure_style.h, figure_legend.h).
using namespace report_detail;  // NOLINT(google-build-using-namespace)

namespace {

constexpr double kMinSidePlotPx = 190.0;  // below this the side view is exaggerated vertically
constexpr double kMaxSidePlotPx = 400.0;
constexpr int kMaxExaggeration = 5;
constexpr double kPanelTitlePx = 70.0;
constexpr double kViewCaptionPx = 24.0;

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

// ---------------------------------------------------------------------------------------------
// Map layers.

// Top view: obstacle columns by top height over the GPS-denied free nodes of `layer`.
Raster top_view_raster(const PlanningSession& session, int layer) {
  const OccupancyMap& map = session.map();
  const LatticeGeometry& g = map.geometry();
  Raster raster(g.size.i, g.size.j);
  for (int j = 0; j < g.size.j; ++j) {
    for (int i = 0; i < g.size.i; ++i) {
      const int row = g.size.j - 1 - j;
      const int top = highest_obstacle_layer(map, i, j);
      if (top >= 0) {
        raster.set(i, row, obstacle_colour_of_layer(g, top));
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
    append_ellipse(cr, centres[n], two_sigma[n]);
  }
  set_colour(cr, palette::kCorridorFill, palette::kCorridorAlpha);
  cairo_fill(cr);

  // The union's outline: stroke every ellipse twice as wide, then erase what lies inside any.
  cairo_push_group(cr);
  cairo_new_path(cr);
  for (std::size_t n = 0; n < centres.size(); ++n) {
    append_ellipse(cr, centres[n], augmented[n]);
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

std::string status_text(PlanStatus status) {
  std::string text(to_string(status));
  std::replace(text.begin(), text.end(), '_', ' ');
  return text;
}

// A boxed note in the middle of a view: why there is no plan to draw.
void draw_failure_note(cairo_t* cr, const ViewBox& box, const Plan& plan) {
  const double width = std::min(box.width_px - 40.0, 460.0);
  std::vector<std::string> lines =
      wrap_text(cr, plan.message.empty() ? "(no message)" : plan.message, 13.0, width - 24.0);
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

// The two views of a panel. The top view carries the endpoints' labels and a failed plan's note.
enum class PlanView { kTop, kSide };

struct ViewStyle {
  PlanView kind;
  std::string caption;
  const Raster* raster;  // the map beneath
  std::string h_label;
  std::string v_label;
};

void draw_plan_view(cairo_t* cr, const PlanningSession& session, const View& view,
                    const Raster& raster, const Plan& plan, PlanView kind) {
  const bool top = kind == PlanView::kTop;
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
  draw_text(cr, left, top + 22.0, title, fitted_size(cr, title, 18.0, width, true), Align::kLeft,
            true);
  const bool found = plan.status == PlanStatus::kFound;
  set_colour(cr, found ? kInk : kAlert);
  std::string line = status_text(plan.status);
  if (found || !plan.smoothed.empty()) {
    line += "  \u00b7  cost " + format_grouped(plan.smoothed.cost_m3) +
            " m\u00b3  \u00b7  length " + format_fixed(plan.smoothed.length_m, 1) +
            " m  \u00b7  flight time " + format_fixed(plan.smoothed.flight_time_s(), 1) + " s";
  }
  draw_text(cr, left, top + 43.0, line, fitted_size(cr, line, 14.0, width, !found), Align::kLeft,
            !found);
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
  draw_text(cr, left, top + 62.0, detail, fitted_size(cr, detail, 12.5, width));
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
       "augmented corridor: 2\u03c3 \u2295 safety " + format_tick(s.x()) + "/" +
           format_tick(s.y()) + "/" + format_tick(s.z()) + " m");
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
  Result<Canvas> canvas = make_canvas(layout.width_px, layout.height_px);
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
  const ViewStyle views[] = {
      {PlanView::kTop,
       "top view (GPS-denied shading at the flight level z = " + metres(flight_z) + ")",
       &top_raster, "x (m)", "y (m)"},
      {PlanView::kSide, side_caption, &side_raster, layout.side_axis.label, "z (m)"},
  };

  for (std::size_t n = 0; n < panels.size(); ++n) {
    const PlanFigureLayout::Panel& boxes = layout.panels[n];
    const Plan& plan = *panels[n].plan;
    const double panel_left = double(n) * kPanelWidthPx;
    draw_panel_title(cr, panel_left + 16.0, kFigureHeaderPx, panels[n]);

    for (const ViewStyle& style : views) {
      const ViewBox& box = style.kind == PlanView::kTop ? boxes.top : boxes.side;
      set_colour(cr, kInk);
      draw_text(cr, box.left_px, box.top_px - 8.0, style.caption, 13.0);
      const View view =
          style.kind == PlanView::kTop ? top_view(box) : side_view(box, layout.side_axis);
      draw_plan_view(cr, session, view, *style.raster, plan, style.kind);
      draw_axes(cr, box, style.h_label, style.v_label);
    }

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
  return write_png(*canvas, png_path);
}

}  // namespace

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
  const double legend_px =
      legend_height(int(plan_legend(session, layout.flight_layer).size()), width);
  layout.width_px = int(width);
  layout.height_px = int(std::ceil(side_top + side_height + kAxisMarginPx + legend_px));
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

}  // namespace corridor
