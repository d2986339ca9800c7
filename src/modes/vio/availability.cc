// VIO needs texture: enough textured surface within the camera's range (docs/model.md section 2,
// "VIO").
//
// The map carries no appearance, so texture is read from geometry: every occupied node with a
// free 6-neighbour (a surface the camera can see: facades, roofs, the ground, other obstacles)
// counts as textured, for the mean face area of a node, (r_x r_y + r_x r_z + r_y r_z) / 3. VIO is
// available at a free node when the textured area within `vio_texture_range` of it (a box of
// half-width floor(range / r) nodes on each axis, the Chebyshev ball) is at least
// `vio_min_textured_area`. Unlike the optical-flow rule (flat ground below a nadir camera), any
// surface in any direction counts, and flat ground is fine; unlike GPS, buildings help. It fails
// high above the ground and far from structures (features too far for parallax, and the sky).
// Choices: no line-of-sight test (an occluded surface still counts: the threshold absorbs it,
// and the rule stays O(1) per node with a summed-volume table); the box is clipped to the
// lattice (outside it nothing is known, so nothing counts).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

#include "corridor/availability/availability_maps.h"
#include "vio.h"

namespace corridor::modes::vio {
namespace {

class TexturedSurface final : public AvailabilityRule {
 public:
  TexturedSurface(const OccupancyMap& map, const AvailabilityParams& params)
      : size_(map.geometry().size) {
    const Vec3& r = map.geometry().resolution;
    const double range = params.mode_parameters.value(NavigationMode::kVio, kTextureRange);
    const double area = params.mode_parameters.value(NavigationMode::kVio, kMinTexturedArea);
    const double node_area = (r.x() * r.y() + r.x() * r.z() + r.y() * r.z()) / 3.0;
    // At least this many surface nodes; the count is an integer, so round up.
    min_nodes_ = std::int64_t(std::ceil(area / node_area - 1e-9));
    reach_ = {reach(range, r.x(), size_.i), reach(range, r.y(), size_.j),
              reach(range, r.z(), size_.k)};
    build_table(map);
  }

  bool available(const AvailabilityProbe& probe) const override {
    if (min_nodes_ <= 0) return true;
    const NodeIndex& n = probe.node;
    const int i0 = std::max(n.i - reach_[0], 0), i1 = std::min(n.i + reach_[0], size_.i - 1);
    const int j0 = std::max(n.j - reach_[1], 0), j1 = std::min(n.j + reach_[1], size_.j - 1);
    const int k0 = std::max(n.k - reach_[2], 0), k1 = std::min(n.k + reach_[2], size_.k - 1);
    return box_sum(i0, j0, k0, i1, j1, k1) >= min_nodes_;
  }

 private:
  static int reach(double range, double resolution, int size) {
    return int(std::min(std::floor(range / resolution + 1e-9), double(size)));
  }

  static bool surface(const OccupancyMap& map, const NodeIndex& n) {
    const LatticeGeometry& g = map.geometry();
    if (!map.occupied(n)) return false;
    constexpr int kSteps[6][3] = {{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},
                                  {0, -1, 0}, {0, 0, 1},  {0, 0, -1}};
    for (const auto& d : kSteps) {
      const NodeIndex m{n.i + d[0], n.j + d[1], n.k + d[2]};
      if (g.contains(m) && !map.occupied(m)) return true;
    }
    return false;
  }

  std::size_t at(int i, int j, int k) const {  // into the (size + 1)^3 table
    return (std::size_t(k) * std::size_t(size_.j + 1) + std::size_t(j)) * std::size_t(size_.i + 1) +
           std::size_t(i);
  }

  // table_[at(i, j, k)] = surface nodes with i' < i, j' < j, k' < k.
  void build_table(const OccupancyMap& map) {
    table_.assign(std::size_t(size_.i + 1) * std::size_t(size_.j + 1) * std::size_t(size_.k + 1),
                  0);
    for (int k = 0; k < size_.k; ++k) {
      for (int j = 0; j < size_.j; ++j) {
        for (int i = 0; i < size_.i; ++i) {
          const std::uint32_t own = surface(map, NodeIndex{i, j, k}) ? 1u : 0u;
          table_[at(i + 1, j + 1, k + 1)] =
              own + table_[at(i, j + 1, k + 1)] + table_[at(i + 1, j, k + 1)] +
              table_[at(i + 1, j + 1, k)] - table_[at(i, j, k + 1)] - table_[at(i, j + 1, k)] -
              table_[at(i + 1, j, k)] + table_[at(i, j, k)];
        }
      }
    }
  }

  // Surface nodes in the inclusive box [i0, i1] x [j0, j1] x [k0, k1].
  std::int64_t box_sum(int i0, int j0, int k0, int i1, int j1, int k1) const {
    const auto t = [&](int i, int j, int k) { return std::int64_t(table_[at(i, j, k)]); };
    return t(i1 + 1, j1 + 1, k1 + 1) - t(i0, j1 + 1, k1 + 1) - t(i1 + 1, j0, k1 + 1) -
           t(i1 + 1, j1 + 1, k0) + t(i0, j0, k1 + 1) + t(i0, j1 + 1, k0) + t(i1 + 1, j0, k0) -
           t(i0, j0, k0);
  }

  NodeIndex size_;
  std::array<int, 3> reach_{};
  std::int64_t min_nodes_ = 0;
  std::vector<std::uint32_t> table_;
};

}  // namespace

std::unique_ptr<AvailabilityRule> make_availability_rule(const OccupancyMap& map,
                                                         const AvailabilityParams& params) {
  return std::make_unique<TexturedSurface>(map, params);
}

}  // namespace corridor::modes::vio
