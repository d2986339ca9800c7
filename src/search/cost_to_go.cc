#include "corridor/search/cost_to_go.h"

#include <array>
#include <queue>

#include "corridor/safety/safety.h"

namespace corridor {

CostToGo CostToGo::compute(const PlanningContext& context, NodeId goal) {
  const LatticeGeometry& g = context.geometry();
  const Mat3 S = safety_shape(context.scenario.vehicle.safety_distance);
  CostToGo table;
  table.goal_ = goal;
  table.cost_.assign(g.node_count(), std::numeric_limits<double>::infinity());

  struct Move {
    int di, dj, dk;
    double cost;
  };
  std::array<Move, 26> moves{};
  int m = 0;
  for (int dk = -1; dk <= 1; ++dk) {
    for (int dj = -1; dj <= 1; ++dj) {
      for (int di = -1; di <= 1; ++di) {
        if (di == 0 && dj == 0 && dk == 0) continue;
        const Vec3 delta(di * g.resolution.x(), dj * g.resolution.y(), dk * g.resolution.z());
        moves[std::size_t(m++)] = {di, dj, dk, context.cost.edge_cost(Vec3::Zero(), S, delta, S)};
      }
    }
  }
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
  while (!open.empty()) {
    const auto [d, n] = open.top();
    open.pop();
    if (d > table.cost_[n]) continue;
    const NodeIndex a = g.index(n);
    for (const Move& move : moves) {
      const NodeIndex b{a.i + move.di, a.j + move.dj, a.k + move.dk};
      if (!g.contains(b)) continue;
      const NodeId nb = g.id(b);
      const double next = d + move.cost;  // edges are symmetric: the move from b to n costs the same
      if (next >= table.cost_[nb] || !posable(nb)) continue;
      table.cost_[nb] = next;
      open.push({next, nb});
    }
  }
  return table;
}

}  // namespace corridor
