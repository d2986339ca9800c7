#include "corridor/search/cost_to_go.h"

#include <queue>
#include <utility>

#include "corridor/safety/safety.h"
#include "moves.h"

namespace corridor {

CostToGo CostToGo::compute(const PlanningContext& context, NodeId goal, const StopCondition* stop) {
  const LatticeGeometry& g = context.geometry();
  const Mat3 S = safety_shape(context.scenario.vehicle.safety_distance);
  CostToGo table;
  table.goal_ = goal;
  table.cost_.assign(g.node_count(), std::numeric_limits<double>::infinity());

  const auto moves = internal::lattice_moves(g, context.cost, S);
  // Whether S fits at a node is asked once, the first time the node could be improved, and kept
  // in the table itself (issue 16: no byte a node on the side): +infinity not yet asked (a node
  // that fits gets a finite cost at once), kDoesNotFit when it does not, which no cost improves.
  constexpr double kDoesNotFit = -1.0;
  double* cost = table.cost_.data();
  const auto posable = [&](NodeId n) {
    if (!context.map.occupied(n) && context.safety.posable(g.position(n), S)) return true;
    cost[n] = kDoesNotFit;
    return false;
  };
  if (!posable(goal)) {
    table.cost_.assign(g.node_count(), std::numeric_limits<double>::infinity());
    return table;
  }

  using Item = std::pair<double, NodeId>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  table.cost_[goal] = 0.0;
  open.push({0.0, goal});
  std::uint32_t settled = 0;
  while (!open.empty()) {
    const double d = open.top().first;  // not a structured binding: the lambda below reads it
    const NodeId n = open.top().second;
    open.pop();
    if (d > cost[n]) continue;
    if ((++settled & 4095) == 0 && stop_requested(stop, "cost-to-go table")) {
      table.cost_.assign(g.node_count(), 0.0);
      return table;
    }
    const NodeIndex a = g.index(n);
    internal::for_each_neighbour(g, a, moves, [&](int m, NodeId nb) {
      // Edges are symmetric: the move from nb back to n costs the same.
      const double next = d + moves[std::size_t(m)].min_cost;
      if (next >= cost[nb] || (cost[nb] == std::numeric_limits<double>::infinity() && !posable(nb)))
        return;
      cost[nb] = next;
      open.push({next, nb});
    });
  }
  for (double& c : table.cost_) {
    if (c == kDoesNotFit) c = std::numeric_limits<double>::infinity();
  }
  return table;
}

CostToGo CostToGo::from_table(std::vector<double> cost, NodeId goal) {
  CostToGo table;
  table.cost_ = std::move(cost);
  table.goal_ = goal;
  return table;
}

}  // namespace corridor
