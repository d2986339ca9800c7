#include "corridor/simulation/simulator.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <memory>
#include <new>
#include <span>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "corridor/core/mode_descriptor.h"
#include "corridor/guidance/execution_model.h"
#include "corridor/safety/safety.h"
#include "corridor/simulation/random.h"
#include "corridor/simulation/sensor.h"
#include "corridor/simulation/simulated_guidance.h"

// The closed loop of one vehicle, written from docs/model.md's definitions of the sensors, the
// filter and the guidance laws, not from the covariance models (see the header for the step order).

namespace corridor {

// Each registered navigation mode defines its sensor in src/modes/<name>/sensor.cc.
#define CORRIDOR_MODE_DECLARE(id, name)                                         \
  namespace modes::name {                                                       \
  std::unique_ptr<SimulatedSensor> make_sensor(const NavigationParams& params); \
  }
CORRIDOR_NAVIGATION_MODES(CORRIDOR_MODE_DECLARE)
#undef CORRIDOR_MODE_DECLARE

std::unique_ptr<SimulatedSensor> make_sensor(NavigationMode mode, const NavigationParams& params) {
  using Factory = std::unique_ptr<SimulatedSensor> (*)(const NavigationParams&);
#define CORRIDOR_MODE_ENTRY(id, name) &modes::name::make_sensor,
  static constexpr std::array<Factory, kNavigationModeCount> kFactories = {
      CORRIDOR_NAVIGATION_MODES(CORRIDOR_MODE_ENTRY)};
#undef CORRIDOR_MODE_ENTRY
  return kFactories[std::size_t(mode)](params);
}

// Each registered guidance mode defines its simulated loop in
// src/modes/<name>/simulated_guidance.cc.
#define CORRIDOR_MODE_DECLARE(id, name)                                               \
  namespace modes::name {                                                             \
  std::unique_ptr<SimulatedGuidance> make_simulated_guidance(                         \
      const GuidanceParams& guidance, const std::array<double, 3>& optical_flow_std); \
  }
CORRIDOR_GUIDANCE_MODES(CORRIDOR_MODE_DECLARE)
#undef CORRIDOR_MODE_DECLARE

std::unique_ptr<SimulatedGuidance> make_simulated_guidance(
    GuidanceMode mode, const GuidanceParams& guidance,
    const std::array<double, 3>& optical_flow_std) {
#define CORRIDOR_MODE_CASE(id, name) \
  case GuidanceMode::id:             \
    return modes::name::make_simulated_guidance(guidance, optical_flow_std);
  switch (mode) { CORRIDOR_GUIDANCE_MODES(CORRIDOR_MODE_CASE) }
#undef CORRIDOR_MODE_CASE
  return nullptr;  // not a registered mode: unreachable
}

namespace {

// What is constant over one leg.
struct LegSetup {
  Vec3 from = Vec3::Zero();
  Vec3 delta = Vec3::Zero();               // to - from
  Vec3 reference_velocity = Vec3::Zero();  // V* = V0 u
  int substeps = 1;
  double h = 0.1;
  double start_time_s = 0.0;
  NavigationMode navigation = NavigationMode::kIns;
  std::unique_ptr<GuidanceLaw> guidance;  // the leg's guidance mode's law (simulated_guidance.h)
  std::span<const Vec3> landmarks;
};

// The legs of `flight` as the closed loop flies them, each with the law its guidance mode's
// simulated guidance prepared; the first leg that cannot be flown is an error naming it.
Result<std::vector<LegSetup>> leg_setups(const PlanningContext& context, const Flight& flight) {
  std::array<std::unique_ptr<SimulatedGuidance>, kGuidanceModeCount> guidance;
  for (int g = 0; g < kGuidanceModeCount; ++g) {
    guidance[std::size_t(g)] = make_simulated_guidance(
        GuidanceMode(g), context.scenario.guidance, context.scenario.navigation.optical_flow_std);
  }
  std::vector<LegSetup> legs;
  legs.reserve(flight.legs.size());
  double t = 0.0;
  for (std::size_t l = 0; l < flight.legs.size(); ++l) {
    const FlightLeg& leg = flight.legs[l];
    const std::string name = "leg " + std::to_string(l);
    LegSetup setup;
    setup.from = leg.from;
    setup.delta = leg.to - leg.from;
    const double length = setup.delta.norm();
    if (!(length > 0.0)) return make_error(ErrorCode::kInvalidInput, name + " has zero length");
    setup.reference_velocity = (flight.speed / length) * setup.delta;
    const double duration = length / flight.speed;
    setup.substeps = substep_count(duration, context.scenario.navigation.substep_s);
    setup.h = duration / double(setup.substeps);
    setup.start_time_s = t;
    t += duration;
    setup.navigation = leg.navigation;
    setup.landmarks = leg.landmarks;

    const GuidanceModeDescriptor& mode = descriptor(leg.guidance);
    GuidanceLeg spec;
    spec.from = leg.from;
    spec.to = leg.to;
    spec.reference_velocity = setup.reference_velocity;
    if (mode.needs_edge_reference) {
      if (!leg.reference || leg.reference->mode() != leg.guidance) {
        return make_error(ErrorCode::kInvalidInput, name + " flies " + std::string(mode.label) +
                                                        " but has " +
                                                        std::string(mode.unavailable_text));
      }
      spec.reference = &*leg.reference;
    }
    Result<std::unique_ptr<GuidanceLaw>> law = guidance[std::size_t(leg.guidance)]->prepare(spec);
    if (!law) return make_error(law.error().code, name + ": " + law.error().message);
    setup.guidance = std::move(*law);
    legs.push_back(std::move(setup));
  }
  return legs;
}

// A square root F of a covariance (F F^T = P) that also works when P is only semi-definite.
Mat6 covariance_factor(const Mat6& P) {
  const Eigen::SelfAdjointEigenSolver<Mat6> eigen(0.5 * (P + P.transpose()));
  const Vec6 roots = eigen.eigenvalues().cwiseMax(0.0).cwiseSqrt();
  return eigen.eigenvectors() * roots.asDiagonal();
}

class ClosedLoop {
 public:
  // `legs`: leg_setups(context, flight).
  ClosedLoop(const PlanningContext& context, const Flight& flight, const SimulationOptions& options,
             std::vector<LegSetup> legs)
      : context_(context),
        flight_(flight),
        options_(options),
        process_std_(context.scenario.guidance.process_std),
        accel_std_(context.scenario.navigation.accel_std),
        safety_shape_(safety_shape(context.scenario.vehicle.safety_distance)),
        initial_factor_(covariance_factor(flight.initial_covariance)),
        legs_(std::move(legs)) {
    for (int m = 0; m < kNavigationModeCount; ++m) {
      sensors_[std::size_t(m)] = make_sensor(NavigationMode(m), context.scenario.navigation);
    }
  }

