#include "corridor/report/simulation_figure.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "corridor/report/figures.h"
#include "drawing.h"
#include "figure_style.h"

// The simulation figure: one top view per flight with the predicted corridors and the true paths.

namespace corridor {
namespace {

using report_detail::Align;
using report_detail::draw_text;
using report_detail::kAxisMarginPx;
using report_detail::kInk;
using report_detail::set_colour;

// The plan figure's margins and inks (figure_style.h); the plots fit each flight's extent.
constexpr double kMaxPlotWidthPx = 560.0;
constexpr double kMinPlotWidthPx = 330.0;
constexpr double kMaxPlotHeightPx = 760.0;
constexpr double kPanelLeftPx = report_detail::kPlotLeftPx;
constexpr double kPanelRightPx = 24.0;
constexpr double kHeaderPx = 50.0;
constexpr double kPanelTitlePx = 50.0;
constexpr double kLegendPx = 120.0;
constexpr double kMarginM = 10.0;

constexpr Rgb kTrajectory{40, 40, 40};
constexpr Rgb kCollided{200, 20, 20};
constexpr Rgb kPaperCorridor{215, 110, 0};

// The lattice cells (i0..i1, j0..j1) that the panel shows: everything the flight's corridor and
// sampled paths reach, plus a margin, clipped to the lattice.
struct CellWindow {
  int i0 = 0, i1 = 0, j0 = 0, j1 = 0;
};

// Largest eigenvalue of the horizontal block of a position covariance (closed form, 2 x 2).
double largest_horizontal_variance(const Mat3& e) {
  const double mean = 0.5 * (e(0, 0) + e(1, 1));
  return mean + std::hypot(0.5 * (e(0, 0) - e(1, 1)), 0.5 * (e(0, 1) + e(1, 0)));
}

CellWindow window_of(const LatticeGeometry& g, const FlightReport& f) {
  double x_lo = HUGE_VAL, x_hi = -HUGE_VAL, y_lo = HUGE_VAL, y_hi = -HUGE_VAL;  // double infinities
  const auto extend = [&](const Vec3& p, double radius) {
    x_lo = std::min(x_lo, p.x() - radius);
    x_hi = std::max(x_hi, p.x() + radius);
    y_lo = std::min(y_lo, p.y() - radius);
    y_hi = std::max(y_hi, p.y() + radius);
  };
  for (const CorridorSample& s : f.corridor) {
    const double radius = 2.0 * std::sqrt(std::max({largest_horizontal_variance(s.E_joint),
                                                    largest_horizontal_variance(s.E_paper), 0.0}));
    extend(s.position, std::isfinite(radius) ? radius : 0.0);
  }
  for (const auto& path : f.trajectories) {
    for (const Vec3& p : path) extend(p, 0.0);
  }
  CellWindow w;
  const auto cell = [](double v, double origin, double step) {
    return int(std::floor((v - origin) / step + 0.5));
  };
  w.i0 = std::clamp(cell(x_lo - kMarginM, g.origin.x(), g.resolution.x()), 0, g.size.i - 1);
  w.i1 = std::clamp(cell(x_hi + kMarginM, g.origin.x(), g.resolution.x()), 0, g.size.i - 1);
  w.j0 = std::clamp(cell(y_lo - kMarginM, g.origin.y(), g.resolution.y()), 0, g.size.j - 1);
  w.j1 = std::clamp(cell(y_hi + kMarginM, g.origin.y(), g.resolution.y()), 0, g.size.j - 1);
  if (!std::isfinite(x_lo)) w = {0, g.size.i - 1, 0, g.size.j - 1};
  return w;
}

struct PanelGeometry {
  CellWindow cells;
  ViewBox box;  // h = x, v = y
};

PanelGeometry panel_geometry(const LatticeGeometry& g, const FlightReport& f) {
  PanelGeometry p;
  p.cells = window_of(g, f);
  p.box.h_min_m = g.origin.x() + (p.cells.i0 - 0.5) * g.resolution.x();
  p.box.h_max_m = g.origin.x() + (p.cells.i1 + 0.5) * g.resolution.x();
  p.box.v_min_m = g.origin.y() + (p.cells.j0 - 0.5) * g.resolution.y();
  p.box.v_max_m = g.origin.y() + (p.cells.j1 + 0.5) * g.resolution.y();
  const double height_m = p.box.v_max_m - p.box.v_min_m;
  double width_m = p.box.h_max_m - p.box.h_min_m;
  const double scale = std::min(kMaxPlotWidthPx / width_m, kMaxPlotHeightPx / height_m);
  // A tall, narrow flight gets more of the map beside it, so that its panel is readable.
  while (width_m * scale < kMinPlotWidthPx && (p.cells.i0 > 0 || p.cells.i1 < g.size.i - 1)) {
    if (p.cells.i0 > 0) --p.cells.i0;
    if (p.cells.i1 < g.size.i - 1 && width_m * scale < kMinPlotWidthPx) ++p.cells.i1;
    p.box.h_min_m = g.origin.x() + (p.cells.i0 - 0.5) * g.resolution.x();
    p.box.h_max_m = g.origin.x() + (p.cells.i1 + 0.5) * g.resolution.x();
    width_m = p.box.h_max_m - p.box.h_min_m;
  }
  p.box.width_px = width_m * scale;
  p.box.height_px = height_m * scale;
  return p;
}

void draw_obstacles(cairo_t* cr, const PlanningSession& session, const PanelGeometry& p) {
  const OccupancyMap& map = session.map();
  const LatticeGeometry& g = map.geometry();
  const int columns = p.cells.i1 - p.cells.i0 + 1;
  const int rows = p.cells.j1 - p.cells.j0 + 1;
  report_detail::Raster raster(columns, rows);
  for (int j = p.cells.j0; j <= p.cells.j1; ++j) {
    for (int i = p.cells.i0; i <= p.cells.i1; ++i) {
      const int top = report_detail::highest_obstacle_layer(map, i, j);
      if (top >= 0) {
        raster.set(i - p.cells.i0, p.cells.j1 - j, report_detail::obstacle_colour_of_layer(g, top));
      }
    }
  }
  raster.draw(cr, p.box);
}

// Which predicted covariance of a corridor sample a drawing shows.
enum class CorridorModel { kJoint, kPaper };

// Left and right edges of a corridor: the 2-sigma half-width of the horizontal position
// covariance across the leg direction.
void stroke_corridor_edges(cairo_t* cr, const ViewBox& box, const FlightReport& f,
                           CorridorModel model) {
  for (const double side : {-1.0, 1.0}) {
    bool drawing = false;
    for (const CorridorSample& s : f.corridor) {
      const Vec2 along = s.direction.head<2>();
      if (along.norm() < 1e-6) {  // vertical leg: no horizontal normal
        drawing = false;
        continue;
      }
      const Vec2 normal = Vec2(-along.y(), along.x()).normalized();
      const Mat2 e = (model == CorridorModel::kPaper ? s.E_paper : s.E_joint).topLeftCorner<2, 2>();
      const double half_width = 2.0 * std::sqrt(std::max(0.0, normal.dot(e * normal)));
      const Vec2 point = s.position.head<2>() + side * half_width * normal;
      const Vec2 px = box.to_pixel(point.x(), point.y());
      if (drawing) {
        cairo_line_to(cr, px.x(), px.y());
      } else {
        cairo_move_to(cr, px.x(), px.y());
        drawing = true;
      }
    }
  }
  cairo_stroke(cr);
}

void draw_panel(cairo_t* cr, const PlanningSession& session, const SimulationReport& report,
                const FlightReport& f, const PanelGeometry& p, double title_y) {
  const ViewBox& box = p.box;
  const std::string title = f.name + ": " + report_detail::format_fixed(f.length_m, 0) + " m, " +
                            report_detail::format_fixed(f.duration_s, 0) + " s, " +
                            report_detail::format_fixed(f.ins_only_s, 0) + " s INS-only";
  draw_text(cr, box.left_px, title_y, title,
            report_detail::fitted_size(cr, title, 15.0, box.width_px, true), Align::kLeft, true);
  const std::string subtitle = std::to_string(f.collisions) + " of " + std::to_string(report.runs) +
                               " runs touched an obstacle (" +
                               report_detail::format_fixed(100.0 * f.collision_rate, 1) + " %)";
  draw_text(cr, box.left_px, title_y + 20.0, subtitle,
            report_detail::fitted_size(cr, subtitle, 12.0, box.width_px));

  cairo_save(cr);
  report_detail::clip_to(cr, box);
  draw_obstacles(cr, session, p);

  // Joint 2-sigma corridor: the union of the 2-sigma ellipses of E_X's horizontal block.
  cairo_set_fill_rule(cr, CAIRO_FILL_RULE_WINDING);
  for (const CorridorSample& s : f.corridor) {
    const Vec2 centre = box.to_pixel(s.position.x(), s.position.y());
    report_detail::append_ellipse(
        cr, centre, report_detail::to_pixel_shape(box, 4.0 * s.E_joint.topLeftCorner<2, 2>()));
  }
  set_colour(cr, palette::kCorridorFill, palette::kCorridorAlpha);
  cairo_fill(cr);

  cairo_set_line_width(cr, 1.2);
  set_colour(cr, palette::kAugmentedOutline);
  stroke_corridor_edges(cr, box, f, CorridorModel::kJoint);
  const double dash[] = {6.0, 4.0};
  cairo_set_dash(cr, dash, 2, 0.0);
  set_colour(cr, kPaperCorridor);
  stroke_corridor_edges(cr, box, f, CorridorModel::kPaper);
  cairo_set_dash(cr, nullptr, 0, 0.0);

  // True paths, the collided ones last so that they stay visible.
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  for (const bool collided : {false, true}) {
    for (std::size_t r = 0; r < f.trajectories.size(); ++r) {
      if (f.trajectory_collided[r] != collided) continue;
      report_detail::append_polyline(cr, box, f.trajectories[r]);
      cairo_set_line_width(cr, collided ? 1.2 : 0.7);
      set_colour(cr, collided ? kCollided : kTrajectory, collided ? 0.85 : 0.35);
      cairo_stroke(cr);
    }
  }

  // The nominal path, coloured by navigation mode, dashed under wall following.
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  cairo_set_line_width(cr, 2.6);
  for (const FlightLeg& leg : f.legs) {
    const Vec2 a = box.to_pixel(leg.from.x(), leg.from.y());
    const Vec2 b = box.to_pixel(leg.to.x(), leg.to.y());
    const double wall_dash[] = {7.0, 5.0};
    cairo_set_dash(cr, wall_dash, leg.guidance == GuidanceMode::kWallFollowing ? 2 : 0, 0.0);
    set_colour(cr, navigation_colour(leg.navigation));
    cairo_move_to(cr, a.x(), a.y());
    cairo_line_to(cr, b.x(), b.y());
    cairo_stroke(cr);
  }
  cairo_set_dash(cr, nullptr, 0, 0.0);
  if (!f.nodes.empty()) {
    for (const NodeConsistency* n : {&f.nodes.front(), &f.nodes.back()}) {
      const Vec2 px = box.to_pixel(n->prediction.position.x(), n->prediction.position.y());
      cairo_arc(cr, px.x(), px.y(), 5.0, 0.0, 2.0 * std::numbers::pi);
      set_colour(cr, kInk);
      cairo_fill(cr);
    }
  }
  cairo_restore(cr);
  report_detail::draw_axes(cr, box, "x (m)", "y (m)");
}

// One legend entry of the simulation figures: a 34 px stroke in the item's style, then its text.
struct StrokeLegendItem {
  Rgb colour;
  double alpha;
  bool dashed;
  double width;
  std::string text;
};

void draw_legend_item(cairo_t* cr, const StrokeLegendItem& item, double x, double y) {
  const double dash[] = {6.0, 4.0};
  cairo_set_dash(cr, dash, item.dashed ? 2 : 0, 0.0);
  cairo_set_line_width(cr, item.width);
  set_colour(cr, item.colour, item.alpha);
  cairo_move_to(cr, x, y - 4.0);
  cairo_line_to(cr, x + 34.0, y - 4.0);
  cairo_stroke(cr);
  cairo_set_dash(cr, nullptr, 0, 0.0);
  set_colour(cr, kInk);
  draw_text(cr, x + 44.0, y, item.text, 12.0);
}

void draw_legend(cairo_t* cr, double left_px, double top_px) {
  const StrokeLegendItem items[] = {
      {palette::kCorridorFill, 0.5, false, 8.0, "predicted 2-sigma corridor, joint model"},
      {kPaperCorridor, 1.0, true, 1.2, "its edges under the paper model"},
      {kTrajectory, 0.6, false, 1.0, "true path of a sampled run"},
      {kCollided, 0.9, false, 1.2, "a run whose safety ellipsoid touched an obstacle"},
      {navigation_colour(NavigationMode::kGps), 1.0, false, 2.6,
       "nominal path: ins red, gps blue, optical flow green, landmark purple; dashed: wall"},
  };
  double y = top_px;
  for (const StrokeLegendItem& item : items) {
    draw_legend_item(cr, item, left_px, y);
    y += 20.0;
  }
}

double rms_position(const NodeConsistency& n) {
  return std::sqrt(n.sample_cov_e.topLeftCorner<3, 3>().trace() + n.mean_e.head<3>().squaredNorm());
}

double model_sigma(const Mat6& E) {
  return std::sqrt(std::max(0.0, E.topLeftCorner<3, 3>().trace()));
}

}  // namespace

Status render_sigma_figure(const FlightReport& flight, const std::string& title, std::size_t runs,
                           const std::string& png_path) {
  constexpr double kWidthPx = 820.0;
  constexpr double kHeightPx = 520.0;
  Result<report_detail::Canvas> canvas = report_detail::make_canvas(int(kWidthPx), int(kHeightPx));
  if (!canvas) return canvas.error();
  cairo_t* cr = canvas->cr();
  double t_max = 0.0, y_max = 0.0;
  for (const NodeConsistency& n : flight.nodes) {
    t_max = std::max(t_max, n.prediction.t_s);
    y_max = std::max({y_max, rms_position(n), model_sigma(n.prediction.E_joint),
                      model_sigma(n.prediction.E_paper)});
  }
  ViewBox box;
  box.left_px = 80.0;
  box.top_px = 60.0;
  box.width_px = kWidthPx - 110.0;
  box.height_px = kHeightPx - 170.0;
  box.h_min_m = 0.0;
  box.h_max_m = t_max > 0.0 ? t_max : 1.0;
  box.v_min_m = 0.0;
  box.v_max_m = y_max > 0.0 ? 1.08 * y_max : 1.0;
  set_colour(cr, kInk);
  draw_text(cr, 16.0, 30.0, title, report_detail::fitted_size(cr, title, 17.0, kWidthPx - 32.0),
            Align::kLeft, true);

  // Where the RMS of R consistent runs falls (95 %): sqrt(tr E_X) times sqrt(chi2 / R-ish),
  // from the chi-square bounds of the 3-D position NEES (exact for isotropic E_X).
  const Interval band = mean_nees_bounds(3, std::max<std::size_t>(runs, 1), 0.95);
  const double low = std::sqrt(band.low / 3.0), high = std::sqrt(band.high / 3.0);
  cairo_save(cr);
  report_detail::clip_to(cr, box);
  for (std::size_t k = 0; k < flight.nodes.size(); ++k) {
    const NodeConsistency& n = flight.nodes[k];
    const Vec2 px = box.to_pixel(n.prediction.t_s, high * model_sigma(n.prediction.E_joint));
    k == 0 ? cairo_move_to(cr, px.x(), px.y()) : cairo_line_to(cr, px.x(), px.y());
  }
  for (std::size_t k = flight.nodes.size(); k-- > 0;) {
    const NodeConsistency& n = flight.nodes[k];
    const Vec2 px = box.to_pixel(n.prediction.t_s, low * model_sigma(n.prediction.E_joint));
    cairo_line_to(cr, px.x(), px.y());
  }
  cairo_close_path(cr);
  set_colour(cr, palette::kCorridorFill, palette::kCorridorAlpha);
  cairo_fill(cr);
  const auto stroke_series = [&](auto value, const Rgb& colour, bool dashed, double width) {
    for (std::size_t k = 0; k < flight.nodes.size(); ++k) {
      const Vec2 px = box.to_pixel(flight.nodes[k].prediction.t_s, value(flight.nodes[k]));
      k == 0 ? cairo_move_to(cr, px.x(), px.y()) : cairo_line_to(cr, px.x(), px.y());
    }
    const double dash[] = {7.0, 5.0};
    cairo_set_dash(cr, dash, dashed ? 2 : 0, 0.0);
    cairo_set_line_width(cr, width);
    set_colour(cr, colour);
    cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0.0);
  };
  stroke_series([](const NodeConsistency& n) { return model_sigma(n.prediction.E_joint); },
                palette::kAugmentedOutline, false, 2.2);
  stroke_series([](const NodeConsistency& n) { return model_sigma(n.prediction.E_paper); },
                kPaperCorridor, true, 2.2);
  stroke_series(rms_position, kInk, false, 1.0);
  for (const NodeConsistency& n : flight.nodes) {
    const Vec2 px = box.to_pixel(n.prediction.t_s, rms_position(n));
    cairo_arc(cr, px.x(), px.y(), 3.2, 0.0, 2.0 * std::numbers::pi);
    set_colour(cr, kInk);
    cairo_fill(cr);
  }
  cairo_restore(cr);
  report_detail::draw_axes(cr, box, "nominal time (s)", "position error (m)");

