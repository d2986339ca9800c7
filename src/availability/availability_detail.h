// Building blocks shared by the availability sources; not part of the public interface.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "corridor/availability/availability_maps.h"
#include "corridor/core/stop.h"
#include "corridor/core/types.h"
#include "corridor/map/lattice.h"

namespace corridor::availability_detail {

inline constexpr int kSectorCount = 72;  // 5 deg azimuth sectors (docs/model.md section 2)
inline constexpr int kPlaneCount = kSectorCount / 2;

// Sector of the horizontal bearing (dx, dy), anticlockwise from +x. A bearing that lies on a
// sector boundary up to rounding (the axes and diagonals of a square lattice) belongs to the
// sector that starts there, as the half-open intervals [5s, 5s + 5) of docs/model.md say.
int bearing_sector(double dx, double dy);

// Sky-view angle (radians) from the largest elevation tangent of each sector (0 when the sector
// is clear or everything in it lies below): min over planes of pi - theta(s) - theta(s + 36).
double sky_view_from_tangents(const std::array<double, kSectorCount>& tangents);

// Precomputed sky view over the whole lattice, evaluated one row of columns (fixed j) at a time.
// Each node column visits the obstacle columns through a pyramid of the columns' top layers
// (tiles of 2^L x 2^L columns, nearest first): a tile is skipped when the largest elevation
// tangent any of its columns could give (its highest top at its nearest distance) does not exceed
// the tangents already found in the sectors it spans, at every layer it could raise. The
// columns that are visited update the tangents with the same arithmetic as visiting all of
// them, and a skipped one could only have left a maximum unchanged, so the result is the same to
// the bit as the all-pairs scan (which is O(columns^2) and took minutes at 1000 x 1000 columns).
class SkyViewField {
 public:
  explicit SkyViewField(const OccupancyMap& map);
  // Writes the sky view (radians) of every node (i, j, k) of the columns (., j) into
  // row[k * size.i + i] (row: size.i * size.k values); occupied nodes get 0.
  // Ends early (the row's later nodes left as they were) when `stop` says so; polled per column.
  void compute_row(int j, std::span<double> row, const StopCondition* stop = nullptr) const;
  // The GPS decision of every node of the columns (., j), into row[k * size.i + i]: bounds on
  // the angle compute_row gives, that decide `angle > threshold_rad` the same way (either
  // lower > threshold_rad or upper <= threshold_rad; lower == upper == that angle, bit for bit,
  // where the walk had to finish). The walk goes nearest tile first and, at each doubling of
  // its radius D, bounds what is left: a column at least D away rises at most (top - k) dz / D
  // in any sector, so a layer is decided as soon as the planes' found tangents leave no sky
  // above the threshold, or the found tangents raised to that bound still leave sky above it.
  // Its radius follows the height of the buildings over the node, not the map's extent.
  void decide_row(int j, double threshold_rad, std::span<SkyViewBounds> row,
                  const StopCondition* stop = nullptr) const;

 private:
  // Narrows the layers [k_lo, k_hi) of node column (i, j) to those at which some column of tile
  // (level, ti, tj) could raise a tangent of `tangents`; false when there are none.
  bool narrow_to_raisable_layers(int level, int ti, int tj, int i, int j, int& k_lo, int& k_hi,
                                 const std::vector<double>& tangents) const;
  // Raises the tangents of layers [k_lo, k_hi) of node column (i, j) by obstacle column
  // (ci, cj), another column whose top is above those layers.
  void raise_by_column(int ci, int cj, int i, int j, int k_lo, int k_hi,
                       std::vector<double>& tangents) const;
  // Visits tile (level, ti, tj) from node column (i, j) for layers [k_lo, k_hi): a column raises
  // the tangents, a larger tile narrows the layers to those its children may raise; true when
  // its children are to be visited for the narrowed layers.
  bool open_tile(int level, int ti, int tj, int i, int j, int& k_lo, int& k_hi,
                 std::vector<double>& tangents) const;
  // open_tile, then its children the same way, depth first (decide_row's small tiles).
  void visit_at_once(int level, int ti, int tj, int i, int j, int k_lo, int k_hi,
                     std::vector<double>& tangents) const;
  // decide_row walks tiles of up to 2^kVisitedAtOnce columns a side at once, not by the heap.
  static constexpr int kVisitedAtOnce = 3;
  // Calls visit(ci, cj, gap_i, gap_j) for each child (level - 1, ci, cj) of tile (level, ti, tj),
  // with its gap to node column (i, j) in columns along i and j (0 where it spans the column).
  template <class Visit>
  void for_each_child(int level, int ti, int tj, int i, int j, Visit visit) const;
  const OccupancyMap& map_;
  std::vector<int> top_non_ground_;  // per column, -1 when none
  // pyramid_[L][tj * width_L + ti]: the highest top_non_ground_ of the tile of 2^L x 2^L
  // columns at (ti, tj), -1 when it has none; level 0 is top_non_ground_ itself.
  std::vector<std::vector<int>> pyramid_;
  std::vector<int> pyramid_width_;
  // Per horizontal offset (di, dj), di fastest: bearing sector and 1 / horizontal distance.
  std::vector<std::uint8_t> offset_sector_;
  std::vector<double> offset_inverse_distance_;
  int highest_top_ = -1;  // the highest top_non_ground_ of the map
};

// Optical-flow availability with O(1) queries: 2D prefix sums of the top-node layer index k and
// of k^2 in integers, so that the variance test is exact (threshold 0 works).
class OpticalFlowField {
 public:
  OpticalFlowField(const OccupancyMap& map, const std::array<double, 2>& camera_fov_deg,
                   double max_variance);
  bool available(const NodeIndex& n) const;

