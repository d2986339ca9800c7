// Monte Carlo flight of the closed loop along a Flight: true motion, simulated sensors, the
// navigation filter filtering them and the guidance law acting on its estimate or on the wall
// readings, at the sub-steps of docs/model.md section 3. An implementation of the vehicle, not of
// the covariance models: nothing here reads P or E of a model.
//
// One run, per leg A -> B (n = ceil(T / h_max) sub-steps of h = T / n, reference
// X*_i = A + (i/n)(B - A), V* = V0 u), per sub-step i = 1..n, in the order of docs/model.md
// section 5:
//  1. guidance command from the readings at the start of the sub-step, by the leg's guidance
//     mode's simulated loop (simulated_guidance.h, src/modes/<name>/simulated_guidance.cc),
//     prepared once per leg with the leg's reference; the registered laws:
//     waypoint:       a = -kp (X-hat - X*_{i-1}) - kd (V-hat - V*);
//     wall following: in the wall frame W (x along the wall, y toward it, z up), from a range
//       reading d_m = d + N(0, range_std^2) of the true distance d = (X - c) . n to the wall's
//       plane (the infinite plane of the followed face; d read as 1 m when the vehicle is closer)
//       and optical-flow readings f = L V / d + N(0, R_OF_W) of a camera looking at the wall,
//       V_m = d_m f, Y_m = -d_m: a_W = -diag(0, kp, 0) (Y_m - Y*) - kd (V_m - V*_W), Y* the
//       reference's -d; a = L^T a_W.
//  2. true motion, a double integrator: X <- X + h V, V <- V + h (a + w_g), w_g ~ N(0, Qg / h)
//     the guidance disturbance (explicit Euler, the models' own discretization; see
//     SimulationOptions::exact_truth for the exact zero-order-hold integration);
//  3. INS: the accelerometer reads a + w_g + w_a, w_a ~ N(0, Qa / h) (so that the velocity error
//     gains N(0, Qa h) per sub-step), X-hat <- X-hat + h V-hat, V-hat <- V-hat + h a_read, and the
//     filter predicts P <- Phi P Phi^T + G Qa G^T h;
//  4. sensors at the new true state and the filter update with the leg's navigation mode: GPS
//     (position and velocity, when i is a multiple of the GPS period), optical flow V / h_g of
//     the downward camera (every sub-step), landmark image coordinates (every sub-step, each
//     landmark visible from B). The filter linearizes on the reference (default) or at its own
//     prior estimate of the sub-step (SimulationOptions::filter_linearization), processing the
//     scalar measurements in turn with Joseph-form updates and innovations z - h(x0) - H (x-hat
//     - x0), x0 the linearization point, so that the result is the batch update's.
// At a node the reference velocity turns; with corner_feedforward the guidance adds the nominal
// path's own velocity change as a feedforward, which the vehicle flies and the accelerometer reads
// (see SimulationOptions). The start: the vehicle's estimate is the start node and V0 u of the
// first leg; the true state is the estimate minus x~_0 ~ N(0, P_start), so e_0 = -x~_0.
//
// Collisions: the safety ellipsoid S centred on the true position, checked at the start and swept
// along the straight true motion of every sub-step (the exact swept test of docs/model.md section 6
// with constant shape S). A collision is counted and the run goes on (its errors still count).
//
// Determinism: run r draws only from RunRandom(seed, r) and writes only its own records; the
// threads take runs from a shared counter. Results are identical for any thread count.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

#include "corridor/core/progress.h"
#include "corridor/core/result.h"
#include "corridor/core/types.h"
#include "corridor/search/planning_context.h"
#include "corridor/simulation/flight.h"

