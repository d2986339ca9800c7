// Figures of plans and availability maps for the benchmark report (PNG, drawn with Cairo).
//
// Plan figure (the paper's figures 5-7): one panel per plan (mode set), side by side. Each panel
// has a TOP view (x right, y up, equal scales) and beneath it a SIDE view: the orthographic
// projection onto the vertical plane through start and goal. Its horizontal axis is the
// horizontal direction u from start to goal (the y axis when u is +-x or +-y, e.g. the benchmark
// frame, where start -> goal runs along +y; otherwise the distance from the start along u), its
// vertical axis z, exaggerated by a small integer factor when the map is flat (the axis says so).
// Both views show:
//  - obstacles: occupied non-ground nodes. Top view: each column shaded by the height of its
//    highest such node (light = low, dark = tall). Side view: the silhouette of every obstacle
//    seen along the plane's normal (light grey), the obstacles cut by the plane itself (dark
//    grey) and the ground (tan);
//  - top view only: the GPS-denied nodes of the flight level (the layer of the start node);
//  - the raw (lattice) path, thin, and the smoothed path, thick, coloured by the navigation mode
//    of each edge and solid for waypoint tracking, dashed for wall following; the raw path lies
//    beneath, so it shows only where smoothing cut a corner; rings mark the smoothed waypoints;
//  - the 2-sigma execution corridor of the smoothed path (the raw one when there is none): the
//    union of the 2-sigma ellipses of E's position block projected on the view plane (shape
//    A 4 E_X A^T), at the nodes and at points along each edge at most one pixel apart, filled
//    translucent; along an edge E_X is interpolated linearly between its nodes;
//  - the outline of the augmented corridor: the union of the projected augmented ellipsoids,
//    M = augmented_shape(E_X, safety_shape(safety distance)) at the nodes and M interpolated
//    linearly along each edge, exactly the swept set docs/model.md section 6 checks; thin line;
//  - start and goal (labelled in the top view) and landmarks (beneath the paths: on the ground).
// A panel of a plan that was not found draws the map, any partial path it holds, and a note with
// its status and message. The side view's vertical exaggeration is the smallest integer (at most
// 5) that makes it at least 190 px tall.
//
// Availability figure: a 2 x 2 grid of top views of one layer, one per mode (GPS, optical flow,
// landmark, wall following with a building face in range): available free nodes in the mode's
// colour, free nodes without it white, occupied nodes grey; landmarks, start and goal marked.
//
// The same input gives the same bytes (no timestamps; Cairo's PNG writer is deterministic).
// Nothing here throws for a problem of the input: a file that cannot be written, an empty panel
// list or a layer outside the map is an Error.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "corridor/core/modes.h"
#include "corridor/core/result.h"
#include "corridor/core/types.h"
#include "corridor/pipeline/planning_session.h"
#include "corridor/search/plan.h"

