#include "corridor/pipeline/replan.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "clock.h"
#include "corridor/core/text.h"
#include "corridor/pipeline/contingency.h"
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

// The replan within `deadline` (replan.h): anytime passes, then the fallback. `t0_ms` is when
// the replan began (the time budget counts from it); `prepared`, when given, is a replan of the
// same plan and modes (its path is tried as the first incumbent).
struct DeadlineAnswer {
  Plan plan;
  DeadlineSummary summary;
  std::vector<ReplanPass> passes;
};

DeadlineAnswer replan_within_deadline(const PlanningContext& context, const PlannerOptions& options,
                                      std::size_t k, const ReplanDeadline& deadline,
                                      const Plan* prepared, double t0_ms) {
  constexpr double kInfinity = std::numeric_limits<double>::infinity();
  const LatticeGeometry& g = context.geometry();
  const NodeId start = g.id(context.start->node);
  DeadlineAnswer answer;
  DeadlineSummary& summary = answer.summary;
  summary.ms = deadline.ms;
  summary.expansions = deadline.expansions;

  // A lower bound on the cost of every plan from K, the exact replan's included: the search's
  // own heuristic at K (admissible after any event).
  double lower = context.cost_to_go != nullptr ? context.cost_to_go->at(start) : 0.0;
  if (const auto goal = g.nearest(context.scenario.goal)) {
    lower =
        std::max(lower, context.cost.heuristic(g.position(context.start->node), g.position(*goal)));
  }
  std::optional<Plan> best;
  double best_cost = kInfinity;    // the raw path's: what the passes must beat
  double best_weight = kInfinity;  // the factor its pass proves (none for the prepared path)

  // The prepared replan's path, when it still flies from this belief under these observations.
  if (prepared != nullptr && prepared->status == PlanStatus::kFound &&
      !prepared->smoothed.empty() &&
      prepared->smoothed.nodes.front().index == context.start->node) {
    PathEvaluation smoothed =
        evaluate_path(context, steps_of(prepared->smoothed), options.execution_model);
    if (smoothed.valid) {
      Plan p = *prepared;
      p.stats = PlanStats{};
      p.smoothed = std::move(smoothed.path);
      p.raw = p.smoothed;
      if (!prepared->raw.empty() && prepared->raw.nodes.front().index == context.start->node) {
        if (PathEvaluation raw =
                evaluate_path(context, steps_of(prepared->raw), options.execution_model);
            raw.valid && raw.path.cost_m3 <= p.raw.cost_m3) {
          p.raw = std::move(raw.path);
        }
      }
      georeference_plan(context.scenario, p);
      best_cost = p.raw.cost_m3;
      best = std::move(p);
      summary.outcome = "prepared";
    }
  }

  std::uint64_t expanded = 0;
  std::optional<PlanReason> stopped;  // the budget that ended the passes
  bool proved = false;                // the exact pass ran to its end
  std::optional<Plan> no_path;        // its answer when nothing at all was found
  bool exact_only = false;            // a weighted pass found nothing: only the exact one is left
  // The event-aware bound cut K off from the goal: the exact pass answers after one expansion,
  // and only its answer is a proof.
  const bool cut_off = !std::isfinite(lower);
  for (const double weight : cut_off ? std::vector<double>{1.0} : deadline.weights) {
    if (weight >= best_weight || (exact_only && weight != 1.0)) continue;
    PlannerOptions pass = options;
    pass.suboptimality = weight;
    pass.cost_bound = best_cost;
    if (deadline.ms > 0.0) {
      const double left_ms = t0_ms + deadline.ms - deadline.reserve_ms - now_ms();
      if (left_ms <= 0.0) {
        stopped = PlanReason::kTimeLimit;
        break;
      }
      pass.time_limit_s = options.time_limit_s > 0.0 ? std::min(options.time_limit_s, left_ms / 1e3)
                                                     : left_ms / 1e3;
    }
    if (deadline.expansions > 0) {
      if (expanded >= deadline.expansions) {
        stopped = PlanReason::kExpansionLimit;
        break;
      }
      const std::uint64_t left = deadline.expansions - expanded;
      pass.max_expansions =
          options.max_expansions > 0 ? std::min(options.max_expansions, left) : left;
    }
    const double t_pass = now_ms();
    const SearchResult search = StrategyPlanner(context).solve(pass);
    expanded += search.stats.expanded;
    ReplanPass report{weight, search.status, search.stats.expanded, 0.0, 0.0};
    if (weight == 1.0 && search.status != PlanStatus::kFound) {
      lower = std::max(lower, search.key_reached);
    }
    if (search.status == PlanStatus::kFound) {
      Plan p = plan_from_search(context, pass, search);
      report.status = p.status;
      if (p.status == PlanStatus::kFound && p.raw.cost_m3 < best_cost) {
        best_cost = p.raw.cost_m3;
        best_weight = weight;
        best = std::move(p);
        summary.outcome = "plan";
      }
      report.cost_m3 = best_cost;
    } else if (search.status == PlanStatus::kNoPath) {
      if (search.reason != PlanReason::kSearchExhausted || weight == 1.0) {
        // The exact pass ran out of states (or the start itself fails): nothing cheaper than the
        // incumbent exists, or no plan at all.
        proved = true;
        if (!best) no_path = plan_from_search(context, pass, search);
      } else {
        exact_only = true;
      }
    } else {
      stopped = search.reason;
    }
    report.ms = now_ms() - t_pass;
    answer.passes.push_back(report);
    if (proved || stopped) break;
  }
  summary.passes = answer.passes.size();
  summary.expanded = expanded;

  std::string passes_text;
  for (const ReplanPass& pass : answer.passes) {
    passes_text += (passes_text.empty() ? "w = " : ", ") + shortest_number(pass.weight);
  }
  const std::string within =
      "within the deadline (" +
      (deadline.ms > 0.0 ? shortest_number(deadline.ms) + " ms" : std::string()) +
      (deadline.ms > 0.0 && deadline.expansions > 0 ? ", " : "") +
      (deadline.expansions > 0 ? std::to_string(deadline.expansions) + " expansions" : "") + "; " +
      std::to_string(answer.passes.size()) + " pass(es)" +
      (passes_text.empty() ? "" : " " + passes_text) + ", " + std::to_string(expanded) +
      " states expanded)";
  if (best) {
    double factor = 1.0;
    if (!proved) {
      double by_cost = kInfinity;
      if (lower > 0.0) by_cost = best_cost / lower;
      factor = std::max(1.0, std::min(best_weight, by_cost));
    }
    summary.factor = std::isfinite(factor) ? std::optional<double>(factor) : std::nullopt;
    answer.plan = std::move(*best);
    answer.plan.stats.suboptimality = factor;
    answer.plan.stats.expanded = expanded;
    return answer;
  }
  if (no_path) {
    summary.outcome = "no_path";
    answer.plan = std::move(*no_path);
    answer.plan.stats.expanded = expanded;
    return answer;
  }
  // No plan to the goal within the budget: the fallback descent from K, if it is safe.
  Plan& p = answer.plan;
  p.scenario = context.scenario.name;
  p.modes = options.modes.name;
  p.execution_model = options.execution_model;
  p.status = PlanStatus::kBudgetExceeded;
  p.reason = stopped.value_or(PlanReason::kTimeLimit);
  p.stats.expanded = expanded;
  const std::string from = "node " + std::to_string(k);
  if (std::optional<FallbackDescent> descent = fallback_descent(context, options.execution_model)) {
    summary.outcome = "descent";
    const NodeIndex& bottom = descent->path.nodes.back().index;
    p.message = "no plan to the goal " + within + "; fallback: the INS-only descent from " + from +
                " to node (" + std::to_string(bottom.i) + "," + std::to_string(bottom.j) + "," +
                std::to_string(bottom.k) + "), " +
                (descent->reaches_approach ? "down to the landing approach"
                                           : fixed_decimals(descent->clear_s, 1) +
                                                 " s clear (then the autopilot's failsafe)");
    p.raw = descent->path;
    p.smoothed = std::move(descent->path);
  } else {
    summary.outcome = "none";
    p.message = "no plan to the goal " + within + ", and no safe fallback: the INS-only descent " +
                "from " + from + " is not clear for 3 s";
  }
  georeference_plan(context.scenario, p);
  return answer;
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
  std::optional<DeadlineSummary> deadline;
  if (!result.kept && request.prepared != nullptr &&
      prepared_still_holds(context, *request.prepared, plan, k, observed, request, options)) {
    out = *request.prepared;  // its times continue the mission clock already
    result.prepared = true;
  } else if (!result.kept) {
    std::optional<internal::DriftBound> bound;
    if (request.drift_bound) {
      const double t_bound = now_ms();
      // With a deadline the bound gives up when the budget's time runs out (the first pass then
      // has none left either: the fallback follows).
      const double stop_at = request.deadline && request.deadline->ms > 0.0
                                 ? t0 + request.deadline->ms - request.deadline->reserve_ms
                                 : std::numeric_limits<double>::infinity();
      bound = internal::drift_bound(context, options.modes.intersect(scenario.modes),
                                    options.execution_model, stop_at);
      result.bound_ms = now_ms() - t_bound;
    }
    if (bound) {
      result.ins_only_nodes = bound->ins_only_nodes;
      result.drift_blocked_nodes = bound->blocked_nodes;
    }
    result.drift_bound = bound && bound->table;
    const PlanningContext bounded{
        context.scenario, context.map,  context.availability,
        context.safety,   context.cost, result.drift_bound ? &*bound->table : context.cost_to_go,
        context.start};
    if (request.deadline) {
      const Plan* prepared = request.prepared != nullptr &&
                                     request.prepared->scenario == plan.scenario &&
                                     request.prepared->modes == plan.modes &&
                                     request.prepared->execution_model == plan.execution_model
                                 ? request.prepared
                                 : nullptr;
      DeadlineAnswer answer =
          replan_within_deadline(bounded, options, k, *request.deadline, prepared, t0);
      out = std::move(answer.plan);
      deadline = std::move(answer.summary);
      result.passes = std::move(answer.passes);
    } else {
      out = plan_in_context(bounded, options);
    }
  }
  if (request.deadline && !deadline) {
    // Kept or prepared: no search ran. The kept rest is what the exact replan would find (events
    // only remove options); a prepared replan proves what its own search proved.
    deadline.emplace();
    deadline->ms = request.deadline->ms;
    deadline->expansions = request.deadline->expansions;
    deadline->outcome =
        out.status == PlanStatus::kFound ? (result.kept ? "plan" : "prepared") : "no_path";
    if (out.status == PlanStatus::kFound) {
      deadline->factor = result.kept ? 1.0 : out.stats.suboptimality;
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
  origin.deadline = std::move(deadline);
  out.replan = std::move(origin);
  result.plan = std::move(out);
  const double t_end = now_ms();
  result.search_ms = t_end - t_maps;
  result.total_ms = t_end - t0;
  result.plan.stats.time_ms = result.total_ms;
  return result;
}

}  // namespace corridor
