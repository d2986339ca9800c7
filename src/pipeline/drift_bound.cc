#include "drift_bound.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <queue>
#include <type_traits>
#include <utility>

#include "clock.h"
#include "corridor/map/lattice_moves.h"
#include "corridor/search/edge_evaluator.h"

namespace corridor::internal {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

struct Move {
  NodeIndex delta;
  Vec3 delta_m = Vec3::Zero();
  int duration_class = -1;  // -1: the lattice is too thin for this move: never flown
};

std::array<Move, kLatticeMoveCount> lattice_moves(const LatticeGeometry& g) {
  std::array<Move, kLatticeMoveCount> moves{};
  for (std::size_t m = 0; m < kLatticeMoveCount; ++m) {
    moves[m].delta = kLatticeMoveOffsets[m];
    moves[m].delta_m = move_displacement_m(g, kLatticeMoveOffsets[m]);
  }
  return moves;
}

// A pair of nodes joined by `move`, or nullopt when the lattice has no such edge.
std::optional<std::pair<NodeId, NodeId>> sample_edge(const LatticeGeometry& g, const Move& move) {
  const NodeIndex a{move.delta.i < 0 ? g.size.i - 1 : 0, move.delta.j < 0 ? g.size.j - 1 : 0,
                    move.delta.k < 0 ? g.size.k - 1 : 0};
  const NodeIndex b = moved(a, move.delta);
  if (!g.contains(a) || !g.contains(b)) return std::nullopt;
  return std::pair{g.id(a), g.id(b)};
}

bool same_belief(const Belief<6>& x, const Belief<6>& y) {
  const auto close = [](const auto& a, const auto& b) {
    const double scale = std::max(a.cwiseAbs().maxCoeff(), 1e-300);
    return (a - b).cwiseAbs().maxCoeff() <= 1e-12 * scale;
  };
  return close(x.P, y.P) && close(x.E, y.E) && close(x.C, y.C);
}

using Joint = Eigen::Matrix<double, 12, 12>;

// The joint covariance [E C; C^T P] of a belief without the bias state.
Joint joint(const Belief<6>& b) {
  Joint j;
  j << b.E, b.C, b.C.transpose(), b.P;
  return j;
}

Belief<6> belief_of(const Joint& j) {
  Belief<6> b;
  b.E = j.topLeftCorner<6, 6>();
  b.C = j.topRightCorner<6, 6>();
  b.P = j.bottomRightCorner<6, 6>();
  return b;
}

double smallest_eigenvalue(const auto& m) {
  using M = std::decay_t<decltype(m)>;
  const Eigen::SelfAdjointEigenSolver<M> eigen(0.5 * (m + m.transpose()), Eigen::EigenvaluesOnly);
  return eigen.eigenvalues().minCoeff();
}

// sigma2(d) for d = 0 .. kDriftDepth: a lower bound on the smallest eigenvalue of E_X after any
// d INS waypoint edges from J = 0 (of any lattice moves, in any order); empty when two moves of
// one duration have different transfers. By induction: F_0 = 0; every d-edge chain leaves
// J >= X_c = T_c F_{d-1} T_c^T + Q_c for its last move's class c, and F_d = X_s - mu I, X_s the
// shortest move's and mu the most negative eigenvalue of X_c - X_s over the classes, lies below
// every X_c (longer moves add more noise, but not in every direction of J by a hair).
std::vector<double> drift_floors(const PlanningContext& context, ExecutionModelKind model,
                                 std::array<Move, kLatticeMoveCount>& moves, int depth) {
  const LatticeGeometry& g = context.geometry();
  EdgeEvaluator<6> evaluator(context, model);
  const double speed = context.scenario.vehicle.speed;
  struct Class {
    double duration_s;
    NodeId a, b;
  };
  std::vector<Class> classes;
  const auto fly = [&](const Class& c, Belief<6> belief) {
    evaluator.propagate_along(c.a, c.b, NavigationMode::kIns, GuidanceMode::kWaypoint, std::nullopt,
                              belief);
    return belief;
  };
  for (Move& move : moves) {
    const auto edge = sample_edge(g, move);
    if (!edge) continue;
    move.duration_class = -1;
    const double duration = move.delta_m.norm() / speed;
    for (std::size_t c = 0; c < classes.size(); ++c) {
      if (classes[c].duration_s == duration) move.duration_class = int(c);
    }
    const Class own{duration, edge->first, edge->second};
    if (move.duration_class < 0) {
      move.duration_class = int(classes.size());
      classes.push_back(own);
      continue;
    }
    // The run transfers are tabled by duration (EdgePropagator::precompute_runs), so a move of a
    // class's duration has the class's transfer; checked from J = 0 and from a belief with every
    // block filled (two edges of the class).
    const Class& c = classes[std::size_t(move.duration_class)];
    const Belief<6> zero;
    const Belief<6> filled = fly(c, fly(c, zero));
    if (!same_belief(fly(c, zero), fly(own, zero)) ||
        !same_belief(fly(c, filled), fly(own, filled))) {
      return {};
    }
  }
  if (classes.empty()) return {};
  std::size_t shortest = 0;
  for (std::size_t c = 1; c < classes.size(); ++c) {
    if (classes[c].duration_s < classes[shortest].duration_s) shortest = c;
  }
  std::vector<double> floors(std::size_t(depth) + 1, 0.0);
  Joint F = Joint::Zero();
  for (int d = 1; d <= depth; ++d) {
    const Belief<6> from = belief_of(F);
    const Joint X_s = joint(fly(classes[shortest], from));
    double mu = 0.0;
    for (std::size_t c = 0; c < classes.size(); ++c) {
      if (c == shortest) continue;
      mu = std::max(mu, -smallest_eigenvalue(Joint(joint(fly(classes[c], from)) - X_s)));
    }
    // A margin above the rounding of the propagation and of the eigenvalues (relative 1e-12).
    mu += 1e-12 * X_s.cwiseAbs().maxCoeff();
    F = X_s - mu * Joint::Identity();
    const Mat3 E_X = F.topLeftCorner<3, 3>();
    floors[std::size_t(d)] = std::max(0.0, smallest_eigenvalue(E_X));
  }
  return floors;
}

}  // namespace

