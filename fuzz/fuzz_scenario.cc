// libFuzzer target: the scenario reader, then the map it describes.
//
// Any input must give a Scenario or an Error, never a crash, a hang or a sanitizer report. A
// scenario that reads must also build its occupancy map and have its endpoints checked: those
// are the next things every command does with a file it has read.
#include <cstddef>
#include <cstdint>
#include <string>

#include "corridor/io/scenario.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  corridor::ScenarioLimits limits;
  // The default limit (200 million nodes, ~22 GB) is for real maps; the fuzzer's memory limit
  // is 2 GB, and a small lattice reaches the same code.
  limits.max_nodes = 1'000'000;
  const corridor::Result<corridor::Scenario> scenario =
      corridor::parse_scenario(text, "<fuzz>", limits);
  if (!scenario) {
    // Every refusal names the source it was given, and none is kInternal: that code means an
    // exception the reader did not expect, i.e. a bug.
    const corridor::Error& error = scenario.error();
    if (error.code == corridor::ErrorCode::kInternal) __builtin_trap();
    if (error.message.find("<fuzz>") == std::string::npos) __builtin_trap();
    return 0;
  }
  const corridor::OccupancyMap map = corridor::build_occupancy_map(*scenario);
  (void)corridor::check_endpoints(*scenario, map);
  return 0;
}