  void fly(std::size_t run, NodeError* errors, RunOutcome& outcome,
           std::vector<Vec3>* trajectory) const {
    RunRandom random(options_.seed, run);
    const Vec3 start = flight_.nodes.front().position;
    const Vec3 start_velocity = legs_.empty() ? Vec3::Zero() : legs_.front().reference_velocity;

    // The vehicle starts on its own estimate; the truth is off by -x~_0.
    Vec6 estimate;
    estimate << start, start_velocity;
    Vec6 truth = estimate - initial_factor_ * random.normal6();
    Mat6 P = flight_.initial_covariance;
    errors[0] = node_error(truth, estimate, start, start_velocity);
    if (trajectory != nullptr) trajectory->push_back(truth.head<3>());
    if (!context_.safety.posable(truth.head<3>(), safety_shape_)) {
      outcome = {true, 0, 0.0, 0};
    }

    std::size_t sample = 0;
    for (std::size_t l = 0; l < legs_.size(); ++l) {
      const LegSetup& leg = legs_[l];
      if (l > 0 && options_.corner_feedforward) {
        // The nominal path's own velocity change at the node, flown and sensed by the INS.
        const Vec3 turn = leg.reference_velocity - legs_[l - 1].reference_velocity;
        truth.tail<3>() += turn;
        estimate.tail<3>() += turn;
      }
      const double h = leg.h;
      const double sqrt_h = std::sqrt(h);
      for (int i = 1; i <= leg.substeps; ++i) {
        GuidanceSubStep at;
        at.truth = truth;
        at.estimate = estimate;
        at.reference_position = leg.from + (double(i - 1) / double(leg.substeps)) * leg.delta;
        Vec3 acceleration = leg.guidance->command(at, random);
        if (process_std_ > 0.0) acceleration += (process_std_ / sqrt_h) * random.normal3();

        ++sample;
        const Vec3 previous = truth.head<3>();
        truth.head<3>() += h * truth.tail<3>();
        if (options_.exact_truth) truth.head<3>() += (0.5 * h * h) * acceleration;
        truth.tail<3>() += h * acceleration;

        const Vec3 accelerometer = acceleration + (accel_std_ / sqrt_h) * random.normal3();
        estimate.head<3>() += h * estimate.tail<3>();
        estimate.tail<3>() += h * accelerometer;
        predict_covariance(h, P);
        update(leg, i, truth, estimate, P, random);

        if (!outcome.collided && (!context_.safety.posable(truth.head<3>(), safety_shape_) ||
                                  !context_.safety.sweep_clear(previous, safety_shape_,
                                                               truth.head<3>(), safety_shape_))) {
          outcome = {true, l, leg.start_time_s + double(i) * h, sample};
        }
        if (trajectory != nullptr) trajectory->push_back(truth.head<3>());
      }
      errors[l + 1] = node_error(truth, estimate, leg.from + leg.delta, leg.reference_velocity);
    }
  }

