// The `corridor` command line: one function per subcommand, each returning the process exit code.
// The app is a thin layer: it parses flags, calls the library and prints.
#pragma once

#include <CLI/CLI.hpp>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <string>

namespace corridor::app {

// Exit codes, documented in `corridor --help` and docs/cli.md.
enum ExitCode : int {
  kExitOk = 0,             // done; for plan: a path was found
  kExitBadInput = 1,       // bad flags, unreadable or invalid file
  kExitNoPath = 2,         // the planner proved there is no path (or start/goal unusable)
  kExitBudget = 3,         // a time, expansion or memory limit ran out (partial result written)
  kExitIo = 4,             // a file could not be written
  kExitInterrupted = 130,  // Ctrl-C (partial result written)
  kExitInternal = 70,      // a bug: please report
};

// Set by the SIGINT handler; long commands poll it.
std::atomic<bool>& interrupted();
// The exit code the subcommand that ran chose.
int& command_exit_code();
// Default for --max-nodes: what fits in half this machine's memory (corridor/io/scenario.h).
std::size_t default_max_nodes();
// Default for --threads of the availability maps: this machine's cores, at most 8 (the maps are
// identical for any count).
int default_map_threads();
// Default for simulate's --memory-limit: half this machine's memory, MiB (0 when unknown).
std::uint64_t default_memory_limit_mib();

void add_check_command(CLI::App& app);
void add_plan_command(CLI::App& app);
void add_bench_command(CLI::App& app);
void add_movingai_command(CLI::App& app);
void add_simulate_command(CLI::App& app);
void add_export_command(CLI::App& app);
void add_view_command(CLI::App& app);
void add_replan_command(CLI::App& app);

}  // namespace corridor::app
