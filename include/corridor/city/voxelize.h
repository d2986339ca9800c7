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
// Terrain, per column, in this order: the highest ground polygon (FlatRole::kGround) over the
// column; else the `ground_z` of the building whose solid covers it (lowest if several); else
// the ground of the nearest column that has one (4-connected, breadth first, ties to the lower
// height); else `default_ground_z`, else the model's lowest vertex. Nodes at or below the
// terrain are labelled ground, then solids and sheets are written over them.
#pragma once

#include <cstddef>
#include <optional>

#include "corridor/city/city_model.h"
#include "corridor/core/result.h"
#include "corridor/core/stop.h"
#include "corridor/map/lattice.h"

namespace corridor::city {

struct VoxelizeOptions {
  std::optional<double> default_ground_z;  // local frame, metres; see top
  bool mark_terrain = true;                // false: leave terrain and ground labels alone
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
};

// Labels `map` from `model`, whose coordinates must be in the map's frame (see translate()).
// Error (kInvalidInput) when no object overlaps the lattice: most likely a model still in its
// source CRS.
Result<VoxelizeReport> voxelize(const CityModel& model, OccupancyMap& map,
                                const VoxelizeOptions& options = {});

}  // namespace corridor::city
