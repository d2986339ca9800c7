#include "corridor/city/voxelize.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <utility>
#include <vector>

#include "shell_check.h"

namespace corridor::city {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// `v` clamped to [lo, hi] before it becomes an int: coordinates far outside the lattice (or
// infinite: "below everything") must not overflow the conversion.
int clamped_index(double v, int lo, int hi) {
  if (!(v > double(lo))) return lo;
  if (!(v < double(hi))) return hi;
  return int(v);
}

// A surface's plane z = c.z - (n.x (x - c.x) + n.y (y - c.y)) / n.z, clamped to its z range.
struct Plane {
  Vec3 centre = Vec3::Zero();
  Vec3 normal = Vec3::Zero();
  double z_min = 0.0;
  double z_max = 0.0;
  double z(double x, double y) const {
    const double v =
        centre.z() - (normal.x() * (x - centre.x()) + normal.y() * (y - centre.y())) / normal.z();
    return std::clamp(v, z_min, z_max);
  }
};

// One edge with its endpoints in canonical order (lower y first, then lower x), so that every
// polygon sharing it computes bit-identical crossings.
struct Edge {
  Vec2 lo;
  Vec2 hi;
};

// Calls visit(i, j, z) for every lattice column (x_i, y_j) inside the xy projection of
// `surface` (even-odd over all its rings), z the surface's height there. Ties as if the column
// sat at (x_i + e, y_j + e^2): a vertex on the row counts as below it, a crossing at x_i as left.
template <class Visit>
void scan_surface(const CitySurface& surface, const LatticeGeometry& g, std::vector<Edge>& edges,
                  std::vector<double>& xs, Visit&& visit) {
  const Vec3 n = detail::newell_normal(surface.outer);
  if (n.z() == 0.0) return;  // vertical: no column is inside it
  Plane plane;
  plane.normal = n;
  plane.z_min = std::numeric_limits<double>::infinity();
  plane.z_max = -plane.z_min;
  Vec2 lo(std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity());
  Vec2 hi = -lo;
  edges.clear();
  auto add_ring = [&](const std::vector<Vec3>& ring) {
    for (std::size_t a = 0; a < ring.size(); ++a) {
      const Vec3& p = ring[a];
      const Vec3& q = ring[(a + 1) % ring.size()];
      plane.centre += p;
      plane.z_min = std::min(plane.z_min, p.z());
      plane.z_max = std::max(plane.z_max, p.z());
      lo = lo.cwiseMin(p.head<2>());
      hi = hi.cwiseMax(p.head<2>());
      if (p.y() == q.y()) continue;  // never crosses a row under the tie rule
      const bool p_first = p.y() < q.y();
      edges.push_back({p_first ? p.head<2>() : q.head<2>(), p_first ? q.head<2>() : p.head<2>()});
    }
  };
  std::size_t count = 0;
  add_ring(surface.outer);
  count += surface.outer.size();
  for (const std::vector<Vec3>& ring : surface.inner) {
    add_ring(ring);
    count += ring.size();
  }
  plane.centre /= double(count);
  const double ox = g.origin.x();
  const double oy = g.origin.y();
  const double dx = g.resolution.x();
  const double dy = g.resolution.y();
  // Rows with lo.y <= y_j < hi.y can be crossed (the half-open rule), columns with x inside.
  if (hi.y() < oy || hi.x() < ox || lo.y() > oy + (g.size.j - 1) * dy ||
      lo.x() > ox + (g.size.i - 1) * dx) {
    return;
  }
  const int j0 = clamped_index(std::ceil((lo.y() - oy) / dy), 0, g.size.j - 1);
  const int j1 = clamped_index(std::floor((hi.y() - oy) / dy), 0, g.size.j - 1);
  const int i_min = clamped_index(std::ceil((lo.x() - ox) / dx), 0, g.size.i - 1);
  const int i_max = clamped_index(std::floor((hi.x() - ox) / dx), 0, g.size.i - 1);
  if (j0 > j1 || i_min > i_max) return;
  for (int j = j0; j <= j1; ++j) {
    const double y = oy + j * dy;
    xs.clear();
    for (const Edge& e : edges) {
      if (!(e.lo.y() <= y && y < e.hi.y())) continue;
      xs.push_back(e.lo.x() + (y - e.lo.y()) * (e.hi.x() - e.lo.x()) / (e.hi.y() - e.lo.y()));
    }
    std::sort(xs.begin(), xs.end());
    for (std::size_t a = 0; a + 1 < xs.size(); a += 2) {
      // Inside: xs[a] <= x_i < xs[a + 1].
      const int i0 = clamped_index(std::ceil((xs[a] - ox) / dx), i_min, i_max + 1);
      const int i1 = clamped_index(std::ceil((xs[a + 1] - ox) / dx) - 1.0, i_min - 1, i_max);
      for (int i = i0; i <= i1; ++i) {
        const double x = ox + i * dx;
        // ceil on the quotient may be one off near a crossing: check the rule exactly.
        if (x < xs[a] || !(x < xs[a + 1])) continue;
        visit(i, j, plane.z(x, y));
      }
      if (i0 - 1 >= i_min && ox + (i0 - 1) * dx >= xs[a] && ox + (i0 - 1) * dx < xs[a + 1]) {
        visit(i0 - 1, j, plane.z(ox + (i0 - 1) * dx, y));
      }
      if (i1 + 1 <= i_max && ox + (i1 + 1) * dx >= xs[a] && ox + (i1 + 1) * dx < xs[a + 1]) {
        visit(i1 + 1, j, plane.z(ox + (i1 + 1) * dx, y));
      }
    }
  }
}

// One Sutherland-Hodgman step: the part of the polygon `in` with (axis coordinate - bound) of the
// sign `keep_above` says, boundary included.
void clip_half_space(const std::vector<Vec3>& in, std::vector<Vec3>& out, int axis, double bound,
                     bool keep_above) {
  out.clear();
  const std::size_t n = in.size();
  for (std::size_t a = 0; a < n; ++a) {
    const Vec3& p = in[a];
    const Vec3& q = in[(a + 1) % n];
    const double dp = keep_above ? p[axis] - bound : bound - p[axis];
    const double dq = keep_above ? q[axis] - bound : bound - q[axis];
    if (dp >= 0.0) out.push_back(p);
    if ((dp >= 0.0) != (dq >= 0.0)) out.push_back(p + (dp / (dp - dq)) * (q - p));
  }
}

// A column's closed prism [x0, x1] x [y0, y1] (all heights).
struct Prism {
  double x0, x1, y0, y1;
};

// `ring` clipped to the prism into `out` (empty when they do not meet); `tmp` is scratch.
void clip_to_prism(const std::vector<Vec3>& ring, const Prism& prism, std::vector<Vec3>& out,
                   std::vector<Vec3>& tmp) {
  clip_half_space(ring, tmp, 0, prism.x0, true);
  clip_half_space(tmp, out, 0, prism.x1, false);
  clip_half_space(out, tmp, 1, prism.y0, true);
  clip_half_space(tmp, out, 1, prism.y1, false);
}

double xy_area(const std::vector<Vec3>& ring) {
  double twice = 0.0;
  for (std::size_t a = 0; a < ring.size(); ++a) {
    const Vec3& p = ring[a];
    const Vec3& q = ring[(a + 1) % ring.size()];
    twice += p.x() * q.y() - q.x() * p.y();
  }
  return 0.5 * std::abs(twice);
}

struct CellScratch {
  std::vector<Vec3> clipped;
  std::vector<Vec3> tmp;
  std::vector<Vec3> rect;
};

// Calls visit(i, j, z_lo, z_hi) for every lattice column whose closed prism meets `surface`,
// [z_lo, z_hi] the heights of the surface inside that prism. A non-vertical surface whose hole
// covers the whole prism does not meet it (a vertical one keeps its holes filled: conservative).
template <class Visit>
void clip_surface_to_columns(const CitySurface& surface, const LatticeGeometry& g,
                             CellScratch& scratch, Visit&& visit) {
  if (surface.outer.size() < 3) return;
  Vec2 lo(std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity());
  Vec2 hi = -lo;
  for (const Vec3& p : surface.outer) {
    lo = lo.cwiseMin(p.head<2>());
    hi = hi.cwiseMax(p.head<2>());
  }
  if (!lo.allFinite() || !hi.allFinite()) return;
  const double ox = g.origin.x();
  const double oy = g.origin.y();
  const double dx = g.resolution.x();
  const double dy = g.resolution.y();
  // Columns whose prism [x_i - dx/2, x_i + dx/2] meets [lo.x, hi.x], and the same in y.
  const double i_lo = std::ceil((lo.x() - ox) / dx - 0.5);
  const double i_hi = std::floor((hi.x() - ox) / dx + 0.5);
  const double j_lo = std::ceil((lo.y() - oy) / dy - 0.5);
  const double j_hi = std::floor((hi.y() - oy) / dy + 0.5);
  if (i_hi < 0.0 || j_hi < 0.0 || i_lo > double(g.size.i - 1) || j_lo > double(g.size.j - 1)) {
    return;
  }
  const int i0 = clamped_index(i_lo, 0, g.size.i - 1);
  const int i1 = clamped_index(i_hi, 0, g.size.i - 1);
  const int j0 = clamped_index(j_lo, 0, g.size.j - 1);
  const int j1 = clamped_index(j_hi, 0, g.size.j - 1);
  const bool vertical = detail::newell_normal(surface.outer).z() == 0.0;
  const bool check_holes = !vertical && !surface.inner.empty();
  for (int j = j0; j <= j1; ++j) {
    for (int i = i0; i <= i1; ++i) {
      const double x = ox + i * dx;
      const double y = oy + j * dy;
      const Prism prism{x - 0.5 * dx, x + 0.5 * dx, y - 0.5 * dy, y + 0.5 * dy};
      clip_to_prism(surface.outer, prism, scratch.clipped, scratch.tmp);
      if (scratch.clipped.empty()) continue;
      double z_lo = std::numeric_limits<double>::infinity();
      double z_hi = -z_lo;
      for (const Vec3& p : scratch.clipped) {
        z_lo = std::min(z_lo, p.z());
        z_hi = std::max(z_hi, p.z());
      }
      if (check_holes) {
        bool in_hole = false;
        for (const std::vector<Vec3>& hole : surface.inner) {
          // The hole covers the prism when its part inside has the prism's whole area.
          clip_to_prism(hole, prism, scratch.rect, scratch.tmp);
          if (!scratch.rect.empty() && xy_area(scratch.rect) >= dx * dy * (1.0 - 1e-9)) {
            in_hole = true;
            break;
          }
        }
        if (in_hole) continue;
      }
      visit(i, j, z_lo, z_hi);
    }
  }
}

struct Crossing {
  std::uint32_t column;
  double z;
  bool operator<(const Crossing& o) const {
    return column != o.column ? column < o.column : z < o.z;
  }
};

// Inside intervals of one object, per column.
struct Interval {
  std::uint32_t column;
  double z_in;
  double z_out;
};

struct Scratch {
  std::vector<Edge> edges;
  std::vector<double> xs;
  std::vector<Crossing> crossings;
};

std::pair<double, double> height_range(const CitySolid& solid) {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -lo;
  for (const CitySurface& s : solid.surfaces) {
    for (const Vec3& p : s.outer) {
      lo = std::min(lo, p.z());
      hi = std::max(hi, p.z());
    }
  }
  return {lo, hi};
}

void solid_intervals(const CitySolid& solid, const LatticeGeometry& g, Scratch& scratch,
                     std::vector<Interval>& out, std::size_t& open_columns) {
  std::vector<Crossing>& c = scratch.crossings;
  c.clear();
  for (const CitySurface& s : solid.surfaces) {
    scan_surface(s, g, scratch.edges, scratch.xs, [&](int i, int j, double z) {
      c.push_back({std::uint32_t(g.column(i, j)), z});
    });
  }
  if (c.empty()) return;
  std::sort(c.begin(), c.end());
  const auto [floor_z, top_z] = height_range(solid);
  for (std::size_t a = 0; a < c.size();) {
    std::size_t b = a;
    while (b < c.size() && c[b].column == c[a].column) ++b;
    if ((b - a) % 2 == 0) {
      for (std::size_t k = a; k < b; k += 2) out.push_back({c[a].column, c[k].z, c[k + 1].z});
    } else {
      // Open over this column (a missing floor or roof face): the solid's full height, so that
      // a defect of the data never makes an obstacle smaller.
      out.push_back({c[a].column, floor_z, top_z});
      ++open_columns;
    }
    a = b;
  }
}

// kCell: per column, the heights of the solid's boundary inside the column's prism, as one
// interval (the hull: the solid within the prism reaches no higher or lower).
void solid_cell_intervals(const CitySolid& solid, const LatticeGeometry& g, CellScratch& scratch,
                          std::vector<Interval>& out) {
  const std::size_t first = out.size();
  for (const CitySurface& s : solid.surfaces) {
    clip_surface_to_columns(s, g, scratch, [&](int i, int j, double z_lo, double z_hi) {
      out.push_back({std::uint32_t(g.column(i, j)), z_lo, z_hi});
    });
  }
  std::sort(out.begin() + std::ptrdiff_t(first), out.end(),
            [](const Interval& a, const Interval& b) { return a.column < b.column; });
  std::size_t w = first;
  for (std::size_t r = first; r < out.size(); ++r) {
    if (w > first && out[w - 1].column == out[r].column) {
      out[w - 1].z_in = std::min(out[w - 1].z_in, out[r].z_in);
      out[w - 1].z_out = std::max(out[w - 1].z_out, out[r].z_out);
    } else {
      out[w++] = out[r];
    }
  }
  out.resize(w);
}

// Node range [k0, k1] whose centres lie in [z_lo, z_hi] (boundaries included, up to rounding).
std::pair<int, int> node_range(double z_lo, double z_hi, const LatticeGeometry& g) {
  const double tol = 1e-9;
  const double dz = g.resolution.z();
  const int k0 = clamped_index(std::ceil((z_lo - g.origin.z()) / dz - tol), 0, g.size.k);
  const int k1 = clamped_index(std::floor((z_hi - g.origin.z()) / dz + tol), -1, g.size.k - 1);
  return {k0, k1};
}

bool overlaps_lattice(const CityBox& box, const LatticeGeometry& g) {
  const Vec3 top = g.position(NodeIndex{g.size.i - 1, g.size.j - 1, g.size.k - 1});
  return !box.empty && box.min.x() <= top.x() && box.max.x() >= g.origin.x() &&
         box.min.y() <= top.y() && box.max.y() >= g.origin.y();
}

// Columns without ground take the ground of the nearest column with one (4-connected breadth
// first, the lower height where two meet in the same step).
std::size_t fill_nearest(std::vector<double>& ground, const LatticeGeometry& g) {
  std::vector<std::uint32_t> frontier;
  for (std::size_t c = 0; c < ground.size(); ++c) {
    if (!std::isnan(ground[c])) frontier.push_back(std::uint32_t(c));
  }
  std::size_t filled = 0;
  std::vector<std::uint32_t> next;
  std::vector<double> candidate(ground.size(), kNaN);
  while (!frontier.empty()) {
    next.clear();
    for (const std::uint32_t c : frontier) {
      const int i = int(c % std::uint32_t(g.size.i));
      const int j = int(c / std::uint32_t(g.size.i));
      const int ni[4] = {i - 1, i + 1, i, i};
      const int nj[4] = {j, j, j - 1, j + 1};
      for (int d = 0; d < 4; ++d) {
        if (ni[d] < 0 || nj[d] < 0 || ni[d] >= g.size.i || nj[d] >= g.size.j) continue;
        const std::size_t m = g.column(ni[d], nj[d]);
        if (!std::isnan(ground[m])) continue;
        if (std::isnan(candidate[m])) {
          next.push_back(std::uint32_t(m));
          candidate[m] = ground[c];
        } else {
          candidate[m] = std::min(candidate[m], ground[c]);
        }
      }
    }
    for (const std::uint32_t m : next) ground[m] = candidate[m];
    filled += next.size();
    std::sort(next.begin(), next.end());
    frontier.swap(next);
  }
  return filled;
}

std::string box_text(double x0, double y0, double x1, double y1) {
  std::ostringstream out;
  out << "x " << x0 << " .. " << x1 << ", y " << y0 << " .. " << y1;
  return out.str();
}

}  // namespace

