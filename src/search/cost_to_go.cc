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
  // 0: not yet asked, 1: S fits, 2: it does not.
  std::vector<std::uint8_t> fits(g.node_count(), 0);
  const auto posable = [&](NodeId n) {
    if (fits[n] == 0) {
      fits[n] = !context.map.occupied(n) && context.safety.posable(g.position(n), S) ? 1 : 2;
    }
    return fits[n] == 1;
  };
  if (!posable(goal)) return table;

  using Item = std::pair<double, NodeId>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  table.cost_[goal] = 0.0;
  open.push({0.0, goal});
  std::uint32_t settled = 0;
  while (!open.empty()) {
    const double d = open.top().first;  // not a structured binding: the lambda below reads it
    const NodeId n = open.top().second;
    open.pop();
    if (d > table.cost_[n]) continue;
    if ((++settled & 4095) == 0 && stop_requested(stop, "cost-to-go table")) {
      table.cost_.assign(g.node_count(), 0.0);
      return table;
    }
    const NodeIndex a = g.index(n);
    internal::for_each_neighbour(g, a, moves, [&](int m, NodeId nb) {
      // Edges are symmetric: the move from nb back to n costs the same.
      const double next = d + moves[std::size_t(m)].min_cost;
      if (next >= table.cost_[nb] || !posable(nb)) return;
      table.cost_[nb] = next;
      open.push({next, nb});
    });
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
