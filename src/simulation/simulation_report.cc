// A plan's Monte Carlo check (issue 5), run end to end: the plan's flight and the
// uncertainty-blind baseline's, flown by the simulator and summarized (simulation_statistics.cc);
// the JSON and Markdown of the result are simulation_serialization.cc's.
#include "corridor/simulation/simulation_report.h"

#include <chrono>
#include <utility>

#include "corridor/core/text.h"
#include "corridor/pipeline/replan.h"
#include "corridor/simulation/event_flight.h"
#include "corridor/simulation/shortest_safe_path.h"

namespace corridor {

Status SimulatePlanOptions::validate() const {
  if (Status valid = simulation.validate(); !valid && simulation.runs != 0) return valid;
  if (simulation.runs < 2) {
    return make_error(ErrorCode::kInvalidInput, "at least 2 runs are needed for a covariance");
  }
  if (!(confidence > 0.0 && confidence < 1.0)) {
    return make_error(ErrorCode::kInvalidInput, "confidence must lie in (0, 1)");
  }
  return Ok{};
}

Result<SimulationReport> simulate_plan(const PlanningSession& session, const Plan& plan,
                                       const SimulatePlanOptions& options) {
  if (plan.status != PlanStatus::kFound) {
    return make_error(ErrorCode::kInvalidInput, "the plan's status is " +
                                                    std::string(to_string(plan.status)) +
                                                    ": there is no path to fly");
  }
  if (!plan.scenario.empty() && plan.scenario != session.scenario().name) {
    return make_error(ErrorCode::kInvalidInput, "the plan was made for scenario '" + plan.scenario +
                                                    "', not '" + session.scenario().name + "'");
  }
  if (Status valid = options.validate(); !valid) return valid.error();
  const ExecutionModelKind plan_model = plan.execution_model;
  const auto started = std::chrono::steady_clock::now();
  const PlanPath& path = plan.smoothed.empty() ? plan.raw : plan.smoothed;
  // A plan made in flight starts from its own belief, in the world its observations describe.
  const std::optional<StartState> start = start_state_of(plan);
  Result<Flight> flight =
      flight_from_plan(session, path, plan_model, "plan", start ? &*start : nullptr);
  if (!flight) return flight.error();
  if (plan.replan) {
    Result<std::vector<Observation>> seen = ReplanSession::observations_of(plan);
    if (!seen) return seen.error();
    if (Status applied = apply_to_flight(session, *seen, *flight, start ? &*start : nullptr);
        !applied) {
      return applied.error();
    }
  }

  SimulationReport report;
  std::optional<Flight> baseline;
  if (options.baseline) {
    Result<ShortestPath> shortest = shortest_safe_path(session.context());
    if (!shortest) {
      report.baseline_problem = shortest.error().message;
    } else {
      const std::vector<PathStep> steps = baseline_steps(session.context(), shortest->nodes);
      Result<Flight> made = flight_from_steps(session, steps, "baseline");
      if (!made) return made.error();
      baseline = std::move(*made);
    }
  }

  SimulationOptions simulation = options.simulation;
  const std::size_t requested = simulation.runs;
  SimulationStop stop = SimulationStop::kNone;
  const auto stop_message = [&](std::size_t flown) {
    std::string why;
    switch (stop) {
      case SimulationStop::kTimeLimit:
        why = "time limit of " + fixed_decimals(options.simulation.time_limit_s, 3) + " s reached";
        break;
      case SimulationStop::kMemoryLimit:
        why =
            "memory limit of " +
            fixed_decimals(
                double(options.simulation.memory_limit_bytes) / double(std::uint64_t{1} << 20), 1) +
            " MiB for the run records reached";
        break;
      case SimulationStop::kCancelled:
        why = "interrupted";
        break;
      case SimulationStop::kOutOfMemory:
        why = "out of memory";
        break;
      case SimulationStop::kNone:
        break;
    }
    return why + " after " + std::to_string(flown) + " of " + std::to_string(requested) + " runs";
  };
  // Both flights' records share the memory budget: cap the runs once, for both.
  if (simulation.memory_limit_bytes > 0) {
    const std::size_t sampled = std::min(simulation.sample_trajectories, simulation.runs);
    SimulationRecordBytes bytes = simulation_record_bytes(*flight, sampled);
    if (baseline) {
      const SimulationRecordBytes more = simulation_record_bytes(*baseline, sampled);
      bytes.per_run += more.per_run;
      bytes.fixed += more.fixed;
    }
    const std::uint64_t limit = simulation.memory_limit_bytes;
    const std::uint64_t fit = limit > bytes.fixed ? (limit - bytes.fixed) / bytes.per_run : 0;
    if (fit < simulation.runs) {
      simulation.runs = std::size_t(fit);
      stop = SimulationStop::kMemoryLimit;
    }
    simulation.memory_limit_bytes = 0;
  }
  const auto refuse_partial = [&](std::size_t flown) -> Error {
    return make_error(ErrorCode::kBudgetExceeded,
                      stop_message(flown) + (options.simulation.keep_partial
                                                 ? ": at least 2 runs are needed for a covariance"
                                                 : ""));
  };
  if (stop != SimulationStop::kNone && (!simulation.keep_partial || simulation.runs < 2)) {
    return refuse_partial(simulation.runs);
  }

  Result<MonteCarloResult> mc = simulate_flight(session.context(), *flight, simulation);
  if (!mc) return mc.error();
  if (mc->stop != SimulationStop::kNone && mc->stop != SimulationStop::kMemoryLimit) {
    stop = mc->stop;
    if (mc->runs < 2) return refuse_partial(mc->runs);
  }

  std::optional<MonteCarloResult> flown;
  if (baseline && stop != SimulationStop::kNone && stop != SimulationStop::kMemoryLimit) {
    report.baseline_problem =
        "not flown: the plan's flight stopped (" + stop_message(mc->runs) + ")";
  } else if (baseline) {
    SimulationOptions second = simulation;
    if (second.time_limit_s > 0.0) {
      const double spent =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
      second.time_limit_s = std::max(second.time_limit_s - spent, 1e-9);
    }
    Result<MonteCarloResult> result = simulate_flight(session.context(), *baseline, second);
    if (!result) return result.error();
    if (result->stop != SimulationStop::kNone) {
      stop = result->stop;
      if (result->runs >= 2) {
        mc->keep_first(result->runs);  // both flights over the same first runs
        flown = std::move(*result);
      } else {
        report.baseline_problem = "not flown: " + stop_message(result->runs);
      }
    } else {
      flown = std::move(*result);
    }
  }

  report.scenario = session.scenario().name;
  report.plan_modes = plan.modes;
  report.plan_execution_model = std::string(to_string(plan_model));
  report.runs = mc->runs;
  report.seed = options.simulation.seed;
  report.json_trajectories = options.json_trajectories;
  report.requested_runs = requested;
  report.stop = stop;
  if (stop != SimulationStop::kNone) report.stop_message = stop_message(mc->runs);
  report.corner_feedforward = options.simulation.corner_feedforward;
  report.exact_truth = options.simulation.exact_truth;
  report.filter_linearization = options.simulation.filter_linearization;
  report.expectations = consistency_expectations(report.runs, options.confidence);
  report.plan = summarize_flight(*flight, *mc, options.confidence);
  if (flown) report.baseline = summarize_flight(*baseline, *flown, options.confidence);
  return report;
}

}  // namespace corridor