std::string_view to_string(VoxelRule rule) { return rule == VoxelRule::kCell ? "cell" : "centre"; }

Result<VoxelizeReport> voxelize(const CityModel& model, OccupancyMap& map,
                                const VoxelizeOptions& options) {
  const LatticeGeometry& g = map.geometry();
  VoxelizeReport report;
  bool any_overlap = model.objects.empty();
  for (const CityObject& o : model.objects) {
    if (overlaps_lattice(object_box(o), g)) {
      any_overlap = true;
      break;
    }
  }
  if (!any_overlap) {
    const Vec3 top = g.position(NodeIndex{g.size.i - 1, g.size.j - 1, g.size.k - 1});
    return make_error(
        ErrorCode::kInvalidInput,
        model.source_file + ": no object overlaps the lattice (model " +
            box_text(model.box.min.x(), model.box.min.y(), model.box.max.x(), model.box.max.y()) +
            "; lattice " + box_text(g.origin.x(), g.origin.y(), top.x(), top.y()) +
            "): was the model translated into the lattice's frame?");
  }

  const bool cells = options.rule == VoxelRule::kCell;
  // kCell: a node whose cell meets [z_lo, z_hi] is one whose centre lies within half a
  // resolution of it.
  const double half_dz = cells ? 0.5 * g.resolution.z() : 0.0;
  Scratch scratch;
  CellScratch cell_scratch;
  // Inside intervals per object (solids), and sheet crossings per object (kCell: sheet
  // intervals, in `sheet_cells`).
  std::vector<std::vector<Interval>> intervals(model.objects.size());
  std::vector<std::vector<Crossing>> sheets(model.objects.size());
  std::vector<std::vector<Interval>> sheet_cells(model.objects.size());
  // kCell: how many intervals of each object the centre rule gave (the rest are the cells').
  std::vector<std::size_t> centre_intervals(model.objects.size(), 0);
  std::vector<double> ground(g.column_count(), kNaN);
  std::vector<double> building_ground(g.column_count(), kNaN);
  for (std::size_t n = 0; n < model.objects.size(); ++n) {
    if (stop_requested(options.stop, "city map voxelization")) {
      return make_error(ErrorCode::kBudgetExceeded, options.stop->message());
    }
    const CityObject& o = model.objects[n];
    if (!overlaps_lattice(object_box(o), g)) continue;
    for (const CitySolid& s : o.solids) {
      solid_intervals(s, g, scratch, intervals[n], report.open_columns);
    }
    centre_intervals[n] = intervals[n].size();
    if (cells) {
      for (const CitySolid& s : o.solids) solid_cell_intervals(s, g, cell_scratch, intervals[n]);
    }
    if (o.label == Label::kBuilding && o.ground_z) {
      for (const Interval& v : intervals[n]) {
        double& b = building_ground[v.column];
        b = std::isnan(b) ? *o.ground_z : std::min(b, *o.ground_z);
      }
    }
    if (o.flat_role == FlatRole::kOutline) continue;
    for (const CitySurface& s : o.flat_surfaces) {
      if (cells) {
        clip_surface_to_columns(s, g, cell_scratch, [&](int i, int j, double z_lo, double z_hi) {
          const std::size_t c = g.column(i, j);
          if (o.flat_role == FlatRole::kGround) {
            ground[c] = std::isnan(ground[c]) ? z_hi : std::max(ground[c], z_hi);
          } else {
            sheet_cells[n].push_back({std::uint32_t(c), z_lo, z_hi});
          }
        });
        continue;
      }
      scan_surface(s, g, scratch.edges, scratch.xs, [&](int i, int j, double z) {
        const std::size_t c = g.column(i, j);
        if (o.flat_role == FlatRole::kGround) {
          ground[c] = std::isnan(ground[c]) ? z : std::max(ground[c], z);
        } else {
          sheets[n].push_back({std::uint32_t(c), z});
        }
      });
    }
  }

  if (options.mark_terrain) {
    for (std::size_t c = 0; c < ground.size(); ++c) {
      if (!std::isnan(ground[c])) {
        ++report.columns_ground_surface;
      } else if (!std::isnan(building_ground[c])) {
        ground[c] = building_ground[c];
        ++report.columns_ground_building;
      }
    }
    report.columns_ground_nearest = fill_nearest(ground, g);
    const double fallback =
        options.default_ground_z.value_or(model.box.empty ? 0.0 : model.box.min.z());
    for (double& z : ground) {
      if (std::isnan(z)) {
        z = fallback;
        ++report.columns_ground_default;
      }
    }
    for (int j = 0; j < g.size.j; ++j) {
      for (int i = 0; i < g.size.i; ++i) {
        const double z = ground[g.column(i, j)];
        map.set_terrain_elevation(i, j, z);
        const auto [k0, k1] = node_range(-std::numeric_limits<double>::infinity(), z + half_dz, g);
        for (int k = k0; k <= k1; ++k) map.set_label(g.id({i, j, k}), Label::kGround);
      }
    }
  }

  // kCell: the nodes the centre rule alone labels, to count what the cells add.
  std::vector<bool> by_centre(cells ? g.node_count() : 0, false);
  // Other objects first, buildings last: a building's node is a building whatever else is there.
  for (const Label pass : {Label::kOther, Label::kBuilding}) {
    for (std::size_t n = 0; n < model.objects.size(); ++n) {
      const CityObject& o = model.objects[n];
      if (o.label != pass) continue;
      bool labelled = false;
      for (std::size_t a = 0; a < intervals[n].size(); ++a) {
        const Interval& v = intervals[n][a];
        const int i = int(v.column % std::uint32_t(g.size.i));
        const int j = int(v.column / std::uint32_t(g.size.i));
        const bool centre = a < centre_intervals[n];
        const double pad = centre ? 0.0 : half_dz;
        const auto [k0, k1] = node_range(v.z_in - pad, v.z_out + pad, g);
        for (int k = k0; k <= k1; ++k) {
          const NodeId id = g.id({i, j, k});
          map.set_label(id, o.label);
          if (cells && centre) by_centre[id] = true;
        }
        labelled = labelled || k0 <= k1;
      }
      for (const Interval& v : sheet_cells[n]) {
        const int i = int(v.column % std::uint32_t(g.size.i));
        const int j = int(v.column / std::uint32_t(g.size.i));
        const auto [k0, k1] = node_range(v.z_in - half_dz, v.z_out + half_dz, g);
        for (int k = k0; k <= k1; ++k) {
          const NodeId id = g.id({i, j, k});
          if (map.label(id) != Label::kBuilding) map.set_label(id, o.label);
        }
        labelled = labelled || k0 <= k1;
      }
      for (const Crossing& c : sheets[n]) {
        const int i = int(c.column % std::uint32_t(g.size.i));
        const int j = int(c.column / std::uint32_t(g.size.i));
        const double kz = std::round((c.z - g.origin.z()) / g.resolution.z());
        if (!(kz >= 0.0 && kz < double(g.size.k))) continue;
        const int k = int(kz);
        const NodeId id = g.id({i, j, k});
        if (map.label(id) != Label::kBuilding) map.set_label(id, o.label);
        labelled = true;
      }
      report.objects_in_lattice += labelled ? 1 : 0;
    }
  }
  if (cells) {
    // Only solids' nodes are counted against the centre rule (sheets had no centre volume).
    for (NodeId id = 0; id < NodeId(g.node_count()); ++id) {
      const Label l = map.label(id);
      if ((l == Label::kBuilding || l == Label::kOther) && !by_centre[id]) ++report.cell_only_nodes;
    }
    map.set_occupied_cell_half_extent(0.5 * g.resolution);
  }

  for (const Label l : map.labels()) {
    switch (l) {
      case Label::kBuilding:
        ++report.building_nodes;
        break;
      case Label::kOther:
        ++report.other_nodes;
        break;
      case Label::kGround:
        ++report.ground_nodes;
        break;
      case Label::kFree:
        ++report.free_nodes;
        break;
    }
  }
  return report;
}

}  // namespace corridor::city