  // Two columns of two: the measurement and the joint model, its band and the paper model.
  const StrokeLegendItem columns[2][2] = {
      {{kInk, 1.0, false, 1.0,
        "Monte Carlo: RMS position error of " + std::to_string(runs) + " runs"},
       {palette::kAugmentedOutline, 1.0, false, 2.2, "joint model: sqrt(tr E_X)"}},
      {{palette::kCorridorFill, 0.5, false, 8.0,
        "where the Monte Carlo falls (95 %) if joint is right"},
       {kPaperCorridor, 1.0, true, 2.2, "paper model: sqrt(tr E_X)"}},
  };
  constexpr double kLegendColumnPx = 380.0;
  for (std::size_t c = 0; c < std::size(columns); ++c) {
    const double x = box.left_px + double(c) * kLegendColumnPx;
    double y = box.top_px + box.height_px + 64.0;
    for (const StrokeLegendItem& item : columns[c]) {
      draw_legend_item(cr, item, x, y);
      y += 22.0;
    }
  }
  return report_detail::write_png(*canvas, png_path);
}

Status render_simulation_figure(const PlanningSession& session, const SimulationReport& report,
                                const std::string& png_path) {
  const LatticeGeometry& g = session.map().geometry();
  std::vector<const FlightReport*> flights{&report.plan};
  if (report.baseline) flights.push_back(&*report.baseline);
  std::vector<PanelGeometry> panels;
  double plot_height = 0.0;
  double width = 0.0;
  for (const FlightReport* f : flights) {
    panels.push_back(panel_geometry(g, *f));
    plot_height = std::max(plot_height, panels.back().box.height_px);
    width += kPanelLeftPx + panels.back().box.width_px + kPanelRightPx;
  }
  width = std::max(width, 700.0);
  const double height = kHeaderPx + kPanelTitlePx + plot_height + kAxisMarginPx + kLegendPx;
  Result<report_detail::Canvas> canvas =
      report_detail::make_canvas(int(std::ceil(width)), int(std::ceil(height)));
  if (!canvas) return canvas.error();
  cairo_t* cr = canvas->cr();

  const std::string header = "Monte Carlo flight of " + report.scenario + ", plan " +
                             report.plan_modes + " (" + report.plan_execution_model + "), " +
                             std::to_string(report.runs) + " runs, seed " +
                             std::to_string(report.seed);
  set_colour(cr, kInk);
  draw_text(cr, 16.0, 30.0, header, report_detail::fitted_size(cr, header, 18.0, width - 32.0),
            Align::kLeft, true);
  double left = 0.0;
  for (std::size_t k = 0; k < flights.size(); ++k) {
    PanelGeometry& p = panels[k];
    p.box.left_px = left + kPanelLeftPx;
    p.box.top_px = kHeaderPx + kPanelTitlePx;
    set_colour(cr, kInk);
    draw_panel(cr, session, report, *flights[k], p, kHeaderPx + 18.0);
    left += kPanelLeftPx + p.box.width_px + kPanelRightPx;
  }
  draw_legend(cr, kPanelLeftPx, kHeaderPx + kPanelTitlePx + plot_height + kAxisMarginPx + 16.0);
  return report_detail::write_png(*canvas, png_path);
}

Result<ReportFiles> write_simulation_report(const PlanningSession& session,
                                            const SimulationReport& report,
                                            const std::string& output) {
  const ReportFiles files = report_files(output);
  if (Status s = write_text_file(files.json, simulation_report_to_json(report)); !s) {
    return s.error();
  }
  if (Status s = render_simulation_figure(session, report, files.figure); !s) return s.error();
  const std::size_t slash = files.figure.find_last_of('/');
  const std::string figure_name =
      slash == std::string::npos ? files.figure : files.figure.substr(slash + 1);
  if (Status s =
          write_text_file(files.markdown, simulation_report_to_markdown(report, figure_name));
      !s) {
    return s.error();
  }
  return files;
}

}  // namespace corridor
