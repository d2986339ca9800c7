#include "corridor/simulation/shortest_safe_path.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <tuple>

#include "corridor/map/lattice_moves.h"
#include "corridor/safety/safety.h"

namespace corridor {
namespace {

std::string index_text(const NodeIndex& n) {
  return "(" + std::to_string(n.i) + ", " + std::to_string(n.j) + ", " + std::to_string(n.k) + ")";
}

}  // namespace

Result<ShortestPath> shortest_safe_path(const PlanningContext& context) {
  const LatticeGeometry& g = context.geometry();
  const Mat3 S = safety_shape(context.scenario.vehicle.safety_distance);
  const std::optional<NodeIndex> start = g.nearest(context.scenario.start);
  const std::optional<NodeIndex> goal = g.nearest(context.scenario.goal);
  if (!start || !goal) {
    return make_error(ErrorCode::kInvalidInput, "start or goal lies outside the map");
  }

  // Posability with S alone, answered once per node: 0 unknown, 1 posable, 2 not.
  std::vector<std::uint8_t> posable(g.node_count(), 0);
  const auto is_posable = [&](NodeId id) {
    if (posable[id] == 0) {
      posable[id] = !context.map.occupied(id) && context.safety.posable(g.position(id), S) ? 1 : 2;
    }
    return posable[id] == 1;
  };
  const NodeId start_id = g.id(*start);
  const NodeId goal_id = g.id(*goal);
  if (!is_posable(start_id) || !is_posable(goal_id)) {
    return make_error(ErrorCode::kNotPosable,
                      "the safety ellipsoid alone does not fit at the " +
                          std::string(!is_posable(start_id) ? "start " + index_text(*start)
                                                            : "goal " + index_text(*goal)));
  }

  const double infinity = std::numeric_limits<double>::infinity();
  std::vector<double> cost(g.node_count(), infinity);
  std::vector<NodeId> parent(g.node_count(), std::numeric_limits<NodeId>::max());
  std::vector<bool> closed(g.node_count(), false);
  const Vec3 goal_position = g.position(goal_id);
  using Entry = std::tuple<double, NodeId>;  // f, node: the smaller node id wins a tie
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  cost[start_id] = 0.0;
  open.emplace((g.position(start_id) - goal_position).norm(), start_id);

  ShortestPath result;
  while (!open.empty()) {
    const NodeId id = std::get<1>(open.top());
    open.pop();
    if (closed[id]) continue;
    closed[id] = true;
    ++result.expanded;
    if (id == goal_id) break;
    const NodeIndex n = g.index(id);
    const Vec3 p = g.position(id);
    for (const NodeIndex& offset : kLatticeMoveOffsets) {
      const NodeIndex m = moved(n, offset);
      if (!g.contains(m)) continue;
      const NodeId mid = g.id(m);
      if (closed[mid] || !is_posable(mid)) continue;
      const Vec3 q = g.position(mid);
      const double next = cost[id] + (q - p).norm();
      if (!(next < cost[mid])) continue;
      // Both ends are posable, so the swept part decides traversability.
      if (!context.safety.sweep_clear(p, S, q, S)) continue;
      cost[mid] = next;
      parent[mid] = id;
      open.emplace(next + (q - goal_position).norm(), mid);
    }
  }
  if (!closed[goal_id]) {
    return make_error(ErrorCode::kNoPath,
                      "no path from start to goal for the safety ellipsoid alone");
  }
  for (NodeId id = goal_id;; id = parent[id]) {
    result.nodes.push_back(g.index(id));
    if (id == start_id) break;
  }
  std::reverse(result.nodes.begin(), result.nodes.end());
  result.length_m = cost[goal_id];
  return result;
}

std::vector<PathStep> baseline_steps(const PlanningContext& context,
                                     const std::vector<NodeIndex>& nodes) {
  std::vector<PathStep> steps;
  steps.reserve(nodes.size());
  for (const NodeIndex& n : nodes) {
    const bool gps = context.availability.available(context.geometry().id(n), NavigationMode::kGps);
    steps.push_back(
        {n, gps ? NavigationMode::kGps : NavigationMode::kIns, GuidanceMode::kWaypoint});
  }
  return steps;
}

}  // namespace corridor
