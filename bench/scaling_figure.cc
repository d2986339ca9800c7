// The scaling figure of docs/performance.md (issue 16): planning time and peak memory of TEST4
// joint against lattice size, drawn from the table scripts/scaling.sh measures.
//
// Input: a tab-separated file with a header line and one row per lattice:
//   label  nodes  setup_s  search_s  total_s  peak_rss_mib  status
// Output: a PNG of two log-log panels (time against nodes, memory against nodes), one point per
// row with its label, the time split into set-up and total.
//
// usage: scaling_figure TABLE.tsv FIGURE.png [CAPTION]   (the caption: the machine and its load)
#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

namespace {

struct Row {
  std::string label;
  double nodes = 0.0;
  double setup_s = 0.0;
  double search_s = 0.0;
  double total_s = 0.0;
  double peak_mib = 0.0;
  std::string status;
};

bool read_rows(const std::string& path, std::vector<Row>& rows, std::string& error) {
  std::ifstream in(path);
  if (!in) {
    error = path + ": cannot be read";
    return false;
  }
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (number == 1 || line.empty()) continue;  // header
    std::istringstream fields(line);
    Row r;
    if (!(fields >> r.label >> r.nodes >> r.setup_s >> r.search_s >> r.total_s >> r.peak_mib >>
          r.status) ||
        !(r.nodes > 0.0) || !(r.total_s > 0.0) || !(r.peak_mib > 0.0)) {
      error = path + ":" + std::to_string(number) +
              ": expected label, nodes, setup_s, search_s, total_s, peak_rss_mib (positive) and "
              "status";
      return false;
    }
    rows.push_back(r);
  }
  if (rows.empty()) {
    error = path + ": no rows";
    return false;
  }
  return true;
}

// A log-log panel over [x0, x1] x [y0, y1] (data units) drawn into the box (left, top, w, h).
struct Panel {
  double left, top, width, height;
  double x0, x1, y0, y1;
  double px(double x) const {
    return left + width * (std::log10(x) - std::log10(x0)) / (std::log10(x1) - std::log10(x0));
  }
  double py(double y) const {
    return top + height -
           height * (std::log10(y) - std::log10(y0)) / (std::log10(y1) - std::log10(y0));
  }
};

void decade_bounds(double lo, double hi, double& d0, double& d1) {
  d0 = std::pow(10.0, std::floor(std::log10(lo)));
  d1 = std::pow(10.0, std::ceil(std::log10(hi)));
  if (d1 <= d0) d1 = d0 * 10.0;
}

std::string tick_text(double v) {
  char buffer[32];
  if (v >= 1e6) {
    std::snprintf(buffer, sizeof buffer, "%gM", v / 1e6);
  } else if (v >= 1e3) {
    std::snprintf(buffer, sizeof buffer, "%gk", v / 1e3);
  } else {
    std::snprintf(buffer, sizeof buffer, "%g", v);
  }
  return buffer;
}

void draw_axes(cairo_t* cr, const Panel& p, const std::string& x_title, const std::string& y_title,
               const std::string& title) {
  cairo_set_source_rgb(cr, 0.85, 0.85, 0.85);
  cairo_set_line_width(cr, 1.0);
  for (double d = p.x0; d <= p.x1 * 1.0001; d *= 10.0) {
    cairo_move_to(cr, p.px(d), p.top);
    cairo_line_to(cr, p.px(d), p.top + p.height);
  }
  for (double d = p.y0; d <= p.y1 * 1.0001; d *= 10.0) {
    cairo_move_to(cr, p.left, p.py(d));
    cairo_line_to(cr, p.left + p.width, p.py(d));
  }
  cairo_stroke(cr);
  cairo_set_source_rgb(cr, 0.0, 0.0, 0.0);
  cairo_rectangle(cr, p.left, p.top, p.width, p.height);
  cairo_stroke(cr);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, 12.0);
  cairo_text_extents_t e;
  for (double d = p.x0; d <= p.x1 * 1.0001; d *= 10.0) {
    const std::string t = tick_text(d);
    cairo_text_extents(cr, t.c_str(), &e);
    cairo_move_to(cr, p.px(d) - e.width / 2.0, p.top + p.height + 16.0);
    cairo_show_text(cr, t.c_str());
  }
  for (double d = p.y0; d <= p.y1 * 1.0001; d *= 10.0) {
    const std::string t = tick_text(d);
    cairo_text_extents(cr, t.c_str(), &e);
    cairo_move_to(cr, p.left - e.width - 6.0, p.py(d) + e.height / 2.0);
    cairo_show_text(cr, t.c_str());
  }
  cairo_text_extents(cr, x_title.c_str(), &e);
  cairo_move_to(cr, p.left + (p.width - e.width) / 2.0, p.top + p.height + 36.0);
  cairo_show_text(cr, x_title.c_str());
  cairo_save(cr);
  cairo_text_extents(cr, y_title.c_str(), &e);
  cairo_move_to(cr, p.left - 48.0, p.top + (p.height + e.width) / 2.0);
  cairo_rotate(cr, -std::numbers::pi / 2.0);
  cairo_show_text(cr, y_title.c_str());
  cairo_restore(cr);
  cairo_set_font_size(cr, 14.0);
  cairo_move_to(cr, p.left, p.top - 10.0);
  cairo_show_text(cr, title.c_str());
}