std::optional<DriftBound> drift_bound(const PlanningContext& context, const ModeSet& modes,
                                      ExecutionModelKind execution_model, double stop_at_ms) {
  // Polled every 4096 nodes of each pass over the map: past `stop_at_ms` the bound gives up.
  std::uint32_t polls = 0;
  const auto out_of_time = [&] {
    return std::isfinite(stop_at_ms) && (++polls & 4095) == 0 && now_ms() > stop_at_ms;
  };
  if (execution_model != ExecutionModelKind::kJoint || context.scenario.navigation.bias_state ||
      context.cost_to_go == nullptr || context.start == nullptr ||
      !modes.has(NavigationMode::kIns) || !modes.has(GuidanceMode::kWaypoint)) {
    return std::nullopt;
  }
  for (int guid = 0; guid < kGuidanceModeCount; ++guid) {
    const auto mode = GuidanceMode(guid);
    if (modes.has(mode) && mode != GuidanceMode::kWaypoint &&
        mode != GuidanceMode::kWallFollowing) {
      return std::nullopt;
    }
  }
  const LatticeGeometry& g = context.geometry();
  if (!g.contains(context.start->node)) return std::nullopt;
  std::array<Move, kLatticeMoveCount> moves = lattice_moves(g);
  for (Move& move : moves) {
    if (sample_edge(g, move)) move.duration_class = 0;  // set properly by drift_floors
  }
  DriftBound bound;

  // Depth: the shortest chain of edges into INS-only nodes that ends at each INS-only node, from
  // any other free node or from K (depth 0). Every lattice move between free nodes counts,
  // flyable or not: more edges only shorten chains, which keeps the floor a floor.
  const std::size_t count = g.node_count();
  const bool wall_following = modes.has(GuidanceMode::kWallFollowing);
  const std::uint8_t ins = bit(NavigationMode::kIns);
  constexpr std::uint8_t kUnset = 0xff;
  const NodeId start = g.id(context.start->node);
  std::vector<std::uint8_t> depth(count, 0);
  std::vector<NodeId> ins_only;
  for (NodeId n = 0; n < NodeId(count); ++n) {
    if (out_of_time()) return std::nullopt;
    if (n == start || context.map.occupied(n)) continue;
    if ((context.availability.navigation_mask(n) & modes.navigation) == ins &&
        !(wall_following && context.availability.wall_in_range(n))) {
      depth[n] = kUnset;
      ins_only.push_back(n);
    }
  }
  bound.ins_only_nodes = ins_only.size();
  if (ins_only.empty()) return bound;
  const auto each_neighbour = [&](NodeId n, auto&& visit) {
    const NodeIndex a = g.index(n);
    for (const Move& move : moves) {
      if (move.duration_class < 0) continue;
      const NodeIndex b = moved(a, move.delta);
      if (g.contains(b)) visit(g.id(b));
    }
  };
  std::vector<NodeId> frontier;
  for (const NodeId n : ins_only) {
    bool next_to_aided = false;
    each_neighbour(n, [&](NodeId nb) {
      next_to_aided = next_to_aided || (depth[nb] == 0 && !context.map.occupied(nb));
    });
    if (next_to_aided) frontier.push_back(n);
  }
  for (const NodeId n : frontier) depth[n] = 1;
  int deepest = frontier.empty() ? kDriftDepth : 1;
  for (std::uint8_t d = 1; d < kDriftDepth && !frontier.empty(); ++d) {
    std::vector<NodeId> next;
    for (const NodeId n : frontier) {
      if (out_of_time()) return std::nullopt;
      each_neighbour(n, [&](NodeId nb) {
        if (depth[nb] != kUnset) return;
        depth[nb] = std::uint8_t(d + 1);
        next.push_back(nb);
      });
    }
    if (!next.empty()) deepest = d + 1;
    frontier = std::move(next);
  }
  for (const NodeId n : ins_only) {
    if (depth[n] == kUnset) {
      depth[n] = kDriftDepth;
      deepest = kDriftDepth;
    }
  }

  bound.sigma2_m2 = drift_floors(context, execution_model, moves, deepest);
  if (bound.sigma2_m2.empty()) return std::nullopt;

  // The INS-only nodes where even the floor shape S + 4 sigma2(d) I is not posable hold no state
  // (the goal first: when it is one, no path is left at all).
  const Mat3 S = safety_shape(context.scenario.vehicle.safety_distance);
  const CostToGo& base = *context.cost_to_go;
  const NodeId goal = base.goal();
  std::vector<bool> usable(count, false);
  for (NodeId n = 0; n < NodeId(count); ++n) usable[n] = std::isfinite(base.at(n));
  const auto block_if_no_belief_fits = [&](NodeId n) {
    if (!usable[n] || depth[n] == 0) return;
    const Mat3 floor_shape = S + 4.0 * bound.sigma2_m2[depth[n]] * Mat3::Identity();
    if (!context.safety.posable(g.position(n), floor_shape)) {
      usable[n] = false;
      ++bound.blocked_nodes;
    }
  };
  block_if_no_belief_fits(goal);
  if (usable[goal]) {
    for (const NodeId n : ins_only) {
      if (n != goal) block_if_no_belief_fits(n);
    }
    if (bound.blocked_nodes == 0) return bound;  // the S-only table as it is
  }
  // The S-only table without the blocked nodes and every node they cut off from the goal (a flood
  // over the lattice's moves between usable nodes: a relaxation of the search's edges). Infinity
  // where no state can reach the goal is admissible, and consistent on every edge a state can
  // fly. Raising the rest by the floors of the edge costs as well (a Dijkstra with the floor
  // shapes at both ends) gains a few per cent of the table and no expansion on the suite
  // (docs/replanning.md), for about a third of the session's set-up time.
  std::vector<double> cost(count, kInfinity);
  if (usable[goal]) {
    std::vector<bool> reached(count, false);
    std::vector<NodeId> stack{goal};
    reached[goal] = true;
    while (!stack.empty()) {
      if (out_of_time()) return std::nullopt;
      const NodeId b = stack.back();
      stack.pop_back();
      cost[b] = base.at(b);
      each_neighbour(b, [&](NodeId a) {
        if (reached[a] || !usable[a]) return;
        reached[a] = true;
        stack.push_back(a);
      });
    }
  }
  bound.table = CostToGo::from_table(std::move(cost), goal);
  return bound;
}

}  // namespace corridor::internal
