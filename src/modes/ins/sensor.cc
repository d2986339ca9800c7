// INS-only: no sensor corrects the INS.
#include "corridor/simulation/sensor.h"

#include <memory>

namespace corridor::modes::ins {
namespace {

class NoSensor final : public SimulatedSensor {
 public:
  void measure(const SensorContext&, RunRandom&, SensorFilter&) const override {}
};

}  // namespace

std::unique_ptr<SimulatedSensor> make_sensor(const NavigationParams&) {
  return std::make_unique<NoSensor>();
}

}  // namespace corridor::modes::ins
