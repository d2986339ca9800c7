// Where each navigation and guidance mode can be used (paper Table 1, docs/model.md section 2).
//
// Availability is precomputed once per map, node by node:
//  - GPS: the sky-view angle, the narrowest opening of the sky over 36 vertical planes, must
//    exceed a threshold (a canyon of width W whose walls rise H above the node: 2 atan(W / 2H));
//  - optical flow: the ground in view of the downward camera must be flat (elevation variance of
//    the tops of the columns in the footprint at most a threshold);
//  - landmark: a known landmark inside the downward camera's field of view, in line of sight;
//  - wall following: a building face within range in the node's own layer; it also depends on
//    the direction of the edge, so it is answered per edge by `wall_for_edge`, which is that
//    mode's `edge_reference` hook (src/modes/wall_following/availability.cc).
// INS-only and waypoint tracking are available everywhere.
//
// Choices where docs/model.md is silent:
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

#include "corridor/core/guidance_reference.h"
#include "corridor/core/mode_descriptor.h"
#include "corridor/core/modes.h"
#include "corridor/core/stop.h"
#include "corridor/core/types.h"
#include "corridor/core/wall.h"
#include "corridor/map/lattice.h"
#include "corridor/map/node_subset.h"

namespace corridor {

struct AvailabilityParams {
  double gps_sky_view_deg = 90.0;                       // GPS needs a sky-view angle above this
  std::array<double, 2> camera_fov_deg = {60.0, 60.0};  // full field of view, image x and y
  double optical_flow_max_elevation_variance = 0.0;     // m^2
  double wall_range = 15.0;                             // m, range sensor reach
  double wall_angle_deg = 30.0;                         // |u . n| <= sin(this)
  // The `availability` parameters of registered extension modes (core/mode_descriptor.h).
  ModeParameterValues mode_parameters =
      ModeParameterValues::defaults(ModeParameter::Section::kAvailability);
  // The modes whose rules are computed; a mode outside it is unavailable everywhere (the session
  // leaves out the extensions its vehicle does not have).
  std::uint8_t computed_modes = kAllNavigationModes;
};

// Bounds on the sky-view angle of a node (radians) that decide the GPS threshold t they were
// computed for: lower <= angle <= upper, and either lower > t (GPS available) or upper <= t
// (not available). Where the threshold alone could not decide, lower == upper == the angle
// itself, the same bits as sky_view_angles(). The angle here is the field's double.
struct SkyViewBounds {
  double lower_rad = 0.0;
  double upper_rad = 0.0;
  bool exact() const { return lower_rad == upper_rad; }
};

// What the availability sweep knows at one free node when it asks each mode's rule.
//
// The sky view (issue 16): compute() does not find the exact angle of every node, which needs a
// walk over the whole map from each column; it finds bounds that decide the GPS threshold
// (`availability.gps_sky_view_deg`, converted as deg * pi / 180): the walk stops as soon as the
// tangents found, or what the unvisited columns could still add to them, settle the node's side.
// So `sky_view_rad > t` answers exactly as the exact angle would for that t, and `sky_view_rad`
// is the exact angle only where the bounds meet. A rule with another threshold t2 reads the
// interval: decided when t2 < sky_view_lower_rad or t2 >= sky_view_upper_rad, otherwise it needs
// the exact angle (sky_view_angles() up front in the rule's factory, the same bits; or
// `sky_view_angle(map, position)`, O(nodes) per call, within 1e-12 of it).
struct AvailabilityProbe {
  NodeIndex node;
  NodeId id = 0;
  Vec3 position = Vec3::Zero();
  // The GPS threshold's side of the sky view: the exact angle where the bounds meet, otherwise
  // sky_view_lower_rad where GPS is available (> t) and sky_view_upper_rad where it is not (<= t).
  double sky_view_rad = 0.0;
  bool flat_ground = false;             // the optical-flow footprint test
  std::uint32_t visible_landmarks = 0;  // landmarks in view and in line of sight
  double sky_view_lower_rad = 0.0;      // the exact sky-view angle lies in [lower, upper]
  double sky_view_upper_rad = 0.0;
};

// Where a navigation mode can be used: the availability hook of a registered mode
// (src/modes/<name>/availability.cc, docs/extending.md), made once per map by
//   std::unique_ptr<AvailabilityRule> modes::<name>::make_availability_rule(
//       const OccupancyMap& map, const AvailabilityParams& params);
// which may precompute fields over the map (the rule's own cost is set-up time, never search
// time). Contract: `available` is called once per free node, concurrently from several threads
// (it must be const and thread-safe), and its answer depends only on the map, the parameters and
// the probe (the result must not depend on the thread count).
class AvailabilityRule {
 public:
  virtual ~AvailabilityRule() = default;
  virtual bool available(const AvailabilityProbe& probe) const = 0;
};

// A wall face a node may follow: the nearest qualifying face of one normal (+x, -x, +y, -y) in
// the node's layer (docs/model.md section 2).
struct WallFace {
  double distance = -1.0;  // perpendicular distance d, m; < 0 when none
  double range_sq = 0.0;   // |X - c|^2, m^2, the ordering key
  NodeId building = 0;     // the building node owning the face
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