void draw_series(cairo_t* cr, const Panel& p, const std::vector<Row>& rows, double Row::*value,
                 double r, double g, double b, bool labels) {
  cairo_set_source_rgb(cr, r, g, b);
  cairo_set_line_width(cr, 2.0);
  bool first = true;
  for (const Row& row : rows) {
    if (!(row.*value > 0.0)) continue;
    if (first) {
      cairo_move_to(cr, p.px(row.nodes), p.py(row.*value));
    } else {
      cairo_line_to(cr, p.px(row.nodes), p.py(row.*value));
    }
    first = false;
  }
  cairo_stroke(cr);
  cairo_set_font_size(cr, 11.0);
  for (const Row& row : rows) {
    if (!(row.*value > 0.0)) continue;
    cairo_arc(cr, p.px(row.nodes), p.py(row.*value), 4.0, 0.0, 2.0 * std::numbers::pi);
    cairo_fill(cr);
    if (labels) {
      const std::string t = row.label + (row.status == "found" ? "" : " (" + row.status + ")");
      cairo_text_extents_t e;
      cairo_text_extents(cr, t.c_str(), &e);
      // Labels near the right edge go to the left of their point.
      const double x = p.px(row.nodes) + 6.0 + e.width > p.left + p.width
                           ? p.px(row.nodes) - 6.0 - e.width
                           : p.px(row.nodes) + 6.0;
      cairo_move_to(cr, x, p.py(row.*value) - 6.0);
      cairo_show_text(cr, t.c_str());
    }
  }
}

void legend(cairo_t* cr, double x, double y, const std::string& text, double r, double g,
            double b) {
  cairo_set_source_rgb(cr, r, g, b);
  cairo_arc(cr, x, y - 4.0, 4.0, 0.0, 2.0 * std::numbers::pi);
  cairo_fill(cr);
  cairo_set_source_rgb(cr, 0.0, 0.0, 0.0);
  cairo_set_font_size(cr, 12.0);
  cairo_move_to(cr, x + 10.0, y);
  cairo_show_text(cr, text.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3 && argc != 4) {
    std::cerr << "usage: scaling_figure TABLE.tsv FIGURE.png [CAPTION]\n";
    return 1;
  }
  std::vector<Row> rows;
  std::string error;
  if (!read_rows(argv[1], rows, error)) {
    std::cerr << "scaling_figure: " << error << "\n";
    return 1;
  }
  std::sort(rows.begin(), rows.end(), [](const Row& a, const Row& b) { return a.nodes < b.nodes; });
  double n0 = 0.0, n1 = 0.0, t0 = 0.0, t1 = 0.0, m0 = 0.0, m1 = 0.0;
  double t_min = rows.front().total_s, t_max = rows.front().total_s;
  double m_min = rows.front().peak_mib, m_max = rows.front().peak_mib;
  for (const Row& row : rows) {
    t_max = std::max(t_max, row.total_s);
    t_min = std::min(t_min, row.total_s);
    if (row.setup_s > 0.0) t_min = std::min(t_min, row.setup_s);
    m_min = std::min(m_min, row.peak_mib);
    m_max = std::max(m_max, row.peak_mib);
  }
  decade_bounds(rows.front().nodes, rows.back().nodes, n0, n1);
  decade_bounds(t_min, t_max, t0, t1);
  decade_bounds(m_min, m_max, m0, m1);

  const int width = 1100, height = 500;
  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height);
  cairo_t* cr = cairo_create(surface);
  cairo_set_source_rgb(cr, 1.0, 1.0, 1.0);
  cairo_paint(cr);
  const Panel time_panel{80.0, 50.0, 420.0, 340.0, n0, n1, t0, t1};
  const Panel memory_panel{640.0, 50.0, 420.0, 340.0, n0, n1, m0, m1};
  draw_axes(cr, time_panel, "lattice nodes", "seconds (wall clock)", "Planning time, TEST4 joint");
  draw_axes(cr, memory_panel, "lattice nodes", "MiB", "Peak memory (RSS of the command)");
  draw_series(cr, time_panel, rows, &Row::setup_s, 0.55, 0.55, 0.55, false);
  draw_series(cr, time_panel, rows, &Row::total_s, 0.10, 0.35, 0.75, true);
  draw_series(cr, memory_panel, rows, &Row::peak_mib, 0.80, 0.30, 0.10, true);
  legend(cr, 90.0, 450.0, "total (set-up + search + smoothing)", 0.10, 0.35, 0.75);
  legend(cr, 360.0, 450.0, "set-up (maps, availability, cost-to-go)", 0.55, 0.55, 0.55);
  legend(cr, 650.0, 450.0, "maximum resident set size", 0.80, 0.30, 0.10);
  if (argc == 4) {
    cairo_set_font_size(cr, 11.0);
    cairo_set_source_rgb(cr, 0.3, 0.3, 0.3);
    cairo_move_to(cr, 90.0, 480.0);
    cairo_show_text(cr, argv[3]);
  }
  cairo_destroy(cr);
  const cairo_status_t status = cairo_surface_write_to_png(surface, argv[2]);
  cairo_surface_destroy(surface);
  if (status != CAIRO_STATUS_SUCCESS) {
    std::cerr << "scaling_figure: " << argv[2] << ": cannot be written ("
              << cairo_status_to_string(status) << ")\n";
    return 4;
  }
  return 0;
}
