// The node lattice and its labels: the environment model of the paper's section V.A.
//
// The map is a regular lattice of nodes (i, j, k), counted from 0, at
// `origin + (i dx, j dy, k dz)` (docs/model.md section 1). Each node carries a label: free, building
// (occupied, its walls usable for wall following), other (occupied, no wall following) or ground
// (occupied terrain). Outside the lattice nothing is occupied, but no path may leave it.
//
// Storage is one byte per node, x fastest, then y, then z, so that a horizontal layer is
// contiguous (the availability maps sweep layers). A `NodeId` is the linear index of a node.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

#include "corridor/core/types.h"

namespace corridor {

using NodeId = std::uint32_t;

enum class Label : std::uint8_t { kFree = 0, kBuilding = 1, kOther = 2, kGround = 3 };

inline bool is_occupied(Label label) { return label != Label::kFree; }
// "free", "building", "other", "ground": the names docs/formats.md gives the labels.
std::string_view to_string(Label label);

// Geometry of the lattice: where nodes are, how they are numbered. Immutable, cheap to copy.
struct LatticeGeometry {
  Vec3 origin = Vec3::Zero();      // position of node (0, 0, 0), metres
  Vec3 resolution = Vec3::Ones();  // node spacing per axis, metres, all > 0
  NodeIndex size;                  // nodes per axis, all > 0

  std::size_t node_count() const { return std::size_t(size.i) * size.j * size.k; }
  std::size_t column_count() const { return std::size_t(size.i) * size.j; }

  bool contains(const NodeIndex& n) const {
    return n.i >= 0 && n.j >= 0 && n.k >= 0 && n.i < size.i && n.j < size.j && n.k < size.k;
  }
  NodeId id(const NodeIndex& n) const {
    return NodeId((std::size_t(n.k) * size.j + n.j) * size.i + n.i);
  }
  NodeIndex index(NodeId id) const {
    const int i = int(id % NodeId(size.i));
    const NodeId rest = id / NodeId(size.i);
    return {i, int(rest % NodeId(size.j)), int(rest / NodeId(size.j))};
  }
  std::size_t column(int i, int j) const { return std::size_t(j) * size.i + i; }

  Vec3 position(const NodeIndex& n) const {
    return origin + Vec3(n.i * resolution.x(), n.j * resolution.y(), n.k * resolution.z());
  }
  Vec3 position(NodeId id) const { return position(index(id)); }

  // Nearest lattice point to `p` per axis, without clamping (may lie outside the lattice).
  NodeIndex nearest_unclamped(const Vec3& p) const;
  // Nearest node to `p`, or nullopt when that nearest lattice point lies outside the lattice.
  std::optional<NodeIndex> nearest(const Vec3& p) const;
};

// Labels of every node, and the terrain elevation of every column.
class OccupancyMap {
 public:
  explicit OccupancyMap(const LatticeGeometry& geometry);

  const LatticeGeometry& geometry() const { return geometry_; }

  Label label(NodeId id) const { return labels_[id]; }
  // Outside the lattice nothing is occupied: returns kFree there.
  Label label(const NodeIndex& n) const {
    return geometry_.contains(n) ? labels_[geometry_.id(n)] : Label::kFree;
  }
  bool occupied(NodeId id) const { return is_occupied(labels_[id]); }
  bool occupied(const NodeIndex& n) const { return is_occupied(label(n)); }
  void set_label(NodeId id, Label label) { labels_[id] = label; }

  // Terrain elevation (metres, map frame) under column (i, j); -infinity where no terrain.
  double terrain_elevation(int i, int j) const { return terrain_[geometry_.column(i, j)]; }
  void set_terrain_elevation(int i, int j, double z) { terrain_[geometry_.column(i, j)] = z; }

  // Height of `p` above the terrain of the column nearest to it (clamped into the lattice).
  double height_above_terrain(const Vec3& p) const;

  std::size_t occupied_count() const;
  const std::vector<Label>& labels() const { return labels_; }

  // What an occupied node stands for. Zero (the default, box worlds): the node's position
  // itself, the paper's point obstacles. Positive (city maps voxelized conservatively, OctoMap
  // resampling; docs/cities.md): the whole box of these half-extents about the node (half a
  // resolution: the node's cell), so that the real obstacle lies inside the occupied cells and
  // the safety tests keep the vehicle's ellipsoid off every cell, not only off its centre.
  const Vec3& occupied_cell_half_extent() const { return cell_half_extent_; }
  void set_occupied_cell_half_extent(const Vec3& half_extent) { cell_half_extent_ = half_extent; }

 private:
  LatticeGeometry geometry_;
  std::vector<Label> labels_;
  std::vector<double> terrain_;
  Vec3 cell_half_extent_ = Vec3::Zero();
};

// An axis-aligned box obstacle: every node inside it or on its boundary takes `label`.
struct BoxObstacle {
  Vec3 min = Vec3::Zero();
  Vec3 max = Vec3::Zero();
  Label label = Label::kBuilding;
};

// Marks every node at or below the flat terrain elevation `z` as ground.
void apply_flat_terrain(OccupancyMap& map, double z);
// Marks every node inside or on the boundary of `box` with its label (later boxes win).
void apply_box(OccupancyMap& map, const BoxObstacle& box);

}  // namespace corridor