 private:
  static NodeError node_error(const Vec6& truth, const Vec6& estimate, const Vec3& reference,
                              const Vec3& reference_velocity) {
    NodeError error;
    error.e << truth.head<3>() - reference, truth.tail<3>() - reference_velocity;
    error.xtilde = estimate - truth;
    return error;
  }

  void predict_covariance(double h, Mat6& P) const {
    const Mat3 xv = P.block<3, 3>(0, 3);
    const Mat3 vv = P.block<3, 3>(3, 3);
    P.block<3, 3>(0, 0) += h * (xv + xv.transpose()) + (h * h) * vv;
    P.block<3, 3>(0, 3) = xv + h * vv;
    P.block<3, 3>(3, 0) = P.block<3, 3>(0, 3).transpose();
    P.block<3, 3>(3, 3).diagonal().array() += accel_std_ * accel_std_ * h;
  }

  // One scalar EKF update in Joseph form. `innovation` is z - h(x0) - H (x-hat - x0), x0 the
  // prior of the sub-step, so that processing the rows in turn equals a batch update.
  static void scalar_update(const RowVec6& H, double innovation, double variance, Vec6& estimate,
                            Mat6& P) {
    const Vec6 pht = P * H.transpose();
    const double s = H.dot(pht.transpose()) + variance;
    const Vec6 gain = pht / s;
    estimate += gain * innovation;
    const Mat6 a = Mat6::Identity() - gain * H;
    Mat6 next = a * P * a.transpose() + variance * (gain * gain.transpose());
    P = 0.5 * (next + next.transpose());
  }

  void update(const LegSetup& leg, int substep, const Vec6& truth, Vec6& estimate, Mat6& P,
              RunRandom& random) const {
    // The linearization point of the sub-step's measurements.
    Vec6 prior = estimate;
    if (options_.filter_linearization == FilterLinearization::kNominal) {
      prior << leg.from + (double(substep) / double(leg.substeps)) * leg.delta,
          leg.reference_velocity;
    }
    // The vehicle's EKF as the mode's sensor sees it (sensor.h).
    class Filter final : public SensorFilter {
     public:
      Filter(Vec6& estimate_ref, Mat6& covariance_ref)
          : estimate_(estimate_ref), P_(covariance_ref) {}
      const Vec6& estimate() const override { return estimate_; }
      void update(const RowVec6& H, double innovation, double variance) override {
        scalar_update(H, innovation, variance, estimate_, P_);
      }

     private:
      Vec6& estimate_;
      Mat6& P_;
    } filter(estimate, P);
    SensorContext sensed;
    sensed.substep = substep;
    sensed.h = leg.h;
    sensed.truth = truth;
    sensed.prior = prior;
    sensed.reference_velocity = leg.reference_velocity;
    sensed.landmarks = leg.landmarks;
    sensed.map = &context_.map;
    sensors_[std::size_t(leg.navigation)]->measure(sensed, random, filter);
  }

