// `corridor check SCENARIO`: validates a scenario and shows what the planner will see.
#include <cstdio>
#include <new>
#include <optional>

#include "commands.h"
#include "corridor/pipeline/planning_session.h"
#include "flags.h"
#include "report_text.h"

namespace corridor::app {
namespace {

void print_endpoint(const char* name, const Vec3& p, const OccupancyMap& map) {
  const auto n = map.geometry().nearest(p);
  std::printf("%-11s(%.1f, %.1f, %.1f) m -> node (%d,%d,%d), %s\n", name, p.x(), p.y(), p.z(), n->i,
              n->j, n->k, std::string(to_string(map.label(*n))).c_str());
}

int run_check(const std::string& path, int threads, std::size_t max_nodes) {
  auto scenario = load_scenario(path, {max_nodes});
  if (!scenario) {
    std::fprintf(stderr, "%s\n", scenario.error().message.c_str());
    return kExitBadInput;
  }
  // check has no memory limit of its own (docs/cli.md: it never exits 3): a map that does not
  // fit is this file's problem, named as such.
  const std::size_t nodes = scenario->lattice.node_count();
  std::optional<PlanningSession> built;
  try {
    built.emplace(std::move(*scenario), SessionOptions{threads});
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr,
                 "%s: out of memory building the maps of its %zu nodes (about %s at ~%zu bytes "
                 "per node); use a coarser resolution or a smaller map, or lower --max-nodes to "
                 "refuse such maps before they are built\n",
                 path.c_str(), nodes,
                 format_bytes(double(nodes) * kApproxSessionBytesPerNode).c_str(),
                 kApproxSessionBytesPerNode);
    return kExitBadInput;
  }
  const PlanningSession& session = *built;
  const Scenario& s = session.scenario();
  const OccupancyMap& map = session.map();
  const LatticeGeometry& g = map.geometry();
  const Vec3 far = g.position(NodeIndex{g.size.i - 1, g.size.j - 1, g.size.k - 1});

  std::printf("scenario   %s (%s)\n", s.name.c_str(), path.c_str());
  if (!s.description.empty()) std::printf("purpose    %s\n", s.description.c_str());
  std::printf("map        %d x %d x %d nodes (%zu), resolution %g x %g x %g m\n", g.size.i,
              g.size.j, g.size.k, g.node_count(), g.resolution.x(), g.resolution.y(),
              g.resolution.z());
  std::printf("           from (%g, %g, %g) m to (%g, %g, %g) m\n", g.origin.x(), g.origin.y(),
              g.origin.z(), far.x(), far.y(), far.z());
  std::size_t counts[4] = {0, 0, 0, 0};
  for (Label l : map.labels()) ++counts[int(l)];
  std::printf("labels     free %zu, building %zu, other %zu, ground %zu\n", counts[0], counts[1],
              counts[2], counts[3]);
  std::printf("obstacles  %zu boxes; %zu landmarks\n", s.boxes.size(), s.landmarks.size());
  print_endpoint("start", s.start, map);
  print_endpoint("goal", s.goal, map);
  std::printf("modes      %s\n", describe_modes(s.modes).c_str());
  std::printf("setup      %.1f ms (map, availability maps, distance field)\n\n",
              session.setup_ms());
  print_availability_table(session, stdout);
  // An occupied start or goal: the scenario reads, but nothing can be planned from or to it.
  if (Status endpoints = check_endpoints(s, map); !endpoints) {
    std::fprintf(stderr, "%s\n", endpoints.error().message.c_str());
    return kExitNoPath;
  }
  return kExitOk;
}

}  // namespace

void add_check_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "check",
      "Validate a scenario and print its map, labels and, per altitude layer, the share "
      "of free nodes where each mode is available.");
  auto path = std::make_shared<std::string>();
  auto threads = std::make_shared<int>(default_map_threads());
  auto max_nodes = std::make_shared<std::size_t>(default_max_nodes());
  cmd->add_option("scenario", *path, "Scenario file (YAML, see FORMATS.md)")->required();
  cmd->add_option("--threads", *threads,
                  "Threads for the availability maps (identical maps for any count; default: the "
                  "cores, at most 8)")
      ->check(integer_in(1, 256))
      ->capture_default_str();
  cmd->add_option("--max-nodes", *max_nodes,
                  "Refuse maps with more nodes than this (default: what half this machine's "
                  "memory holds)")
      ->check(integer_in(1, kMaxNodesLimit))
      ->capture_default_str();
  cmd->callback([=] { command_exit_code() = run_check(*path, *threads, *max_nodes); });
}

}  // namespace corridor::app
