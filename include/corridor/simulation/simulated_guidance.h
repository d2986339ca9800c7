// The simulated guidance loop of a guidance mode: what the Monte Carlo vehicle commands on a
// sub-step from what it senses (simulator.h step 1; docs/model.md section 5, docs/extending.md
// "A new guidance mode"). It is to a guidance mode what SimulatedSensor (sensor.h) is to a
// navigation mode: the simulator steps whatever guidance mode a leg names through it and names
// none of them.
//
// Each registered guidance mode provides one in src/modes/<name>/simulated_guidance.cc:
//   std::unique_ptr<SimulatedGuidance> modes::<name>::make_simulated_guidance(
//       const GuidanceParams& guidance, const std::array<double, 3>& optical_flow_std);
// (the closed loop's factory's arguments, guidance/guidance_model.h). `prepare` is called once
// per leg of a flight, before any run, with what is constant over the leg (the leg's reference
// among it, a wall under wall following); the law it returns is asked for one commanded
// acceleration per sub-step of every run. The law must be written from the guidance law and its
// sensors (the readings the vehicle really gets, with their noise), not from the closed-loop
// matrices of its GuidanceModel: the Monte Carlo check compares the two.
//
// Frames and units: the map frame (x east, y north, z up), m, m/s, m/s^2; the state is [X; V].
// A mode's reference is in the layout of the mode's own header (core/wall.h).
//
// Thread safety: SimulatedGuidance and the laws it prepares are immutable; `command` runs
// concurrently for different runs, each with its own RunRandom. Determinism: a run's draws depend
// only on its RunRandom, so a law must draw the same number of normals on every sub-step whatever
// the state is, in a fixed order (draw into named values, then combine).
#pragma once

#include <array>
#include <memory>

#include "corridor/core/guidance_reference.h"
#include "corridor/core/modes.h"
#include "corridor/core/result.h"
#include "corridor/core/types.h"
#include "corridor/guidance/execution_model.h"
#include "corridor/simulation/random.h"

namespace corridor {

// What is constant over one leg A -> B.
struct GuidanceLeg {
  Vec3 from = Vec3::Zero();                // A, m
  Vec3 to = Vec3::Zero();                  // B, m
  Vec3 reference_velocity = Vec3::Zero();  // V* = V0 u, m/s
  // The leg's reference (GuidanceModeDescriptor::needs_edge_reference), made by this mode (its
  // availability hook or a plan file's fields); null for a mode without one. Valid during
  // `prepare` only: a law keeps what it needs of it.
  const GuidanceReference* reference = nullptr;
};

// What the vehicle knows and is at the start of a sub-step i (1..n) of a leg.
struct GuidanceSubStep {
  Vec6 truth = Vec6::Zero();     // true [X; V]: what the mode's own sensors (a wall's range) read
  Vec6 estimate = Vec6::Zero();  // the navigation filter's [X-hat; V-hat]
  Vec3 reference_position = Vec3::Zero();  // X*_{i-1} = A + ((i - 1) / n) (B - A), m
};

// One leg's law: the commanded acceleration (m/s^2, map frame) of a sub-step, before the
// guidance disturbance (which the simulator adds for every mode).
class GuidanceLaw {
 public:
  virtual ~GuidanceLaw() = default;
  virtual Vec3 command(const GuidanceSubStep& step, RunRandom& random) const = 0;
};

class SimulatedGuidance {
 public:
  virtual ~SimulatedGuidance() = default;
  // The law of `leg`, or an error saying what the leg lacks ("the wall is at distance 0"; the
  // simulator puts "leg <l>: " before it). The simulator has already refused a leg of a mode with
  // `needs_edge_reference` whose reference is missing or another mode's.
  virtual Result<std::unique_ptr<GuidanceLaw>> prepare(const GuidanceLeg& leg) const = 0;
};

// The simulated guidance of `mode` (modes::<name>::make_simulated_guidance).
std::unique_ptr<SimulatedGuidance> make_simulated_guidance(
    GuidanceMode mode, const GuidanceParams& guidance,
    const std::array<double, 3>& optical_flow_std);

}  // namespace corridor
