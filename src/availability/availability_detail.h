// Building blocks shared by the availability sources; not part of the public interface.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "corridor/core/stop.h"
#include "corridor/core/types.h"
#include "corridor/map/lattice.h"

namespace corridor::availability_detail {

inline constexpr int kSectorCount = 72;  // 5 deg azimuth sectors (MODEL.md section 2)
inline constexpr int kPlaneCount = kSectorCount / 2;

// Sector of the horizontal bearing (dx, dy), anticlockwise from +x. A bearing that lies on a
// sector boundary up to rounding (the axes and diagonals of a square lattice) belongs to the
// sector that starts there, as the half-open intervals [5s, 5s + 5) of MODEL.md say.
int bearing_sector(double dx, double dy);

// Sky-view angle (radians) from the largest elevation tangent of each sector (0 when the sector
// is clear or everything in it lies below): min over planes of pi - theta(s) - theta(s + 36).
double sky_view_from_tangents(const std::array<double, kSectorCount>& tangents);

// Precomputed sky view over the whole lattice, evaluated one row of columns (fixed j) at a time.
class SkyViewField {
 public:
  explicit SkyViewField(const OccupancyMap& map);
  // Writes the sky view (radians) of every node of the columns (., j) into `sky` (indexed by
  // NodeId); occupied nodes get 0.
  // Ends early (the row's later nodes left as they were) when `stop` says so; polled per column.
  void compute_row(int j, std::vector<double>& sky, const StopCondition* stop = nullptr) const;

 private:
  struct ObstacleColumn {
    int i = 0;
    int j = 0;
    int top_k = 0;  // layer of the column's top occupied non-ground node
  };
  const OccupancyMap& map_;
  std::vector<ObstacleColumn> obstacles_;  // ordered by (j, i)
  std::vector<int> top_non_ground_;        // per column, -1 when none
  // Per horizontal offset (di, dj), di fastest: bearing sector and 1 / horizontal distance.
  std::vector<std::uint8_t> offset_sector_;
  std::vector<double> offset_inverse_distance_;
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

// The nearest qualifying face per normal (+x, -x, +y, -y) of a node of the node's own layer.
struct FaceChoice {
  double distance = -1.0;  // perpendicular distance d; < 0 when none
  double range_sq = 0.0;   // |X - c|^2, the ordering key
  NodeId building = 0;     // the building node owning the face
};
// The wall faces of one layer, by normal, with prefix counts along each wall's direction so that
// rows of the search window without any face are skipped in O(1).
class WallFaceLayer {
 public:
  WallFaceLayer(const OccupancyMap& map, int k);
  bool empty() const { return face_count_ == 0; }
  // The nearest qualifying face per normal for node n of this layer (MODEL.md section 2).
  std::array<FaceChoice, 4> nearest(const NodeIndex& n, double wall_range) const;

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

// Whether `a` is preferred to `b` (smaller range, then smaller d), with a tolerance for rounding.
bool face_preferred(const FaceChoice& a, const FaceChoice& b);

inline const std::array<Vec3, 4>& wall_normals() {
  static const std::array<Vec3, 4> normals = {Vec3::UnitX(), -Vec3::UnitX(), Vec3::UnitY(),
                                              -Vec3::UnitY()};
  return normals;
}

}  // namespace corridor::availability_detail
