// Range checks of the command line's numbers (docs/cli.md, "Flags"): every numeric flag goes
// through one of these CLI11 validators, which read the text as written. CLI11's own conversion
// takes "-1" for an unsigned flag (it wraps), "nan" for a double (every comparison then fails, so
// --time-limit nan was no limit at all) and 2^64 silently clamped; these refuse all of that with
// one message: "--max-nodes: expected an integer in [1, 4294967295], got '-1'".
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>

#include "corridor/search/planner.h"

namespace corridor::app {

// A plain decimal integer (digits only, no sign, no exponent) in [lo, hi].
CLI::Validator integer_in(std::uint64_t lo, std::uint64_t hi);
// A finite decimal number in [lo, hi] (no nan, inf, hex or trailing text).
CLI::Validator number_in(double lo, double hi);

// The ranges shared by several commands.
inline constexpr double kMaxSeconds = 1e9;                              // --time-limit: 31 years
inline constexpr std::uint64_t kMaxMemoryMib = std::uint64_t{1} << 30;  // --memory-limit: 1 PiB
inline constexpr std::uint64_t kMaxNodesLimit = 4294967295;             // NodeId is 32 bits
// --simulate of bench and --runs of simulate: each run keeps ~100 bytes per plan node, and the
// memory limit caps what fits; beyond ten million runs the confidence intervals no longer move.
inline constexpr std::uint64_t kMaxRuns = 10'000'000;

// --search, --pareto-epsilon and --risk of plan and bench (issue 17, docs/risk.md).
struct SearchFlags {
  std::string search = "single";
  double pareto_epsilon = 0.0;
  std::uint32_t pareto_max_labels = PlannerOptions{}.pareto_max_labels;
  double risk = 0.0;  // 0: not given (the paper's 2-sigma test alone)
};
void add_search_flags(CLI::App& command, SearchFlags& flags);
// Copies them into the planner's options (the strings were validated by CLI11).
void apply_search_flags(const SearchFlags& flags, PlannerOptions& options);

// The one-line message for a CLI11 parse error (flag errors never take two lines).
std::string one_line(const std::string& message);

}  // namespace corridor::app