  // Indices into the scenario's landmark list of the landmarks visible from `node`.
  std::span<const std::uint32_t> visible_landmarks(NodeId node) const;

  // The wall an edge of unit direction `u` arriving at `node` follows, or nullopt when wall
  // following is not available for it (docs/model.md section 2, with its tie-break rule). O(1): the
  // nearest face per normal is precomputed. nullopt for occupied nodes.
  std::optional<Wall> wall_for_edge(NodeId node, const Vec3& u) const;
  // Whether some edge direction at `node` can follow a wall (any face in range).
  bool wall_in_range(NodeId node) const;

  // Guidance availability per edge: the reference with which guidance mode `mode` flies an edge
  // of unit direction `u` (map frame) arriving at free node `node`, or nullopt when the mode
  // cannot be flown on it. A mode without a reference (descriptor's needs_edge_reference false)
  // answers an empty reference. Resolved at compile time to the mode's hook
  // modes::<name>::edge_reference (src/modes/<name>/availability.cc): no virtual call, no
  // allocation; as thread-safe as the other queries.
  std::optional<GuidanceReference> edge_reference(GuidanceMode mode, NodeId node,
                                                  const Vec3& u) const;

  // In-flight observations (issue 18, pipeline/replan.h): the vehicle found a mode missing where
  // the maps said it was. Each only removes availability, never adds any.
  void remove_navigation(NodeId node, NavigationMode mode);
  // Landmark `landmark` (index into the scenario's list) is seen from no node any more; nodes
  // left with no visible landmark lose landmark navigation.
  void remove_landmark(std::uint32_t landmark);
  // No edge arriving at `node` can follow a wall.
  void remove_walls(NodeId node);
  // No mode at all at `node`, INS included: the planner cannot use it (contingency planning
  // keeps plans off nodes without a fallback).
  void block(NodeId node) { navigation_mask_[node] = 0; }

  const AvailabilityParams& params() const { return params_; }
  const LatticeGeometry& geometry() const { return geometry_; }

  // Share of free nodes of layer k where `mode` is available (for reports).
  double layer_share(int k, NavigationMode mode, const OccupancyMap& map) const;
  double layer_share_wall(int k, const OccupancyMap& map) const;

  // Bytes of the tables held (capacities), for the memory accounting (problem/scenario.h).
  std::size_t bytes() const;

 private:
  static constexpr NodeId kNoFace = 0xffffffffu;  // no node id: ids are below the node count
  // The face of normal q (+x, -x, +y, -y) of building node `building` as node `node` sees it.
  WallFace face_seen_from(NodeId node, int q, NodeId building) const;