  const PlanningContext& context_;
  const Flight& flight_;
  const SimulationOptions& options_;
  double process_std_;
  double accel_std_;
  // The simulated sensor of every registered mode, by mode id (resolved once).
  std::array<std::unique_ptr<SimulatedSensor>, kNavigationModeCount> sensors_;
  Mat3 safety_shape_;
  Mat6 initial_factor_;
  std::vector<LegSetup> legs_;
};

}  // namespace

std::string_view to_string(FilterLinearization linearization) {
  return linearization == FilterLinearization::kNominal ? "nominal" : "estimate";
}

std::string_view to_string(SimulationStop stop) {
  switch (stop) {
    case SimulationStop::kNone:
      return "none";
    case SimulationStop::kTimeLimit:
      return "time limit";
    case SimulationStop::kMemoryLimit:
      return "memory limit";
    case SimulationStop::kCancelled:
      return "interrupted";
    case SimulationStop::kOutOfMemory:
      return "out of memory";
  }
  return "none";
}

void MonteCarloResult::keep_first(std::size_t kept) {
  kept = std::min(kept, runs);
  runs = kept;
  errors.resize(kept * node_count);
  outcomes.resize(kept);
  if (trajectories.size() > kept) trajectories.resize(kept);
}

SimulationRecordBytes simulation_record_bytes(const Flight& flight,
                                              std::size_t sample_trajectories) {
  SimulationRecordBytes bytes;
  bytes.per_run = std::uint64_t(flight.nodes.size()) * sizeof(NodeError) + sizeof(RunOutcome);
  // A sampled trajectory holds the start and every sub-step: as many points as the corridor.
  bytes.fixed = std::uint64_t(sample_trajectories) *
                (std::uint64_t(flight.corridor.size()) * sizeof(Vec3) + sizeof(std::vector<Vec3>));
  return bytes;
}

std::size_t MonteCarloResult::collisions() const {
  return std::size_t(std::count_if(outcomes.begin(), outcomes.end(),
                                   [](const RunOutcome& o) { return o.collided; }));
}

Status SimulationOptions::validate() const {
  if (runs == 0) return make_error(ErrorCode::kInvalidInput, "no runs to simulate");
  if (!(time_limit_s >= 0.0) || !std::isfinite(time_limit_s)) {
    return make_error(ErrorCode::kInvalidInput,
                      "time_limit_s must be a finite number of seconds >= 0 (0: no limit)");
  }
  return Ok{};
}

Result<MonteCarloResult> simulate_flight(const PlanningContext& context, const Flight& flight,
                                         const SimulationOptions& options) {
  if (Status valid = options.validate(); !valid) return valid.error();
  if (flight.nodes.size() != flight.legs.size() + 1) {
    return make_error(ErrorCode::kInvalidInput, "the flight has no predictions for its nodes");
  }
  if (context.scenario.navigation.bias_state) {
    return make_error(ErrorCode::kInvalidInput,
                      "the simulation flies the 6-state filter only (filter.bias_state: false)");
  }
  if (!(flight.speed > 0.0)) return make_error(ErrorCode::kInvalidInput, "speed must be > 0");
  Result<std::vector<LegSetup>> legs = leg_setups(context, flight);
  if (!legs) return legs.error();

  MonteCarloResult result;
  result.requested_runs = options.runs;
  std::size_t runs = options.runs;
  if (options.memory_limit_bytes > 0) {
    const SimulationRecordBytes bytes =
        simulation_record_bytes(flight, std::min(options.sample_trajectories, options.runs));
    const std::uint64_t fit = options.memory_limit_bytes > bytes.fixed
                                  ? (options.memory_limit_bytes - bytes.fixed) / bytes.per_run
                                  : 0;
    if (fit < runs) {
      if (!options.keep_partial) {
        return make_error(ErrorCode::kBudgetExceeded,
                          "memory limit: the records of " + std::to_string(runs) +
                              " runs need more than " + std::to_string(options.memory_limit_bytes) +
                              " bytes");
      }
      runs = std::size_t(fit);
      result.stop = SimulationStop::kMemoryLimit;
    }
  }
  result.runs = runs;
  result.seed = options.seed;
  result.node_count = flight.nodes.size();
  result.trajectories.resize(std::min(options.sample_trajectories, runs));

  const ClosedLoop loop(context, flight, options, std::move(*legs));
  const auto started = std::chrono::steady_clock::now();
  std::atomic<std::size_t> next_run{0};
  std::atomic<std::size_t> runs_flown{0};
  ProgressReporter progress(options.progress);
  std::atomic<int> stop{int(SimulationStop::kNone)};
  const auto stop_with = [&](SimulationStop why) {
    int none = int(SimulationStop::kNone);
    stop.compare_exchange_strong(none, int(why));
  };
  // The records grow with the runs flown, in batches that double, not with the runs asked:
  // `--runs 3000000 --time-limit 1` allocated (and zeroed) 2.6 GB before the first run (issue
  // 12). Each batch is sized by one thread before the workers start on it.
  std::size_t batch_end = 0;
  std::atomic<std::size_t> first_unfinished_run{runs};
  // A run is taken from the counter only after the checks, and once taken it is flown: the runs
  // flown are always 0 .. next_run - 1.
  const auto worker = [&] {
    for (;;) {
      if (stop.load() != int(SimulationStop::kNone)) return;
      if (options.cancel != nullptr && options.cancel->load()) {
        stop_with(SimulationStop::kCancelled);
        return;
      }
      if (options.time_limit_s > 0.0 &&
          std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count() >
              options.time_limit_s) {
        stop_with(SimulationStop::kTimeLimit);
        return;
      }
      std::size_t run = next_run.load();
      do {
        if (run >= batch_end) return;
      } while (!next_run.compare_exchange_weak(run, run + 1));
      std::vector<Vec3>* trajectory =
          run < result.trajectories.size() ? &result.trajectories[run] : nullptr;
      try {
        loop.fly(run, &result.errors[run * result.node_count], result.outcomes[run], trajectory);
      } catch (const std::bad_alloc&) {
        // An exception leaving a std::thread would terminate the program and lose every run
        // flown: this run is unfinished, so the runs kept end before it.
        std::size_t first = first_unfinished_run.load();
        while (run < first && !first_unfinished_run.compare_exchange_weak(first, run)) {
        }
        stop_with(SimulationStop::kOutOfMemory);
        return;
      }
      if (progress.active()) progress.report({flight.name, ++runs_flown, runs});
    }
  };
  const int threads = std::max(1, options.threads);
  constexpr std::size_t kFirstBatch = 256;
  while (batch_end < runs && stop.load() == int(SimulationStop::kNone)) {
    const std::size_t next_batch_end = std::min(runs, batch_end == 0 ? kFirstBatch : 2 * batch_end);
    try {
      result.errors.resize(next_batch_end * result.node_count);
      result.outcomes.resize(next_batch_end);
    } catch (const std::bad_alloc&) {
      stop_with(SimulationStop::kOutOfMemory);  // the records of the runs flown are intact
      break;
    }
    batch_end = next_batch_end;
    if (threads == 1) {
      worker();
    } else {
      std::vector<std::thread> pool;
      pool.reserve(std::size_t(threads));
      for (int t = 0; t < threads; ++t) pool.emplace_back(worker);
      for (std::thread& thread : pool) thread.join();
    }
  }
  if (const auto why = SimulationStop(stop.load()); why != SimulationStop::kNone) {
    if (!options.keep_partial) {
      return make_error(ErrorCode::kBudgetExceeded,
                        why == SimulationStop::kCancelled ? std::string("simulation interrupted")
                        : why == SimulationStop::kOutOfMemory
                            ? std::string("simulation stopped: out of memory")
                            : "simulation stopped: " + std::string(to_string(why)) + " reached");
    }
    result.stop = why;
    result.keep_first(std::min({next_run.load(), first_unfinished_run.load(), runs}));
  }
  return result;
}

}  // namespace corridor
