// The voxelizer: a city model (in the lattice's local frame) into lattice labels and terrain
// (issue 13: "a voxel is building where its centre lies inside a building's solid").
//
// Per solid, a vertical line through every node column (x_i, y_j) is crossed with the solid's
// non-vertical surfaces by a scanline over each polygon's projection (even-odd rule, holes
// included): each crossing gives the height of the surface there, from its plane. Sorted, the
// crossings pair up into inside intervals [z_in, z_out]; every node whose centre lies in one
// (boundaries included) takes the object's label: real roofs, not bounding boxes. Ties are
// broken as if the column were moved by an infinitesimal (+e, +e^2): an edge's crossing is
// computed from its endpoints in one canonical order, so two polygons sharing an edge or a
// vertex always agree and a column on it is counted exactly once.
// A column where a solid has an odd number of crossings (a shell open there: a missing floor as
// in LoD1 IMGeo data, a roof face missing in LoD2 data) is filled over the solid's full height,
// lowest to highest vertex: conservative, a defect never makes an obstacle smaller. Counted in
// `open_columns`.
// Sheets (open surfaces of non-building objects, FlatRole::kSheet) label the node nearest to
// each crossing. Vertical surfaces are invisible to vertical lines: solids do not need them,
// sheets that are vertical are not voxelized (documented limitation).
//
// Conservative rule (the default, VoxelRule::kCell; issue 13 follow-up, docs/cities.md): a node
// is occupied when its cell, the box of one resolution about it, meets the solid (closed boxes:
// touching counts). Per solid and column, every surface is clipped to the column's prism
// [x_i -+ dx/2] x [y_j -+ dy/2] (Sutherland-Hodgman; a non-vertical surface whose holes cover the
// whole prism does not count); the clipped pieces' heights give [z_lo, z_hi], and every node
// whose cell [z_k -+ dz/2] meets that range takes the label, on top of the centre rule's nodes.
// The highest and lowest point of solid-within-prism lie on the solid's boundary, so no part of
// the solid is lost (a passage under a building inside one prism is filled: conservative).
// Sheets are clipped the same way (vertical sheets now count), ground surfaces give each column
// the highest ground over its cell, and a node is ground when its cell's bottom is at or below
// the terrain. Every real obstacle then lies inside the occupied cells, and the map says so
// (OccupancyMap::occupied_cell_half_extent = resolution / 2) for the safety tests to keep the
// vehicle off the cells. The centre rule (VoxelRule::kCentre) alone loses up to half a cell
// diagonal of a facade (5.7 m at 8 x 8 x 3 m) and up to one resolution of a roof or the ground.
//
// Terrain, per column, in this order: the highest ground polygon (FlatRole::kGround) over the
// column; else the `ground_z` of the building whose solid covers it (lowest if several); else
// the ground of the nearest column that has one (4-connected, breadth first, ties to the lower
// height); else `default_ground_z`, else the model's lowest vertex. Nodes at or below the
// terrain are labelled ground, then solids and sheets are written over them.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>

#include "corridor/city/city_model.h"
#include "corridor/core/result.h"
#include "corridor/core/stop.h"
#include "corridor/map/lattice.h"

namespace corridor::city {

// Which nodes an obstacle occupies (see top).
enum class VoxelRule : std::uint8_t {
  kCell,    // conservative: the node's cell meets the obstacle (default)
  kCentre,  // the node's centre lies inside the obstacle (issue 13's first rule)
};
// "cell", "centre"
std::string_view to_string(VoxelRule rule);

struct VoxelizeOptions {
  std::optional<double> default_ground_z;  // local frame, metres; see top
  bool mark_terrain = true;                // false: leave terrain and ground labels alone
  VoxelRule rule = VoxelRule::kCell;
  // Polled per object; when it says stop, voxelize fails with kBudgetExceeded.
  const StopCondition* stop = nullptr;
};

struct VoxelizeReport {
  std::size_t building_nodes = 0;  // labels after voxelizing
  std::size_t other_nodes = 0;
  std::size_t ground_nodes = 0;
  std::size_t free_nodes = 0;
  std::size_t columns_ground_surface = 0;   // terrain from ground polygons
  std::size_t columns_ground_building = 0;  // terrain from a building's ground_z
  std::size_t columns_ground_nearest = 0;   // filled from the nearest column
  std::size_t columns_ground_default = 0;   // no ground data at all
  std::size_t open_columns = 0;             // (solid, column) pairs with odd crossings
  std::size_t objects_in_lattice = 0;       // objects with at least one node labelled
  std::size_t cell_only_nodes = 0;  // kCell: object nodes the centre rule alone would leave free
};

// Labels `map` from `model`, whose coordinates must be in the map's frame (see translate()).
// With kCell it also sets map.occupied_cell_half_extent() to half the resolution.
// Error (kInvalidInput) when no object overlaps the lattice: most likely a model still in its
// source CRS.
Result<VoxelizeReport> voxelize(const CityModel& model, OccupancyMap& map,
                                const VoxelizeOptions& options = {});

}  // namespace corridor::city
