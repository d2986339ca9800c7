// Where each navigation and guidance mode can be used (paper Table 1, MODEL.md section 2).
//
// Availability is precomputed once per map, node by node:
//  - GPS: the sky-view angle, the narrowest opening of the sky over 36 vertical planes, must
//    exceed a threshold (a canyon of width W whose walls rise H above the node: 2 atan(W / 2H));
//  - optical flow: the ground in view of the downward camera must be flat (elevation variance of
//    the tops of the columns in the footprint at most a threshold);
//  - landmark: a known landmark inside the downward camera's field of view, in line of sight;
//  - wall following: a building face within range in the node's own layer; it also depends on
//    the direction of the edge, so it is answered per edge by `wall_for_edge`.
// INS-only and waypoint tracking are available everywhere.
//
// Choices where MODEL.md is silent:
//  - sky view: an occupied non-ground node straight above the node (same column) is at 90 deg in
//    every bearing, so the sky view is 0 under an overhang; one below in the own column does not
//    count. A bearing on a sector boundary (up to 1e-9 of a sector) belongs to the sector that
//    starts there. Ground nodes never count, wherever they are.
//  - optical flow: the footprint is clipped to the lattice; a column in it without any occupied
//    node (no ground known) makes optical flow unavailable; so does a node with no terrain below
//    (-infinity) or at/below it (h <= 0). Column centres on the footprint boundary are inside.
//  - landmark: the image boundary is inclusive; the line of sight is sampled at spacing <= half
//    the smallest resolution, each sample rounded to its nearest node, and samples within one
//    resolution of the landmark on every axis are skipped (a landmark marks the surface it sits
//    on, e.g. a ground node at z = 0).
//  - wall following: |u . n| <= sin(angle) inclusive; d < range strict, lateral <= range
//    inclusive; two mirror faces with the same range, d and normal: the one with the smaller
//    coordinate along the wall. Faces at the map edge exist but no lattice node lies in front.
//
// Thread safety: immutable after `compute`; all queries may run concurrently.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "corridor/core/modes.h"
#include "corridor/core/stop.h"
#include "corridor/core/types.h"
#include "corridor/core/wall.h"
#include "corridor/map/lattice.h"

namespace corridor {

struct AvailabilityParams {
  double gps_sky_view_deg = 90.0;                       // GPS needs a sky-view angle above this
  std::array<double, 2> camera_fov_deg = {60.0, 60.0};  // full field of view, image x and y
  double optical_flow_max_elevation_variance = 0.0;     // m^2
  double wall_range = 15.0;                             // m, range sensor reach
  double wall_angle_deg = 30.0;                         // |u . n| <= sin(this)
};

class AvailabilityMaps {
 public:
  // Computes every map; `threads` > 1 splits the work by layers (the sky view by rows of columns)
  // over std::threads; the result is identical for any count (values < 1 mean 1). When `stop`
  // says so (polled per column, row and, with landmarks, per node), returns early with maps that
  // are incomplete (nodes left without any mode): check stop->stopped() before using them.
  static AvailabilityMaps compute(const OccupancyMap& map, std::span<const Vec3> landmarks,
                                  const AvailabilityParams& params, int threads = 1,
                                  const StopCondition* stop = nullptr);

  // Bit mask over NavigationMode (see core/modes.h) of the modes available at `node`. Occupied
  // nodes have no mode.
  std::uint8_t navigation_mask(NodeId node) const { return navigation_mask_[node]; }
  bool available(NodeId node, NavigationMode mode) const {
    return (navigation_mask_[node] & bit(mode)) != 0;
  }

  // Sky-view angle at `node`, radians (0 for occupied nodes).
  double sky_view_angle(NodeId node) const { return sky_view_[node]; }

  // Indices into the scenario's landmark list of the landmarks visible from `node`.
  std::span<const std::uint32_t> visible_landmarks(NodeId node) const;

  // The wall an edge of unit direction `u` arriving at `node` follows, or nullopt when wall
  // following is not available for it (MODEL.md section 2, with its tie-break rule). O(1): the
  // nearest face per normal is precomputed. nullopt for occupied nodes.
  std::optional<Wall> wall_for_edge(NodeId node, const Vec3& u) const;
  // Whether some edge direction at `node` can follow a wall (any face in range).
  bool wall_in_range(NodeId node) const;

  const AvailabilityParams& params() const { return params_; }
  const LatticeGeometry& geometry() const { return geometry_; }

  // Share of free nodes of layer k where `mode` is available (for reports).
  double layer_share(int k, NavigationMode mode, const OccupancyMap& map) const;
  double layer_share_wall(int k, const OccupancyMap& map) const;

 private:
  // Per node and per wall normal (+x, -x, +y, -y): the nearest qualifying face of the node's
  // layer by the range |X - c| (ties: smaller d, then the smaller coordinate along the wall), if
  // any. The angle test depends only on the normal, so the best of these four that passes it is
  // the face MODEL.md section 2 selects.
  struct FaceCandidate {
    double distance = -1.0;  // perpendicular distance d, m; < 0 when none
    double range_sq = 0.0;   // |X - c|^2, m^2, the ordering key
    NodeId building = 0;     // the building node owning the face
  };

  AvailabilityParams params_;
  LatticeGeometry geometry_;
  double wall_sin_max_ = 0.5;  // sin(params_.wall_angle_deg)
  std::vector<std::uint8_t> navigation_mask_;
  std::vector<double> sky_view_;
  std::vector<std::uint32_t> landmark_offsets_;  // CSR: node -> [offsets[n], offsets[n+1])
  std::vector<std::uint32_t> landmark_indices_;
  // Sparse (issue 16): most nodes of a city have no face in range, so a node holds only the
  // index of its four candidates in faces_ (kNoFaces when it has none): 4 bytes a node plus
  // 96 per node near a wall, instead of 96 a node.
  static constexpr std::uint32_t kNoFaces = 0xffffffffu;
  std::vector<std::uint32_t> face_slot_;
  std::vector<std::array<FaceCandidate, 4>> faces_;
};

// Building blocks, public so that tests and reports can use them on their own.

// Sky-view angle (radians) at a free position `p` over `map` (MODEL.md section 2); O(nodes).
double sky_view_angle(const OccupancyMap& map, const Vec3& p);
// Whether the downward camera at node `n` sees flat ground by the optical-flow rule (a direct sum
// over the footprint; compute() uses prefix sums). False for occupied or out-of-lattice nodes.
bool optical_flow_available(const OccupancyMap& map, const NodeIndex& n,
                            const AvailabilityParams& params);
// Whether landmark `l` is visible from position `p` (field of view and line of sight).
bool landmark_visible(const OccupancyMap& map, const Vec3& p, const Vec3& l,
                      const AvailabilityParams& params);

}  // namespace corridor
