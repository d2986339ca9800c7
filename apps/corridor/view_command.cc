// `corridor view PLAN [--scenario S] [--simulation SIM.json] -o plan.html`: the self-contained
// 3D viewer page of a plan (corridor/view/viewer_page.h).
#include <cstdio>

#include "commands.h"
#include "corridor/availability/availability_maps.h"
#include "corridor/core/stop.h"
#include "corridor/core/files.h"
#include "corridor/io/plan_io.h"
#include "corridor/io/scenario.h"
#include "corridor/view/viewer_page.h"

namespace corridor::app {
namespace {

struct ViewFlags {
  std::string plan;
  std::string scenario;
  std::string simulation;
  std::string output;
  std::string title;
  int threads = default_map_threads();
  std::size_t max_nodes = default_max_nodes();
};

int run_view(const ViewFlags& flags) {
  if (!viewer_available()) {
    std::fprintf(stderr, "corridor view: %s\n", viewer_unavailable_reason().c_str());
    return kExitBadInput;
  }
  if (Status s = refuse_overwriting_inputs(flags.output,
                                           {flags.plan, flags.scenario, flags.simulation}, "-o");
      !s) {
    std::fprintf(stderr, "%s\n", s.error().message.c_str());
    return kExitBadInput;
  }
  auto plan = read_plan(flags.plan);
  if (!plan) {
    std::fprintf(stderr, "%s\n", plan.error().message.c_str());
    return kExitBadInput;
  }
  std::optional<SimulationTracks> simulation;
  if (!flags.simulation.empty()) {
    auto tracks = read_simulation_tracks(flags.simulation);
    if (!tracks) {
      std::fprintf(stderr, "%s\n", tracks.error().message.c_str());
      return kExitBadInput;
    }
    if (tracks->scenario != plan->scenario) {
      std::fprintf(stderr,
                   "corridor view: %s simulates scenario '%s', but %s was planned for '%s'\n",
                   flags.simulation.c_str(), tracks->scenario.c_str(), flags.plan.c_str(),
                   plan->scenario.c_str());
      return kExitBadInput;
    }
    simulation = std::move(*tracks);
  }
  ViewerInput input{*plan};
  input.simulation = simulation ? &*simulation : nullptr;
  input.title = flags.title;

  std::optional<Scenario> scenario;
  std::optional<OccupancyMap> map;
  std::optional<AvailabilityMaps> availability;
  std::optional<ViewerWorld> world;
  if (!flags.scenario.empty()) {
    // Ctrl-C ends the map's set-up within its polling interval (core/stop.h).
    const StopCondition stop(&interrupted(), 0.0);
    ScenarioLimits limits;
    limits.max_nodes = flags.max_nodes;
    limits.stop = &stop;
    auto loaded = load_scenario(flags.scenario, limits);
    if (!loaded) {
      std::fprintf(stderr, "%s\n", loaded.error().message.c_str());
      return stop.stopped() ? kExitInterrupted : kExitBadInput;
    }
    if (plan->scenario != loaded->name) {
      std::fprintf(
          stderr, "corridor view: %s was planned for scenario '%s', but %s is scenario '%s'\n",
          flags.plan.c_str(), plan->scenario.c_str(), flags.scenario.c_str(), loaded->name.c_str());
      return kExitBadInput;
    }
    scenario = std::move(*loaded);
    map.emplace(build_occupancy_map(*scenario, /*with_limits=*/true, &stop));
    availability.emplace(AvailabilityMaps::compute(*map, scenario->landmarks,
                                                   scenario->availability, flags.threads, &stop));
    if (stop.stopped()) {
      std::fprintf(stderr, "corridor view: %s: %s; nothing written\n", flags.scenario.c_str(),
                   stop.message().c_str());
      return kExitInterrupted;
    }
    world.emplace(ViewerWorld{*scenario, *map, *availability});
    input.world = &*world;
  }
  if (Status written = write_viewer_page(input, flags.output); !written) {
    std::fprintf(stderr, "%s\n", written.error().message.c_str());
    return written.error().code == ErrorCode::kIo ? kExitIo : kExitInternal;
  }
  std::printf("wrote      %s (three.js %s)\n", flags.output.c_str(),
              viewer_three_version().c_str());
  return kExitOk;
}

}  // namespace

void add_view_command(CLI::App& app) {
  auto flags = std::make_shared<ViewFlags>();
  auto* cmd = app.add_subcommand(
      "view",
      "Write a self-contained 3D viewer page of a plan (HTML with three.js inlined; opens from "
      "disk with no network): buildings, paths by mode, the 2-sigma and augmented corridors, "
      "availability layers, a time slider, and with --simulation the Monte Carlo trajectories.");
  cmd->add_option("plan", flags->plan, "Plan file (corridor-plan/1 JSON)")->required();
  cmd->add_option("--scenario", flags->scenario,
                  "The scenario file the plan was made for: buildings, availability layers, "
                  "landmarks and the augmented corridor (its name must match the plan's)");
  cmd->add_option("--simulation", flags->simulation,
                  "A corridor-sim/1 report written with `corridor simulate --json-trajectories N`"
                  ": draws its true trajectories and collisions");
  cmd->add_option("-o,--output", flags->output, "The page to write (.html)")->required();
  cmd->add_option("--title", flags->title, "Page title (default: scenario, modes and model)");
  cmd->add_option("--threads", flags->threads,
                  "Threads for the availability maps (identical for any count)")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  cmd->add_option("--max-nodes", flags->max_nodes,
                  "Refuse maps with more nodes than this (default: what half this machine's "
                  "memory holds)")
      ->capture_default_str();
  cmd->callback([flags] { command_exit_code() = run_view(*flags); });
}

}  // namespace corridor::app
