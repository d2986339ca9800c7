// corridor: plans a UAV's path through a city together with its navigation and guidance modes.
#include <algorithm>
#include <csignal>
#include <cstdio>
#include <exception>
#include <new>
#include <thread>

#include "commands.h"
#include "corridor/io/scenario.h"
#include "flags.h"

namespace corridor::app {

std::atomic<bool>& interrupted() {
  static std::atomic<bool> flag{false};
  return flag;
}

int& command_exit_code() {
  static int code = kExitOk;
  return code;
}

std::size_t default_max_nodes() { return corridor::default_max_nodes(); }

int default_map_threads() { return std::clamp(int(std::thread::hardware_concurrency()), 1, 8); }

std::uint64_t default_memory_limit_mib() {
  const std::size_t memory = physical_memory_bytes();
  return memory == 0 ? 0 : std::uint64_t(memory / 2) >> 20;
}

}  // namespace corridor::app

namespace {

void on_sigint(int) {
  auto& flag = corridor::app::interrupted();
  if (flag.load()) std::_Exit(corridor::app::kExitInterrupted);  // second Ctrl-C: stop now
  flag.store(true);
}

}  // namespace

int main(int argc, char** argv) try {
  using namespace corridor::app;
  CLI::App app{
      "corridor: navigation and guidance strategy planning for a UAV in a city.\n"
      "Plans the path and, per segment, the navigation mode (ins, gps, optical_flow, landmark)\n"
      "and guidance mode (waypoint, wall_following) so that the predicted flown-path uncertainty\n"
      "never touches an obstacle and the swept uncertainty volume is smallest.\n\n"
      "Exit codes: 0 ok, 1 bad input, 2 no path (or start/goal unusable), 3 budget exceeded\n"
      "(time, expansion or memory limit; partial result written), 4 I/O error, 70 internal\n"
      "error, 130 interrupted (Ctrl-C; partial result written). See docs/cli.md.",
      "corridor"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "corridor 0.1.0");
  add_check_command(app);
  add_plan_command(app);
  add_bench_command(app);
  add_simulate_command(app);
  add_movingai_command(app);
  add_export_command(app);
  add_view_command(app);
  add_replan_command(app);
  std::signal(SIGINT, on_sigint);
  // Beyond `ulimit -f` a write fails with EFBIG instead of killing the process: the atomic
  // writes (corridor/core/files.h) then leave the previous file in place and exit 4.
  std::signal(SIGXFSZ, SIG_IGN);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version print their text; every flag error is one line (docs/cli.md).
    if (e.get_exit_code() == 0) return app.exit(e) == 0 ? kExitOk : kExitBadInput;
    std::fprintf(stderr, "corridor: %s (see corridor --help)\n", one_line(e.what()).c_str());
    return kExitBadInput;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "corridor: out of memory (try --max-nodes or --memory-limit)\n");
    return kExitBudget;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "corridor: internal error: %s\n", e.what());
    return kExitInternal;
  }
  return command_exit_code();
} catch (const std::exception& e) {
  // Building the command line (CLI11 throws on a programming error such as an option added
  // twice) happens before the parse's own try.
  std::fprintf(stderr, "corridor: internal error: %s\n", e.what());
  return corridor::app::kExitInternal;
}
