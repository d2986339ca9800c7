#include "corridor/search/start_state.h"

#include "corridor/search/edge_evaluator.h"

namespace corridor {
namespace {

template <int N>
std::vector<StartState> along(const PlanningContext& context, std::span<const PathStep> steps,
                              ExecutionModelKind kind) {
  std::vector<StartState> out;
  if (steps.empty()) return out;
  const LatticeGeometry& g = context.geometry();
  internal::EdgeEvaluator<N> evaluator(context, kind);
  Belief<N> belief = evaluator.initial_belief();
  const auto record = [&](const NodeIndex& node) {
    StartState& s = out.emplace_back();
    s.node = node;
    s.P = belief.P;
    s.E = belief.E;
    s.C = belief.C;
  };
  record(steps.front().node);
  for (std::size_t e = 1; e < steps.size(); ++e) {
    if (!g.contains(steps[e].node) || !g.contains(steps[e - 1].node)) break;
    if (!evaluator.propagate(g.id(steps[e - 1].node), g.id(steps[e].node), steps[e].navigation,
                             steps[e].guidance, belief)) {
      break;
    }
    record(steps[e].node);
  }
  return out;
}

}  // namespace

std::vector<StartState> beliefs_along(const PlanningContext& context,
                                      std::span<const PathStep> steps,
                                      ExecutionModelKind execution_model) {
  return context.scenario.navigation.bias_state ? along<9>(context, steps, execution_model)
                                                : along<6>(context, steps, execution_model);
}

}  // namespace corridor
