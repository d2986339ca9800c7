// Where the benchmarks of the scenario suite read their scenario files: $CORRIDOR_SCENARIO_DIR,
// else the source tree's scenarios/ (CORRIDOR_SCENARIO_DIR, defined by the build), else
// ./scenarios.
#pragma once

#include <cstdlib>
#include <filesystem>

namespace corridor::bench {

inline std::filesystem::path scenario_dir() {
  if (const char* dir = std::getenv("CORRIDOR_SCENARIO_DIR")) return dir;
#ifdef CORRIDOR_SCENARIO_DIR
  return CORRIDOR_SCENARIO_DIR;
#else
  return "scenarios";
#endif
}

}  // namespace corridor::bench