namespace corridor {

// An 8-bit sRGB colour, as it ends up in the PNG.
struct Rgb {
  std::uint8_t r = 0;
  std::uint8_t g = 0;
  std::uint8_t b = 0;
  friend bool operator==(const Rgb&, const Rgb&) = default;
};

// The fixed palette; every figure uses these, so a reader learns it once.
namespace palette {
inline constexpr Rgb kBackground{255, 255, 255};
inline constexpr Rgb kGpsDenied{255, 226, 160};       // top view, flight level, free nodes
inline constexpr Rgb kSideSilhouette{186, 186, 186};  // side view, any obstacle behind
inline constexpr Rgb kSideInPlane{96, 96, 96};        // side view, obstacle cut by the plane
inline constexpr Rgb kGround{205, 180, 140};          // side view
inline constexpr Rgb kCorridorFill{0, 150, 150};      // drawn with kCorridorAlpha
inline constexpr double kCorridorAlpha = 0.22;
inline constexpr Rgb kAugmentedOutline{0, 95, 95};
inline constexpr Rgb kOccupied{128, 128, 128};      // availability figure
inline constexpr Rgb kUnavailable{255, 255, 255};   // availability figure, free node
inline constexpr Rgb kWallFollowing{230, 120, 20};  // availability figure
}  // namespace palette

// Line colour of a navigation mode, from its descriptor (core/mode_descriptor.h): ins red, gps
// blue, optical_flow green, landmark purple, and each registered extension's own.
Rgb navigation_colour(NavigationMode mode);
// Top-view obstacle shade for a column whose highest occupied non-ground node sits at `fraction`
// (0 = bottom layer, 1 = top layer of the lattice): grey, darker for taller.
Rgb obstacle_top_colour(double fraction);
// One panel of the availability figure: the rule of a navigation mode, or wall following (no
// navigation mode: its availability depends on the edge's direction, so a node shows "a face in
// range").
struct AvailabilityPanel {
  std::optional<NavigationMode> navigation;
};
// The panels of a scenario's availability figure, in mode id order and wall following last: each
// mode whose descriptor has an availability rule, the paper's always and an extension when the
// vehicle has it.
std::vector<AvailabilityPanel> availability_panels(const Scenario& scenario);
// Colour of the available nodes of a panel: the navigation colour mixed half with white, or
// kWallFollowing.
Rgb availability_colour(const AvailabilityPanel& panel);

// One view of a figure: where its plot rectangle sits in the image and which world span it shows.
// Pixel x grows with h (horizontal world axis), pixel y shrinks with v (vertical world axis).
struct ViewBox {
  double left_px = 0.0;
  double top_px = 0.0;
  double width_px = 0.0;
  double height_px = 0.0;
  double h_min_m = 0.0;
  double h_max_m = 1.0;
  double v_min_m = 0.0;
  double v_max_m = 1.0;

  double h_scale() const { return width_px / (h_max_m - h_min_m); }   // px per m
  double v_scale() const { return height_px / (v_max_m - v_min_m); }  // px per m
  Vec2 to_pixel(double h_m, double v_m) const {
    return {left_px + (h_m - h_min_m) * h_scale(), top_px + (v_max_m - v_m) * v_scale()};
  }
};

// The side view's horizontal coordinate: h = direction . (p_xy - origin_xy).
struct SideViewAxis {
  Vec2 direction = Vec2::UnitY();  // unit, horizontal, start -> goal
  Vec2 origin = Vec2::Zero();      // zero for an axis-aligned direction, else the start
  std::string label;               // axis label, e.g. "y (m)"
  double abscissa(const Vec3& p) const { return direction.dot(p.head<2>() - origin); }
};

struct PlanFigureLayout {
  int width_px = 0;
  int height_px = 0;
  SideViewAxis side_axis;
  int vertical_exaggeration = 1;  // side view: v_scale = exaggeration x h_scale
  int flight_layer = 0;           // k of the start node: the layer of the GPS-denied shading
  struct Panel {
    ViewBox top;   // h = x, v = y
    ViewBox side;  // h = side_axis.abscissa, v = z
  };
  std::vector<Panel> panels;
};

struct AvailabilityFigureLayout {
  int width_px = 0;
  int height_px = 0;
  std::vector<AvailabilityPanel> kinds;  // availability_panels(scenario)
  std::vector<ViewBox> panels;           // one per kind, two per row; h = x, v = y
};

// Geometry of the figures, for annotations and tests; the render functions use exactly these.
PlanFigureLayout plan_figure_layout(const PlanningSession& session, std::size_t panel_count);
AvailabilityFigureLayout availability_figure_layout(const PlanningSession& session);

// One panel per mode set; `title` names it (the plan's mode-set name when empty). `plan` must
// not be null and must belong to the session's scenario (an empty plan.scenario is accepted).
struct PlanPanel {
  std::string title;
  const Plan* plan = nullptr;
};

Status render_plan_figure(const PlanningSession& session, std::span<const PlanPanel> panels,
                          const std::string& png_path);

// `layer_k` in [0, size.k).
Status render_availability_figure(const PlanningSession& session, int layer_k,
                                  const std::string& png_path);

}  // namespace corridor
