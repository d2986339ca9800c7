#include <algorithm>
#include <exception>
#include <optional>

#include "corridor/core/mode_descriptor.h"
#include "corridor/report/figures.h"
#include "drawing.h"
#include "figure_legend.h"
#include "figure_style.h"

// The availability figure (figures.h): a grid of top views of one layer, one per mode.

namespace corridor {
// The figures' shared vocabulary (drawing.h, figure_style.h, figure_legend.h).
using namespace report_detail;  // NOLINT(google-build-using-namespace)

namespace {

constexpr int kGridColumns = 2;

std::vector<LegendItem> availability_legend(const AvailabilityPanel& first_panel) {
  std::vector<LegendItem> legend;
  legend.push_back({Swatch::kFill, availability_colour(first_panel),
                    "mode available (panel's colour)", 0.0, false, 1.0});
  legend.push_back({Swatch::kFill, palette::kUnavailable, "free, mode not available", 0.0});
  legend.push_back({Swatch::kFill, palette::kOccupied, "occupied at this layer", 0.0});
  legend.push_back({Swatch::kLandmark, kInk, "landmark (projected)", 0.0});
  legend.push_back({Swatch::kStart, kInk, "start (projected)", 0.0});
  legend.push_back({Swatch::kGoal, kInk, "goal (projected)", 0.0});
  return legend;
}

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
    return "a building face within " + format_tick(session.availability().params().wall_range) +
           " m";
  }
  if (*panel.navigation == NavigationMode::kGps) {  // the threshold is worth reading off the figure
    return "sky-view angle above " + format_tick(session.availability().params().gps_sky_view_deg) +
           "\u00b0";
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
  Result<Canvas> canvas = make_canvas(layout.width_px, layout.height_px);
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
    draw_axes(cr, box, "x (m)", "y (m)");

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
              fitted_size(cr, title, 16.0, title_width, true), Align::kLeft, true);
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

  const std::vector<LegendItem> legend = availability_legend(layout.kinds.front());
  double legend_top = 0.0;
  for (const ViewBox& box : layout.panels) {
    legend_top = std::max(legend_top, box.top_px + box.height_px + kAxisMarginPx);
  }
  draw_legend(cr, legend, legend_top, layout.width_px);
  return write_png(*canvas, png_path);
}

}  // namespace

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
  return mix(base, palette::kBackground, 0.45);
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
    // kGridColumns panels a row, filled row by row.
    const std::size_t row_index = panel / kGridColumns;
    const double column = double(panel % kGridColumns);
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
  const double width = double(kGridColumns) * kPanelWidthPx;
  const double bottom = layout.panels.back().top_px + height + kAxisMarginPx;
  layout.width_px = int(width);
  const int legend_items = int(availability_legend(layout.kinds.front()).size());
  layout.height_px = int(
      std::ceil(bottom + 2.0 * kLegendPaddingPx + legend_rows(legend_items, width) * kLegendRowPx));
  return layout;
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
