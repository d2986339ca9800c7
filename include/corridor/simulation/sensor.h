// The simulated sensor of a navigation mode: what the Monte Carlo vehicle measures on a sub-step
// and how its EKF takes it in (docs/model.md section 4, docs/extending.md).
//
// Each registered navigation mode provides one in src/modes/<name>/sensor.cc:
//   std::unique_ptr<SimulatedSensor> modes::<name>::make_sensor(const NavigationParams& params);
// The sensor reads the truth with its noise, linearizes its model at `prior` (the sub-step's
// linearization point: the nominal state or the estimate, SimulationOptions) and hands each
// scalar measurement to the filter in turn, so that sequential updates equal a batch update.
// It must be written from the sensor's physics, not from its covariance model: the Monte Carlo
// check compares the two.
//
// Thread safety: sensors are immutable; `measure` runs concurrently for different runs, each
// with its own RunRandom and filter. Determinism: a run's draws depend only on its RunRandom,
// so a sensor must draw the same number of normals whatever the truth is (draw, then skip).
#pragma once

#include <memory>
#include <span>

#include "corridor/core/types.h"
#include "corridor/map/lattice.h"
#include "corridor/navigation/navigation_model.h"
#include "corridor/simulation/random.h"

namespace corridor {

// What a sensor sees on sub-step `substep` (1..n) of a leg.
struct SensorContext {
  int substep = 1;
  double h = 0.1;                   // sub-step length, s
  Vec6 truth;                       // true [X; V] at the end of the sub-step, m and m/s
  Vec6 prior;                       // linearization point [X; V]
  Vec3 reference_velocity;          // nominal velocity of the leg, m/s
  std::span<const Vec3> landmarks;  // landmarks seen from the leg's end node
  const OccupancyMap* map = nullptr;
};

// The vehicle's filter as a sensor sees it: the current estimate, and one scalar Joseph update
// with row `H` over [X; V], innovation z - h(x-hat) (linearized) and variance R > 0.
class SensorFilter {
 public:
  virtual ~SensorFilter() = default;
  virtual const Vec6& estimate() const = 0;
  virtual void update(const RowVec6& H, double innovation, double variance) = 0;
};

class SimulatedSensor {
 public:
  virtual ~SimulatedSensor() = default;
  virtual void measure(const SensorContext& context, RunRandom& random,
                       SensorFilter& filter) const = 0;
};

// The sensor of `mode`, built from the scenario's noise parameters.
std::unique_ptr<SimulatedSensor> make_sensor(NavigationMode mode, const NavigationParams& params);

}  // namespace corridor
