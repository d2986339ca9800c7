// `corridor check SCENARIO`: validates a scenario and shows what the planner will see.
#include <cstdio>
#include <map>
#include <new>
#include <optional>
#include <string>

#include "commands.h"
#include "corridor/core/stop.h"
#include "corridor/io/scenario.h"
#include "corridor/pipeline/planning_session.h"
#include "corridor/problem/city_map.h"
#include "corridor/report/city_figure.h"
#include "flags.h"
#include "report_text.h"

namespace corridor::app {
namespace {

void print_endpoint(const char* name, const Vec3& p, const OccupancyMap& map) {
  const auto n = map.geometry().nearest(p);
  std::printf("%-11s(%.1f, %.1f, %.1f) m -> node (%d,%d,%d), %s\n", name, p.x(), p.y(), p.z(), n->i,
              n->j, n->k, std::string(to_string(map.label(*n))).c_str());
}

std::string counts_text(const std::map<std::string, int>& counts) {
  std::string out;
  for (const auto& [key, n] : counts) {
    if (!out.empty()) out += ", ";
    out += key + " " + std::to_string(n);
  }
  return out.empty() ? "none" : out;
}

// What a city scenario's import read: source, CRS and frame, objects, height sources, limits.
void print_city_import(const Scenario& s, std::FILE* out) {
  const CityMap& city = *s.city;
  std::fprintf(out, "source     %s (%s%s%s)\n", city.source_file.c_str(), city.format.c_str(),
               city.model.version.empty() ? "" : " ", city.model.version.c_str());
  if (s.georeference) {
    const Georeference& g = *s.georeference;
    std::fprintf(out, "crs        %s (from %s), local frame %s, heights in %s\n", g.crs.c_str(),
                 city.crs_origin.c_str(), std::string(to_string(g.local_frame)).c_str(),
                 g.height_datum.c_str());
    std::fprintf(out, "origin     (%.3f, %.3f, %.3f) in %s = %.7f N, %.7f E, %.3f m %s\n",
                 g.origin_crs.x(), g.origin_crs.y(), g.origin_crs.z(), g.crs.c_str(),
                 g.origin_lat_lon_h.x(), g.origin_lat_lon_h.y(), g.origin_lat_lon_h.z(),
                 g.height_datum.c_str());
  } else {
    std::fprintf(out,
                 "crs        none: local coordinates of the source; node (0,0,0) at "
                 "(%.3f, %.3f, %.3f)\n",
                 city.origin_source.x(), city.origin_source.y(), city.origin_source.z());
  }
  const city::CityModel& m = city.model;
  if (city.format != "octomap") {
    std::fprintf(out, "objects    %zu kept (%d outside bounds): %s\n", m.objects.size(),
                 m.objects_outside_bounds, counts_text(m.count_by_type).c_str());
    if (!m.count_by_height_source.empty()) {
      std::fprintf(out, "heights    buildings by height source: %s\n",
                   counts_text(m.count_by_height_source).c_str());
    }
    std::fprintf(out, "ground     objects by ground source: %s\n",
                 counts_text(m.count_by_ground_source).c_str());
    if (!m.lods_present.empty()) {
      std::string lods;
      for (const std::string& l : m.lods_present) lods += (lods.empty() ? "" : ", ") + l;
      std::fprintf(out, "lod        present: %s; objects on a fallback LoD: %d\n", lods.c_str(),
                   m.lod_fallbacks);
    }
    if (!m.open_solid_objects.empty()) {
      std::fprintf(out,
                   "repaired   %zu objects with solids open along vertical lines (filled "
                   "over their height)\n",
                   m.open_solid_objects.size());
    }
  }
  for (const auto& [key, n] : city.notes) {
    if (n != 0) std::fprintf(out, "           %s: %lld\n", key.c_str(), n);
  }
  const OccupancyMap imported = city.map;
  std::size_t counts[4] = {0, 0, 0, 0};
  for (Label l : imported.labels()) ++counts[int(l)];
  std::fprintf(out, "voxels     imported: free %zu, building %zu, other %zu, ground %zu\n",
               counts[0], counts[1], counts[2], counts[3]);
  const AirspaceLimits& lim = s.limits;
  const double origin_z = s.georeference ? s.georeference->origin_crs.z() : 0.0;
  auto limit = [&](const char* name, const std::optional<HeightLimit>& h) {
    if (!h) return;
    if (h->above_ground) {
      std::fprintf(out, "limits     %s %.1f m above the ground\n", name, h->z);
    } else {
      std::fprintf(out, "limits     %s at local z %.1f m (%.1f m %s)\n", name, h->z,
                   h->z + origin_z, city.height_datum.c_str());
    }
  };
  limit("ceiling", lim.ceiling);
  limit("floor", lim.floor);
  if (!lim.no_fly.empty()) std::fprintf(out, "limits     %zu no-fly volumes\n", lim.no_fly.size());
}

int run_check(const std::string& path, int threads, std::size_t max_nodes,
              const std::string& figure) {
  // Ctrl-C ends the set-up within its polling interval (core/stop.h); check has no limits.
  const StopCondition stop(&interrupted(), 0.0);
  ScenarioLimits limits;
  limits.max_nodes = max_nodes;
  limits.stop = &stop;
  auto scenario = load_scenario(path, limits);
  if (!scenario) {
    std::fprintf(stderr, "%s\n", scenario.error().message.c_str());
    return stop.stopped() ? kExitInterrupted : kExitBadInput;
  }
  // check has no memory limit of its own (docs/cli.md: it never exits 3): a map that does not
  // fit is this file's problem, named as such.
  const std::size_t nodes = scenario->lattice.node_count();
  std::optional<PlanningSession> built;
  try {
    SessionOptions session_options;
    session_options.threads = threads;
    session_options.stop = &stop;
    built.emplace(std::move(*scenario), session_options);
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
  if (const Status& setup = session.setup_status(); !setup) {
    std::fprintf(stderr, "%s: %s\n", path.c_str(), setup.error().message.c_str());
    return kExitInterrupted;
  }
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
  if (s.city) print_city_import(s, stdout);
  print_endpoint("start", s.start, map);
  print_endpoint("goal", s.goal, map);
  std::printf("modes      %s\n", describe_modes(s.modes).c_str());
  std::printf("setup      %.1f ms (map, availability maps, distance field)\n\n",
              session.setup_ms());
  print_availability_table(session, stdout);
  if (!figure.empty()) {
    if (Status written = report::render_city_figure(session, figure); !written) {
      std::fprintf(stderr, "%s\n", written.error().message.c_str());
      return written.error().code == ErrorCode::kInvalidInput ? kExitBadInput : kExitIo;
    }
    std::printf("\nwrote      %s\n", figure.c_str());
  }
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
  auto figure = std::make_shared<std::string>();
  cmd->add_option("scenario", *path, "Scenario file (YAML, see docs/formats.md)")->required();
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
  cmd->add_option("--figure", *figure,
                  "City scenarios: write a PNG of the voxelized heights seen from above with the "
                  "source's building outlines over them");
  cmd->callback([=] { command_exit_code() = run_check(*path, *threads, *max_nodes, *figure); });
}

}  // namespace corridor::app