 private:
  std::int64_t box_sum(const std::vector<std::int64_t>& prefix, int i0, int j0, int i1,
                       int j1) const;
  const OccupancyMap& map_;
  std::array<double, 2> tan_half_fov_;
  double max_variance_;
  std::vector<std::int64_t> prefix_k_;  // (ni + 1) x (nj + 1)
  std::vector<std::int64_t> prefix_k2_;
  std::vector<std::int64_t> prefix_empty_;  // columns without any occupied node
};

// Index range [lo, hi] of the columns whose centre lies within `half_width_cells` (in units of
// the resolution, boundary inclusive) of column `centre`, clipped to [0, size).
void footprint_range(int centre, double half_width_cells, int size, int& lo, int& hi);

// Layer index of the top occupied node (any label) of column (i, j), -1 when none.
int top_occupied_layer(const OccupancyMap& map, int i, int j);

// Population-variance test on integer layer indices: dz^2 var(k) <= max_variance, exact at 0.
bool elevation_variance_ok(std::int64_t count, std::int64_t sum_k, std::int64_t sum_k2, double dz,
                           double max_variance);

struct LandmarkCamera {
  std::array<double, 2> tan_half_fov;
  explicit LandmarkCamera(const std::array<double, 2>& camera_fov_deg);
  bool in_view(const Vec3& p, const Vec3& l) const;
};
bool line_of_sight(const OccupancyMap& map, const Vec3& p, const Vec3& l);

// The wall faces of one layer, by normal, with prefix counts along each wall's direction so that
// rows of the search window without any face are skipped in O(1).
class WallFaceLayer {
 public:
  WallFaceLayer(const OccupancyMap& map, int k);
  bool empty() const { return face_count_ == 0; }
  // The nearest qualifying face per normal for node n of this layer (docs/model.md section 2).
  std::array<WallFace, 4> nearest(const NodeIndex& n, double wall_range) const;

 private:
  // Normal q in {+x, -x, +y, -y}; `row` is the coordinate along the normal's axis, `col` along
  // the wall.
  bool has_face(int q, int row, int col) const;
  int faces_in(int q, int row, int col_lo, int col_hi) const;
  const OccupancyMap& map_;
  int k_;
  std::size_t face_count_ = 0;
  std::array<std::vector<std::uint8_t>, 4> face_;     // [row][col]
  std::array<std::vector<std::uint32_t>, 4> prefix_;  // [row][col + 1], cumulative along col
};

// The face owned by `building`, `a` rows behind the node against the normal (a >= 1) and `m`
// columns aside along the wall: d = (a - 1/2) res_n, range^2 = d^2 + (m res_t)^2. The face search
// and the maps' look-up both build faces here, so a face read back has the search's bits.
inline WallFace wall_face(int a, int m, double res_n, double res_t, NodeId building) {
  const double d = (a - 0.5) * res_n;
  const double lateral = m * res_t;
  return WallFace{d, d * d + lateral * lateral, building};
}
// The face of normal q (0..3: +x, -x, +y, -y) owned by node `building` of n's layer, as n sees it.
WallFace wall_face_seen_from(const LatticeGeometry& g, const NodeIndex& n, int q, NodeId building);

// Whether `a` is preferred to `b` (smaller range, then smaller d), with a tolerance for rounding.
bool face_preferred(const WallFace& a, const WallFace& b);

inline const std::array<Vec3, 4>& wall_normals() {
  static const std::array<Vec3, 4> normals = {Vec3::UnitX(), -Vec3::UnitX(), Vec3::UnitY(),
                                              -Vec3::UnitY()};
  return normals;
}

}  // namespace corridor::availability_detail