namespace corridor {

// Where the vehicle's filter linearizes its measurements (GPS is linear: no difference).
enum class FilterLinearization {
  // On the plan's reference (nominal position and V0 u at the sub-step): the linearized Kalman
  // filter of docs/model.md section 4, whose gains are the planner's, applied to the real,
  // nonlinear readings. The default: it flies the filter the plan's P describes.
  kNominal,
  // At the filter's own prior estimate of the sub-step: an extended Kalman filter. With the
  // benchmark's accelerometer noise its optical-flow scale (height and speed) drifts: the
  // Jacobian -V-hat/h-hat^2, taken at a prior that carries the sub-step's accelerometer noise,
  // correlates with the innovation (see docs/simulation.md).
  kEstimate,
};
std::string_view to_string(FilterLinearization linearization);  // "nominal", "estimate"

// Why a Monte Carlo flew fewer runs than asked for.
enum class SimulationStop {
  kNone,         // every run flew
  kTimeLimit,    // SimulationOptions::time_limit_s ran out
  kMemoryLimit,  // the run records of every run would not fit memory_limit_bytes
  kCancelled,    // *cancel became true (Ctrl-C)
  kOutOfMemory,  // an allocation failed before any limit: the runs completed before it are kept
};
std::string_view to_string(SimulationStop stop);  // "none", "time limit", "memory limit", ...

struct SimulationOptions {
  std::size_t runs = 1000;
  std::uint64_t seed = 1;
  int threads = 1;                       // < 1 counts as 1
  std::size_t sample_trajectories = 30;  // keep the true path of the first this many runs
  // At each node, command the nominal path's own velocity change V0 (u_next - u_prev) as an
  // impulse (the models' error coordinates are continuous across a node, as if the vehicle flew
  // the polyline's corners). Off: the guidance sees the reference velocity jump and the turn
  // becomes a deterministic transient of e that no model contains.
  bool corner_feedforward = true;
  // Integrate the truth exactly under the zero-order-held acceleration (X += h V + h^2/2 a)
  // instead of with the models' explicit Euler step; the INS keeps its Euler mechanization.
  bool exact_truth = false;
  FilterLinearization filter_linearization = FilterLinearization::kNominal;
  const std::atomic<bool>* cancel = nullptr;  // polled between runs
  // Runs flown of the runs to fly (stage: the flight's name), at most every 0.1 s and at the
  // last run; changes nothing.
  ProgressCallback progress;
  // Limits. The time (wall clock from the call, 0: none) is checked before each run starts. The
  // memory is the run records the result keeps (simulation_record_bytes; 0: none): the runs are
  // capped at what fits before any is flown.
  double time_limit_s = 0.0;
  std::uint64_t memory_limit_bytes = 0;
  // What a stop (cancel or a limit) gives: false, an error (kBudgetExceeded); true, the runs
  // completed, with MonteCarloResult::stop set. Those are always runs 0 .. k-1 with their own
  // draws: runs are started in order and a run once started is finished, so a partial result is
  // a prefix of the full one, whatever the thread count.
  bool keep_partial = false;

  // Refuses options no simulation runs with: no runs, a negative or non-finite time limit.
  Status validate() const;
};

// The errors of one run at one node: e = [X - X*; V - V*] (reference of the leg into the node;
// at the start, of the first leg) and x~ = [X-hat - X; V-hat - V].
struct NodeError {
  Vec6 e = Vec6::Zero();
  Vec6 xtilde = Vec6::Zero();
};

struct RunOutcome {
  bool collided = false;
  std::size_t collision_leg = 0;  // the leg (into node collision_leg + 1) of the first contact;
                                  // 0 with collision_time_s 0 for a contact at the start
  double collision_time_s = 0.0;  // nominal time of the first contact
  // The first contact's sample: 0 the start, then one per sub-step (its index in a trajectory).
  std::size_t collision_sample = 0;
};

struct MonteCarloResult {
  std::size_t runs = 0;            // runs flown
  std::size_t requested_runs = 0;  // SimulationOptions::runs
  SimulationStop stop = SimulationStop::kNone;
  std::uint64_t seed = 0;
  std::size_t node_count = 0;
  std::vector<NodeError> errors;                // run-major: errors[run * node_count + node]
  std::vector<RunOutcome> outcomes;             // per run
  std::vector<std::vector<Vec3>> trajectories;  // true position at the start and every sub-step
                                                // of the first sample_trajectories runs

  const NodeError& error(std::size_t run, std::size_t node) const {
    return errors[run * node_count + node];
  }
  std::size_t collisions() const;
  // Keeps runs 0 .. runs - 1 only (runs <= this->runs).
  void keep_first(std::size_t runs);
};

// Bytes a MonteCarloResult of `flight` keeps: `per_run` for each run (its node errors and
// outcome) and `fixed` for the sampled trajectories (the start and every sub-step).
struct SimulationRecordBytes {
  std::uint64_t per_run = 0;
  std::uint64_t fixed = 0;
};
SimulationRecordBytes simulation_record_bytes(const Flight& flight,
                                              std::size_t sample_trajectories);

// Flies `options.runs` runs of `flight` in `context`'s world (terrain for the optical flow, the
// safety test for collisions, the scenario's noises, gains and vehicle). Errors: no runs, an
// empty flight, the bias state, a leg of a guidance mode that needs a reference without one (a
// wall-following leg without a wall) or whose law refuses its reference, a stop (cancel or a
// limit, kBudgetExceeded) unless options.keep_partial.
Result<MonteCarloResult> simulate_flight(const PlanningContext& context, const Flight& flight,
                                         const SimulationOptions& options);

}  // namespace corridor