  AvailabilityParams params_;
  LatticeGeometry geometry_;
  double wall_sin_max_ = 0.5;  // sin(params_.wall_angle_deg)
  std::vector<std::uint8_t> navigation_mask_;
  // The sky view is not held (issue 16: 8 bytes a node): compute() hands each row's angles to
  // the rules while it has them; sky_view_angles() below recomputes the field when asked.
  // Landmarks: the nodes that see at least one (in node order), and for each of them its range
  // [offsets[r], offsets[r + 1]) of indices into the scenario's list.
  NodeSubset landmark_nodes_;
  std::vector<std::uint32_t> landmark_offsets_;
  std::vector<std::uint32_t> landmark_indices_;
  // Wall faces: the nodes with a face in range (in node order), and for each of them, per normal
  // (+x, -x, +y, -y), the building node owning the nearest qualifying face of the node's layer by
  // the range |X - c| (ties: smaller d, then the smaller coordinate along the wall), kNoFace when
  // none. d and the range follow from the two nodes (face_seen_from, the same arithmetic as the
  // face search), so 16 bytes per node near a wall hold what 96 did. The angle test depends only
  // on the normal, so the best of these four that passes it is the face docs/model.md section 2
  // selects.
  NodeSubset face_nodes_;
  std::vector<std::array<NodeId, 4>> face_buildings_;
};

// Building blocks, public so that tests and reports can use them on their own.

// Sky-view angle (radians) at a free position `p` over `map` (docs/model.md section 2); O(nodes).
double sky_view_angle(const OccupancyMap& map, const Vec3& p);
// The sky-view angle of every node (radians, indexed by NodeId, 0 for occupied nodes): the field
// compute() gives the GPS rule, bit for bit (8 bytes a node: for tests and reports, not held by
// the maps). `threads` splits it by rows of columns.
std::vector<double> sky_view_angles(const OccupancyMap& map, int threads = 1);
// The bounds compute() hands the rules for GPS threshold `threshold_rad` (see SkyViewBounds),
// indexed by NodeId ({0, 0} for occupied nodes): for tests and reports (16 bytes a node).
std::vector<SkyViewBounds> sky_view_bounds(const OccupancyMap& map, double threshold_rad,
                                           int threads = 1);
// Whether the downward camera at node `n` sees flat ground by the optical-flow rule (a direct sum
// over the footprint; compute() uses prefix sums). False for occupied or out-of-lattice nodes.
bool optical_flow_available(const OccupancyMap& map, const NodeIndex& n,
                            const AvailabilityParams& params);
// Whether landmark `l` is visible from position `p` (field of view and line of sight).
bool landmark_visible(const OccupancyMap& map, const Vec3& p, const Vec3& l,
                      const AvailabilityParams& params);

// Each registered guidance mode's availability hook (src/modes/<name>/availability.cc).
#define CORRIDOR_MODE_DECLARE(id, name)                                                      \
  namespace modes::name {                                                                    \
  std::optional<GuidanceReference> edge_reference(const AvailabilityMaps& maps, NodeId node, \
                                                  const Vec3& u);                            \
  }
CORRIDOR_GUIDANCE_MODES(CORRIDOR_MODE_DECLARE)
#undef CORRIDOR_MODE_DECLARE

inline std::optional<GuidanceReference> AvailabilityMaps::edge_reference(GuidanceMode mode,
                                                                         NodeId node,
                                                                         const Vec3& u) const {
#define CORRIDOR_MODE_CASE(id, name) \
  case GuidanceMode::id:             \
    return modes::name::edge_reference(*this, node, u);
  switch (mode) { CORRIDOR_GUIDANCE_MODES(CORRIDOR_MODE_CASE) }
#undef CORRIDOR_MODE_CASE
  return std::nullopt;  // not a registered mode
}

}  // namespace corridor
