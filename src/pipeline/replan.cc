#include "corridor/pipeline/replan.h"

#include <cmath>
#include <string>

#include "clock.h"
#include "drift_bound.h"

namespace corridor {
namespace {

Error invalid(std::string message) {
  return make_error(ErrorCode::kInvalidInput, std::move(message));
}

// Whether b equals a within `relative` of a's largest entry.
bool close(const Mat6& a, const Mat6& b, double relative) {
  const double scale = std::max(a.cwiseAbs().maxCoeff(), 1e-300);
  return (a - b).cwiseAbs().maxCoeff() <= relative * scale;
}

void shift_times(PlanPath& path, double t0_s) {
  for (PlanNode& node : path.nodes) node.t_s += t0_s;
}

// The raw path's node where the smoothed path's node K lies (smoothing keeps a subsequence of the
// raw nodes), searching forward so that a path crossing itself finds the right visit.
std::optional<std::size_t> raw_index_of(const Plan& plan, std::size_t k) {
  std::size_t r = 0;
  for (std::size_t s = 0; s <= k; ++s) {
    while (r < plan.raw.nodes.size() && plan.raw.nodes[r].index != plan.smoothed.nodes[s].index) {
      ++r;
    }
    if (r == plan.raw.nodes.size()) return std::nullopt;
    if (s < k) ++r;
  }
  return r;
}

}  // namespace

std::optional<StartState> start_state_of(const Plan& plan) {
  if (!plan.replan || plan.smoothed.empty()) return std::nullopt;
  const PlanNode& first = plan.smoothed.nodes.front();
  StartState s;
  s.node = first.index;
  s.P = first.P;
  s.E = first.E;
  s.C = plan.replan->C;
  return s;
}

Result<PlannerOptions> planner_options_of(const Plan& plan) {
  PlannerOptions options;
  options.execution_model = plan.execution_model;  // the plan reader refuses an unknown model
  Result<ModeSet> modes = parse_mode_set(plan.modes);
  if (!modes) return invalid("the plan's modes: " + modes.error().message);
  options.modes = *modes;
  return options;
}

Result<std::vector<Observation>> ReplanSession::observations_of(const Plan& plan) {
  std::vector<Observation> out;
  if (!plan.replan) return out;
  for (const std::string& text : plan.replan->observations) {
    Result<Observation> o = parse_observation(text);
    if (!o) return invalid("the plan's replan.observations: " + o.error().message);
    out.push_back(*o);
  }
  return out;
}

namespace {

// The belief at smoothed node `k` of `plan` over `maps` (the plan's own observations applied).
Result<StartState> belief_over(const PlanningSession& session, const AvailabilityMaps& maps,
                               const Plan& plan, std::size_t k) {
  if (plan.smoothed.empty()) return invalid("the plan has no smoothed path");
  if (k >= plan.smoothed.nodes.size()) {
    return invalid("node " + std::to_string(k) + " is beyond the plan's " +
                   std::to_string(plan.smoothed.nodes.size()) + " smoothed nodes (0 to " +
                   std::to_string(plan.smoothed.nodes.size() - 1) + ")");
  }
  const Result<PlannerOptions> options = planner_options_of(plan);
  if (!options) return options.error();
  const std::optional<StartState> start = start_state_of(plan);
  PlanningContext context = session.context();
  const PlanningContext with_maps{context.scenario,         context.map,  maps,
                                  context.safety,           context.cost, context.cost_to_go,
                                  start ? &*start : nullptr};
  const std::vector<PathStep> all = steps_of(plan.smoothed);
  const std::span<const PathStep> steps(all.data(), k + 1);
  const std::vector<StartState> beliefs = beliefs_along(with_maps, steps, options->execution_model);
  const PlanNode& node = plan.smoothed.nodes[k];
  if (beliefs.size() != k + 1 || !close(node.P, beliefs.back().P.topLeftCorner<6, 6>(), 1e-6) ||
      !close(node.E, beliefs.back().E, 1e-6)) {
    return invalid("the plan's P and E at node " + std::to_string(k) +
                   " are not what its path predicts in this scenario (a plan of another "
                   "scenario or mode set, or an edited file)");
  }
  return beliefs.back();
}

// Whether `prepared`, a replan from node `k` under the observations `observed`, is what a search
// from the context's start would return: same plan, K, observations, modes and weight, and, for a
// found plan, its smoothed path
// re-evaluated from this belief gives its own cost and final P and E (relative 1e-9).
bool prepared_still_holds(const PlanningContext& context, const Plan& prepared, const Plan& plan,
                          std::size_t k, const std::vector<std::string>& observed,
                          const ReplanRequest& request, const PlannerOptions& options) {
  const ExecutionModelKind execution_model = options.execution_model;
  if (!prepared.replan || prepared.scenario != plan.scenario || prepared.modes != plan.modes ||
      prepared.execution_model != execution_model ||
      prepared.stats.suboptimality != options.suboptimality || prepared.replan->from_node != k ||
      prepared.replan->observations != observed) {
    return false;
  }
  // A proof that no path is left holds for the same inputs: the plan's own belief at K (a reported
  // one cannot be compared: the result has no path to re-evaluate).
  if (prepared.status == PlanStatus::kNoPath) return !request.belief;
  if (prepared.status != PlanStatus::kFound || prepared.smoothed.empty() ||
      prepared.smoothed.nodes.front().index != context.start->node) {
    return false;
  }
  const PathEvaluation again = evaluate_path(context, steps_of(prepared.smoothed), execution_model);
  if (!again.valid || again.path.nodes.size() != prepared.smoothed.nodes.size()) return false;
  const PlanNode& a = again.path.nodes.back();
  const PlanNode& b = prepared.smoothed.nodes.back();
  return std::abs(again.path.cost_m3 - prepared.smoothed.cost_m3) <=
             1e-9 * prepared.smoothed.cost_m3 &&
         close(a.P, b.P, 1e-9) && close(a.E, b.E, 1e-9);
}

}  // namespace

Result<StartState> ReplanSession::belief_at(const Plan& plan, std::size_t node) const {
  Result<std::vector<Observation>> previous = observations_of(plan);
  if (!previous) return previous.error();
  if (previous->empty()) return belief_over(session_, session_.availability(), plan, node);
  AvailabilityMaps maps = session_.availability();
  for (const Observation& o : *previous) {
    apply_observation(o, session_.scenario(), Vec3::Zero(), maps);
  }
  return belief_over(session_, maps, plan, node);
}

Result<ReplanResult> ReplanSession::replan(const Plan& plan, const ReplanRequest& request) const {
  const double t0 = now_ms();
  const Scenario& scenario = session_.scenario();
  if (plan.status != PlanStatus::kFound || plan.smoothed.empty()) {
    return invalid("the plan has no path to replan (status " + std::string(to_string(plan.status)) +
                   ")");
  }
  const std::size_t k = request.at_node;
  const std::size_t n = plan.smoothed.nodes.size();
  if (k + 1 >= n) {
    return invalid(k + 1 == n ? "node " + std::to_string(k) +
                                    " is the goal: nothing is left to replan (nodes 0 to " +
                                    std::to_string(n - 2) + " can be)"
                              : "node " + std::to_string(k) + " is beyond the plan's " +
                                    std::to_string(n) + " smoothed nodes (0 to " +
                                    std::to_string(n - 1) + ")");
  }
  Result<PlannerOptions> parsed = planner_options_of(plan);
  if (!parsed) return parsed.error();
  PlannerOptions options = request.search;
  options.modes = parsed->modes;
  options.execution_model = parsed->execution_model;

  Result<std::vector<Observation>> previous = observations_of(plan);
  if (!previous) return previous.error();
  const Vec3 here = plan.smoothed.nodes[k].position;
  std::vector<Observation> fresh = request.observations;
  for (Observation& o : fresh) {
    if (std::string problem = observation_problem(o, scenario); !problem.empty()) {
      return invalid(problem);
    }
    // Recorded with where it was made, so that a later replan applies the same change.
    if (o.kind == ObservationKind::kWallMissing && !o.near_m) o.near_m = here;
  }

  // The maps as the plan knew them, for its belief at K; then the new observations.
  AvailabilityMaps maps = session_.availability();
  for (const Observation& o : *previous) apply_observation(o, scenario, here, maps);
  StartState start;
  if (request.belief) {
    start = *request.belief;
    if (start.P.rows() != start.P.cols() || (start.P.rows() != 6 && start.P.rows() != 9)) {
      return invalid("the given belief's P is not 6 x 6 (or 9 x 9 with the bias state)");
    }
  } else {
    Result<StartState> belief = belief_over(session_, maps, plan, k);
    if (!belief) return belief.error();
    start = std::move(*belief);
  }
  start.node = plan.smoothed.nodes[k].index;
  for (const Observation& o : fresh) apply_observation(o, scenario, here, maps);
  ReplanResult result;
  const double t_maps = now_ms();
  result.maps_ms = t_maps - t0;

  const PlanningContext& base = session_.context();
  const PlanningContext context{base.scenario, base.map,        maps,  base.safety,
                                base.cost,     base.cost_to_go, &start};
  Plan out;
  if (request.keep_valid_remainder) {
    const std::vector<PathStep> all = steps_of(plan.smoothed);
    const std::span<const PathStep> rest(all.data() + k, all.size() - k);
    PathEvaluation kept = evaluate_path(context, rest, options.execution_model);
    if (kept.valid) {
      result.kept = true;
      out.scenario = plan.scenario;
      out.modes = plan.modes;
      out.execution_model = plan.execution_model;
      out.georeference = plan.georeference;
      out.status = PlanStatus::kFound;
      out.smoothed = std::move(kept.path);
      out.raw = out.smoothed;
      if (const auto r = raw_index_of(plan, k)) {
        const std::vector<PathStep> raw_all = steps_of(plan.raw);
        const std::span<const PathStep> raw_rest(raw_all.data() + *r, raw_all.size() - *r);
        if (PathEvaluation raw = evaluate_path(context, raw_rest, options.execution_model);
            raw.valid) {
          out.raw = std::move(raw.path);
        }
      }
      for (PlanPath* path : {&out.raw, &out.smoothed}) {
        for (std::size_t i = 0; i < path->nodes.size(); ++i) {
          // lat_lon of the kept nodes are the original plan's (same positions).
          const auto& source = path == &out.smoothed ? plan.smoothed.nodes : plan.raw.nodes;
          for (const PlanNode& s : source) {
            if (s.index == path->nodes[i].index && s.lat_lon) {
              path->nodes[i].lat_lon = s.lat_lon;
              break;
            }
          }
        }
      }
    }
  }
  std::vector<std::string> observed;
  for (const Observation& o : *previous) observed.push_back(observation_text(o));
  for (const Observation& o : fresh) observed.push_back(observation_text(o));
  const double t_k = plan.smoothed.nodes[k].t_s;
  if (!result.kept && request.prepared != nullptr &&
      prepared_still_holds(context, *request.prepared, plan, k, observed, request, options)) {
    out = *request.prepared;  // its times continue the mission clock already
    result.prepared = true;
  } else if (!result.kept) {
    std::optional<internal::DriftBound> bound;
    if (request.drift_bound) {
      const double t_bound = now_ms();
      bound = internal::drift_bound(context, options.modes.intersect(scenario.modes),
                                    options.execution_model);
      result.bound_ms = now_ms() - t_bound;
    }
    if (bound) {
      result.ins_only_nodes = bound->ins_only_nodes;
      result.drift_blocked_nodes = bound->blocked_nodes;
    }
    if (bound && bound->table) {
      result.drift_bound = true;
      const PlanningContext bounded{context.scenario, context.map,  context.availability,
                                    context.safety,   context.cost, &*bound->table,
                                    context.start};
      out = plan_in_context(bounded, options);
    } else {
      out = plan_in_context(context, options);
    }
  }
  if (!result.prepared) {
    shift_times(out.raw, t_k);
    shift_times(out.smoothed, t_k);
  }
  ReplanOrigin origin;
  origin.from_node = k;
  origin.from_t_s = t_k;
  origin.observations = std::move(observed);
  if (start.C.rows() == 6 && start.C.cols() >= 6) origin.C = start.C.leftCols<6>();
  origin.kept = result.kept ? "kept" : "replanned";
  out.replan = std::move(origin);
  result.plan = std::move(out);
  const double t_end = now_ms();
  result.search_ms = t_end - t_maps;
  result.total_ms = t_end - t0;
  result.plan.stats.time_ms = result.total_ms;
  return result;
}

}  // namespace corridor
