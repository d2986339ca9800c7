// Small drawing vocabulary over Cairo shared by the report's figures: ownership of Cairo
// objects, colours, text, ellipses, axes, raster layers and the PNG writer.
#pragma once

#include <cairo.h>

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "corridor/core/result.h"
#include "corridor/core/types.h"
#include "corridor/report/figures.h"

namespace corridor::report_detail {

struct SurfaceDeleter {
  void operator()(cairo_surface_t* surface) const { cairo_surface_destroy(surface); }
};
struct ContextDeleter {
  void operator()(cairo_t* cr) const { cairo_destroy(cr); }
};
using SurfacePtr = std::unique_ptr<cairo_surface_t, SurfaceDeleter>;
using ContextPtr = std::unique_ptr<cairo_t, ContextDeleter>;

// A white ARGB image of the given size with its context, or an error naming Cairo's reason.
struct Canvas {
  SurfacePtr surface;
  ContextPtr context;
  cairo_t* cr() const { return context.get(); }
};
Result<Canvas> make_canvas(int width_px, int height_px);
Status write_png(const Canvas& canvas, const std::string& png_path);

void set_colour(cairo_t* cr, const Rgb& colour, double alpha = 1.0);
Rgb mix(const Rgb& a, const Rgb& b, double t);  // (1 - t) a + t b

// Text with the toy API (DejaVu Sans); `y_px` is the baseline.
enum class Align { kLeft, kCentre, kRight };
void draw_text(cairo_t* cr, double x_px, double y_px, std::string_view text, double size_px,
               Align align = Align::kLeft, bool bold = false);
double text_width(cairo_t* cr, std::string_view text, double size_px, bool bold = false);
// The largest size <= `size_px` (and >= `min_size_px`) at which `text` fits in `max_width_px`.
double fitted_size(cairo_t* cr, std::string_view text, double size_px, double max_width_px,
                   bool bold = false, double min_size_px = 9.0);
// Greedy word wrap to lines no wider than `max_width_px` (a single long word stays whole).
std::vector<std::string> wrap_text(cairo_t* cr, std::string_view text, double size_px,
                                   double max_width_px);

// Appends the ellipse {c + p : p^T Q^-1 p <= 1} (Q symmetric, pixel units) as a closed subpath,
// every one in the same orientation, so that a nonzero fill of many of them is their union. Returns
// false (and appends nothing) for a non-finite or degenerate Q below `min_semi_axis_px`.
bool append_ellipse(cairo_t* cr, const Vec2& centre_px, const Mat2& shape_px,
                    double min_semi_axis_px = 0.3);

// The shape of an ellipse of world shape `shape_m` (h, v axes, metres^2) in pixels of `box`.
Mat2 to_pixel_shape(const ViewBox& box, const Mat2& shape_m);

// Appends the top view (x, y) of `points` as an open subpath (the caller closes or strokes it).
void append_polyline(cairo_t* cr, const ViewBox& box, const std::vector<Vec3>& points);

// Tick marks with labels in metres on the bottom (h) and left (v) sides of `box`, the frame
// around it, and the axis labels.
void draw_axes(cairo_t* cr, const ViewBox& box, std::string_view h_label, std::string_view v_label);

// A raster layer: `width` x `height` cells covering `box` exactly, row 0 at the top (v_max),
// each cell an opaque colour or transparent. Drawn unsmoothed (nearest), clipped to the box.
class Raster {
 public:
  Raster(int width, int height);
  void set(int column, int row, const Rgb& colour);
  void draw(cairo_t* cr, const ViewBox& box) const;

 private:
  int width_;
  int height_;
  std::vector<std::uint32_t> argb_;  // premultiplied ARGB32, row-major; 0 = transparent
};

// Labels of ticks: "%g" of a multiple of the step, without "-0".
std::string format_tick(double value);
// "1,234,567"
std::string format_grouped(double value);
std::string format_fixed(double value, int decimals);

// The smallest of 1, 2, 5 x 10^n metres whose ticks are at least `min_px` apart.
double nice_step(double px_per_m, double min_px);

}  // namespace corridor::report_detail
