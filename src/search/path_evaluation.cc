#include "corridor/search/path_evaluation.h"

#include <cmath>
#include <cstdlib>
#include <optional>
#include <vector>

#include "corridor/search/edge_evaluator.h"
#include "corridor/search/risk.h"
#include "edge_risk.h"
#include "format.h"

namespace corridor {

using internal::format_index;

bool are_neighbours(const NodeIndex& a, const NodeIndex& b) {
  const int di = std::abs(a.i - b.i), dj = std::abs(a.j - b.j), dk = std::abs(a.k - b.k);
  return di <= 1 && dj <= 1 && dk <= 1 && (di + dj + dk) > 0;
}

std::vector<NodeIndex> nodes_near_segment(const LatticeGeometry& geometry, const NodeIndex& a,
                                          const NodeIndex& b) {
  const Vec3 pa = geometry.position(a);
  const Vec3 pb = geometry.position(b);
  const double spacing = 0.5 * geometry.resolution.minCoeff();
  const int samples = std::max(1, int(std::ceil((pb - pa).norm() / spacing)));
  std::vector<NodeIndex> nodes;
  for (int s = 1; s <= samples; ++s) {
    const Vec3 p = pa + (double(s) / samples) * (pb - pa);
    const NodeIndex n = geometry.nearest_unclamped(p);
    if (n == a) continue;
    if (!nodes.empty() && nodes.back() == n) continue;
    nodes.push_back(n);
  }
  return nodes;
}

std::vector<PathStep> steps_of(const PlanPath& path) {
  std::vector<PathStep> steps;
  steps.reserve(path.nodes.size());
  for (const PlanNode& node : path.nodes) {
    steps.push_back({node.index, node.navigation.value_or(NavigationMode::kIns),
                     node.guidance.value_or(GuidanceMode::kWaypoint)});
  }
  return steps;
}

std::string segment_availability_problem(const PlanningContext& context, const PathStep& from,
                                         const PathStep& to) {
  const LatticeGeometry& g = context.geometry();
  if (!g.contains(from.node) || !g.contains(to.node)) return "leaves the map";
  if (from.node == to.node) return "has zero length";
  if (!context.scenario.modes.has(to.navigation) || !context.scenario.modes.has(to.guidance)) {
    return "uses a mode the vehicle does not have";
  }
  const Vec3 u = (g.position(to.node) - g.position(from.node)).normalized();
  const std::vector<NodeIndex> near = are_neighbours(from.node, to.node)
                                          ? std::vector<NodeIndex>{to.node}
                                          : nodes_near_segment(g, from.node, to.node);
  for (const NodeIndex& n : near) {
    if (!g.contains(n)) return "passes outside the map at node " + format_index(n);
    const NodeId id = g.id(n);
    if (context.map.occupied(id)) return "passes through occupied node " + format_index(n);
    if (!context.availability.available(id, to.navigation)) {
      return std::string(to_string(to.navigation)) + " navigation is not available at node " +
             format_index(n);
    }
    if (descriptor(to.guidance).needs_edge_reference &&
        !context.availability.edge_reference(to.guidance, id, u).has_value()) {
      return std::string(descriptor(to.guidance).unavailable_text) + " in this direction at node " +
             format_index(n);
    }
  }
  return {};
}

namespace {

template <int N>
PlanNode make_node(const LatticeGeometry& g, const PathStep& step, double t, const Belief<N>& b) {
  PlanNode node;
  node.index = step.node;
  node.position = g.position(step.node);
  node.t_s = t;
  node.P = b.P.template topLeftCorner<6, 6>();
  node.E = b.E;
  return node;
}

template <int N>
PathEvaluation evaluate(const PlanningContext& context, std::span<const PathStep> steps,
                        ExecutionModelKind kind, const PathEvaluationOptions& options) {
  PathEvaluation result;
  const LatticeGeometry& g = context.geometry();
  const auto fail = [&](std::size_t edge, std::string problem) {
    result.failed_edge = edge;
    result.problem = std::move(problem);
    return result;
  };
  if (steps.empty()) return fail(0, "the path is empty");
  const PathStep& first = steps.front();
  if (!g.contains(first.node)) return fail(0, "the first node is outside the map");
  if (context.map.occupied(g.id(first.node))) return fail(0, "the first node is occupied");

  internal::EdgeEvaluator<N> evaluator(context, kind);
  Belief<N> belief = evaluator.initial_belief();
  Mat3 shape = evaluator.shape(belief);
  if (!context.safety.posable(g.position(first.node), shape)) {
    return fail(0, "the first node is not posable with the initial covariance");
  }
  result.path.nodes.push_back(make_node(g, first, 0.0, belief));

  std::optional<internal::TracedEdgeRisk<N>> risk;
  if (options.collision_risk) risk.emplace(context);
  EdgePlanes previous_planes;
  double t = 0.0;
  for (std::size_t e = 1; e < steps.size(); ++e) {
    std::optional<double> edge_risk;
    // Traced before the untraced flight, on a copy: the path's beliefs are those without risk.
    // An edge off the map or of zero length is not traced: fly() refuses it.
    if (risk && g.contains(steps[e].node) && steps[e].node != steps[e - 1].node) {
      const NodeId a = g.id(steps[e - 1].node), b = g.id(steps[e].node);
      EdgePlanes planes;
      edge_risk = risk->edge(
          g.position(a), g.position(b), belief,
          [&](Belief<N>& traced, std::vector<Belief<N>>* sub_steps) {
            return evaluator.propagate(a, b, steps[e].navigation, steps[e].guidance, traced,
                                       nullptr, sub_steps);
          },
          e == 1 ? nullptr : &previous_planes, &planes);
      previous_planes = planes;
    }
    internal::SegmentOutcome<N> flown = evaluator.fly(steps[e - 1], belief, shape, steps[e]);
    if (!flown.ok()) {
      return fail(e - 1, "edge into node " + format_index(steps[e].node) + " (" +
                             std::string(to_string(steps[e].navigation)) + ", " +
                             std::string(to_string(steps[e].guidance)) + "): " + flown.problem);
    }
    const double length = (g.position(steps[e].node) - g.position(steps[e - 1].node)).norm();
    if (risk) {
      // fly() checks what the traced propagate() does: an edge that flies was traced.
      if (!edge_risk) {
        return fail(e - 1, "edge into node " + format_index(steps[e].node) +
                               ": its sub-steps could not be traced");
      }
      result.risk_per_edge.push_back(*edge_risk);
      result.risk_bound += *edge_risk;
    }
    result.path.cost_m3 += flown.cost;
    result.path.length_m += length;
    t += length / context.scenario.vehicle.speed;
    PlanNode node = make_node(g, steps[e], t, flown.belief);
    node.navigation = steps[e].navigation;
    node.guidance = steps[e].guidance;
    node.guidance_reference = flown.guidance_reference;
    result.path.nodes.push_back(std::move(node));
    belief = flown.belief;
    shape = flown.shape;
  }
  result.valid = true;
  return result;
}

}  // namespace

PathEvaluation evaluate_path(const PlanningContext& context, std::span<const PathStep> steps,
                             ExecutionModelKind execution_model,
                             const PathEvaluationOptions& options) {
  return context.scenario.navigation.bias_state
             ? evaluate<9>(context, steps, execution_model, options)
             : evaluate<6>(context, steps, execution_model, options);
}

}  // namespace corridor
