#include "drawing.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <numbers>

#include "corridor/core/files.h"
#include "corridor/core/text.h"

namespace corridor::report_detail {
namespace {

constexpr const char* kFontFamily = "DejaVu Sans";

void select_font(cairo_t* cr, double size_px, bool bold) {
  cairo_select_font_face(cr, kFontFamily, CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size_px);
}

std::uint32_t opaque_argb(const Rgb& c) {
  return 0xFF000000u | (std::uint32_t(c.r) << 16) | (std::uint32_t(c.g) << 8) | std::uint32_t(c.b);
}

}  // namespace

Result<Canvas> make_canvas(int width_px, int height_px) {
  // Cairo's image surfaces are limited to 32767 pixels a side.
  if (width_px <= 0 || height_px <= 0 || width_px > 32767 || height_px > 32767) {
    return make_error(ErrorCode::kInvalidInput,
                      "figure of " + std::to_string(width_px) + " x " + std::to_string(height_px) +
                          " px is outside Cairo's image limits (1 to 32767 px a side)");
  }
  Canvas canvas;
  canvas.surface.reset(cairo_image_surface_create(CAIRO_FORMAT_ARGB32, width_px, height_px));
  if (cairo_surface_status(canvas.surface.get()) != CAIRO_STATUS_SUCCESS) {
    return make_error(ErrorCode::kInternal,
                      std::string("cannot create the figure's image: ") +
                          cairo_status_to_string(cairo_surface_status(canvas.surface.get())));
  }
  canvas.context.reset(cairo_create(canvas.surface.get()));
  if (cairo_status(canvas.cr()) != CAIRO_STATUS_SUCCESS) {
    return make_error(ErrorCode::kInternal, std::string("cannot draw the figure: ") +
                                                cairo_status_to_string(cairo_status(canvas.cr())));
  }
  set_colour(canvas.cr(), palette::kBackground);
  cairo_paint(canvas.cr());
  return canvas;
}

Status write_png(const Canvas& canvas, const std::string& png_path) {
  // A drawing error is sticky in the context; report it rather than write a broken picture.
  if (cairo_status(canvas.cr()) != CAIRO_STATUS_SUCCESS) {
    return make_error(ErrorCode::kInternal, std::string("drawing the figure failed: ") +
                                                cairo_status_to_string(cairo_status(canvas.cr())));
  }
  cairo_surface_flush(canvas.surface.get());
  // Encoded in memory, then written atomically (corridor/core/files.h): a failed write leaves the
  // previous figure, never a truncated one.
  std::string png;
  const cairo_status_t status = cairo_surface_write_to_png_stream(
      canvas.surface.get(),
      [](void* closure, const unsigned char* data, unsigned int length) {
        static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
        return CAIRO_STATUS_SUCCESS;
      },
      &png);
  if (status != CAIRO_STATUS_SUCCESS) {
    return make_error(ErrorCode::kIo, "cannot encode the figure '" + png_path +
                                          "': " + cairo_status_to_string(status));
  }
  return write_file_atomically(png_path, png);
}

void set_colour(cairo_t* cr, const Rgb& colour, double alpha) {
  cairo_set_source_rgba(cr, colour.r / 255.0, colour.g / 255.0, colour.b / 255.0, alpha);
}

Rgb mix(const Rgb& a, const Rgb& b, double t) {
  const auto channel = [t](std::uint8_t x, std::uint8_t y) {
    return std::uint8_t(std::lround((1.0 - t) * x + t * y));
  };
  return {channel(a.r, b.r), channel(a.g, b.g), channel(a.b, b.b)};
}

void draw_text(cairo_t* cr, double x_px, double y_px, std::string_view text, double size_px,
               Align align, bool bold) {
  if (text.empty()) return;
  select_font(cr, size_px, bold);
  const std::string owned(text);
  cairo_text_extents_t extents;
  cairo_text_extents(cr, owned.c_str(), &extents);
  double x = x_px;
  if (align == Align::kCentre) x -= extents.x_advance / 2.0;
  if (align == Align::kRight) x -= extents.x_advance;
  cairo_move_to(cr, x, y_px);
  cairo_show_text(cr, owned.c_str());
  cairo_new_path(cr);
}

double text_width(cairo_t* cr, std::string_view text, double size_px, bool bold) {
  select_font(cr, size_px, bold);
  const std::string owned(text);
  cairo_text_extents_t extents;
  cairo_text_extents(cr, owned.c_str(), &extents);
  return extents.x_advance;
}

double fitted_size(cairo_t* cr, std::string_view text, double size_px, double max_width_px,
                   bool bold, double min_size_px) {
  const double width = text_width(cr, text, size_px, bold);
  if (width <= max_width_px || width <= 0.0) return size_px;
  // Text width scales with the font size, up to hinting: shrink proportionally, then step down.
  double size = std::max(min_size_px, std::floor(size_px * max_width_px / width * 2.0) / 2.0);
  while (size > min_size_px && text_width(cr, text, size, bold) > max_width_px) size -= 0.5;
  return size;
}

std::vector<std::string> wrap_text(cairo_t* cr, std::string_view text, double size_px,
                                   double max_width_px) {
  std::vector<std::string> lines;
  std::string line;
  std::size_t pos = 0;
  while (pos < text.size()) {
    const std::size_t space = text.find(' ', pos);
    const std::size_t end = space == std::string_view::npos ? text.size() : space;
    const std::string word(text.substr(pos, end - pos));
    pos = end + 1;
    if (word.empty()) continue;
    std::string candidate = line;
    if (!candidate.empty()) candidate += ' ';
    candidate += word;
    if (!line.empty() && text_width(cr, candidate, size_px) > max_width_px) {
      lines.push_back(line);
      line = word;
    } else {
      line = candidate;
    }
  }
  if (!line.empty()) lines.push_back(line);
  return lines;
}

bool append_ellipse(cairo_t* cr, const Vec2& centre_px, const Mat2& shape_px,
                    double min_semi_axis_px) {
  // Closed-form eigen decomposition of the symmetric 2 x 2 shape.
  const double a = shape_px(0, 0);
  const double b = 0.5 * (shape_px(0, 1) + shape_px(1, 0));
  const double d = shape_px(1, 1);
  if (!std::isfinite(a) || !std::isfinite(b) || !std::isfinite(d) || !centre_px.allFinite()) {
    return false;
  }
  const double mean = 0.5 * (a + d);
  const double radius = std::hypot(0.5 * (a - d), b);
  const double major = std::sqrt(std::max(mean + radius, 0.0));
  const double minor = std::sqrt(std::max(mean - radius, 0.0));
  if (major < min_semi_axis_px) return false;
  const double angle = 0.5 * std::atan2(2.0 * b, a - d);
  cairo_save(cr);
  cairo_translate(cr, centre_px.x(), centre_px.y());
  cairo_rotate(cr, angle);
  // A flat ellipse keeps a sliver of width so that the scale stays invertible.
  cairo_scale(cr, major, std::max(minor, 0.05));
  cairo_new_sub_path(cr);
  cairo_arc(cr, 0.0, 0.0, 1.0, 0.0, 2.0 * std::numbers::pi);
  cairo_close_path(cr);
  cairo_restore(cr);
  return true;
}

Mat2 to_pixel_shape(const ViewBox& box, const Mat2& shape_m) {
  // Pixel y runs against v, which only flips the sign of the off-diagonal term.
  const Vec2 scale(box.h_scale(), -box.v_scale());
  return scale.asDiagonal() * shape_m * scale.asDiagonal();
}

std::string format_tick(double value) {
  if (std::abs(value) < 1e-9) value = 0.0;
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%g", value);
  return buffer;
}

std::string format_fixed(double value, int decimals) { return fixed_decimals(value, decimals); }

std::string format_grouped(double value) {
  if (!std::isfinite(value)) return format_fixed(value, 0);
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.0f", std::abs(value));
  const std::string digits = buffer;
  std::string out;
  for (std::size_t n = 0; n < digits.size(); ++n) {
    if (n > 0 && (digits.size() - n) % 3 == 0) out += ',';
    out += digits[n];
  }
  return (value < 0.0 && digits != "0" ? "-" : "") + out;
}

double nice_step(double px_per_m, double min_px) {
  if (!(px_per_m > 0.0) || !std::isfinite(px_per_m)) return 1.0;
  const double min_step = min_px / px_per_m;
  double decade = std::pow(10.0, std::floor(std::log10(min_step)));
  for (;;) {
    for (const double mantissa : {1.0, 2.0, 5.0}) {
      if (mantissa * decade >= min_step * (1.0 - 1e-12)) return mantissa * decade;
    }
    decade *= 10.0;
  }
}

void append_polyline(cairo_t* cr, const ViewBox& box, const std::vector<Vec3>& points) {
  for (std::size_t a = 0; a < points.size(); ++a) {
    const Vec2 p = box.to_pixel(points[a].x(), points[a].y());
    if (a == 0) {
      cairo_move_to(cr, p.x(), p.y());
    } else {
      cairo_line_to(cr, p.x(), p.y());
    }
  }
}

void draw_axes(cairo_t* cr, const ViewBox& box, std::string_view h_label,
               std::string_view v_label) {
  constexpr double kTickPx = 5.0;
  constexpr double kTickFontPx = 12.0;
  constexpr double kLabelFontPx = 13.0;
  const Rgb ink{0, 0, 0};
  set_colour(cr, ink);
  cairo_set_line_width(cr, 1.0);
  cairo_set_dash(cr, nullptr, 0, 0.0);
  cairo_rectangle(cr, box.left_px, box.top_px, box.width_px, box.height_px);
  cairo_stroke(cr);
  const double bottom = box.top_px + box.height_px;

  const double h_step = nice_step(box.h_scale(), 55.0);
  for (double h = std::ceil(box.h_min_m / h_step - 1e-9) * h_step; h <= box.h_max_m + 1e-9;
       h += h_step) {
    const double x = box.to_pixel(h, box.v_min_m).x();
    cairo_move_to(cr, x, bottom);
    cairo_line_to(cr, x, bottom + kTickPx);
    cairo_stroke(cr);
    draw_text(cr, x, bottom + kTickPx + 13.0, format_tick(h), kTickFontPx, Align::kCentre);
  }
  const double v_step = nice_step(box.v_scale(), 30.0);
  for (double v = std::ceil(box.v_min_m / v_step - 1e-9) * v_step; v <= box.v_max_m + 1e-9;
       v += v_step) {
    const double y = box.to_pixel(box.h_min_m, v).y();
    cairo_move_to(cr, box.left_px, y);
    cairo_line_to(cr, box.left_px - kTickPx, y);
    cairo_stroke(cr);
    draw_text(cr, box.left_px - kTickPx - 3.0, y + 4.0, format_tick(v), kTickFontPx, Align::kRight);
  }
  draw_text(cr, box.left_px + box.width_px / 2.0, bottom + kTickPx + 30.0, h_label, kLabelFontPx,
            Align::kCentre);
  cairo_save(cr);
  cairo_translate(cr, box.left_px - 44.0, box.top_px + box.height_px / 2.0);
  cairo_rotate(cr, -std::numbers::pi / 2.0);
  draw_text(cr, 0.0, 0.0, v_label, kLabelFontPx, Align::kCentre);
  cairo_restore(cr);
}

Raster::Raster(int width, int height)
    : width_(std::max(width, 1)),
      height_(std::max(height, 1)),
      argb_(std::size_t(width_) * std::size_t(height_), 0u) {}

void Raster::set(int column, int row, const Rgb& colour) {
  if (column < 0 || row < 0 || column >= width_ || row >= height_) return;
  argb_[std::size_t(row) * std::size_t(width_) + std::size_t(column)] = opaque_argb(colour);
}

void Raster::draw(cairo_t* cr, const ViewBox& box) const {
  const SurfacePtr surface(cairo_image_surface_create(CAIRO_FORMAT_ARGB32, width_, height_));
  if (cairo_surface_status(surface.get()) != CAIRO_STATUS_SUCCESS) return;
  cairo_surface_flush(surface.get());
  unsigned char* data = cairo_image_surface_get_data(surface.get());
  const int stride = cairo_image_surface_get_stride(surface.get());
  for (int row = 0; row < height_; ++row) {
    std::memcpy(data + std::ptrdiff_t(row) * stride, argb_.data() + std::size_t(row) * width_,
                std::size_t(width_) * sizeof(std::uint32_t));
  }
  cairo_surface_mark_dirty(surface.get());

  cairo_pattern_t* pattern = cairo_pattern_create_for_surface(surface.get());
  cairo_pattern_set_filter(pattern, CAIRO_FILTER_NEAREST);
  cairo_matrix_t matrix;
  const double sx = width_ / box.width_px;
  const double sy = height_ / box.height_px;
  cairo_matrix_init(&matrix, sx, 0.0, 0.0, sy, -box.left_px * sx, -box.top_px * sy);
  cairo_pattern_set_matrix(pattern, &matrix);
  cairo_save(cr);
  cairo_set_source(cr, pattern);
  cairo_rectangle(cr, box.left_px, box.top_px, box.width_px, box.height_px);
  cairo_fill(cr);
  cairo_restore(cr);
  cairo_pattern_destroy(pattern);
}

}  // namespace corridor::report_detail
