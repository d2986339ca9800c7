// The timing report (report/timing.h) on a small scenario: its JSON has the documented shape,
// its counts are those of the planner, its plain A* finds the cheapest lattice path (checked
// against an independent Dijkstra written here) and its ratio is planner over A*.
#include "corridor/report/timing.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <queue>
#include <string>
#include <vector>

#include "corridor/pipeline/planning_session.h"
#include "support/scenarios.h"

namespace corridor {
namespace {

using Json = nlohmann::ordered_json;

// 30 x 30 x 8 nodes at (2, 2, 3) m; a building across the line from start to goal, full height,
// so that both planners must go around it (the A* path is not the straight line).
Scenario detour_scenario() {
  Scenario s = testing::empty_scenario({30, 30, 8}, Vec3(2, 2, 3));
  s.name = "timing-detour";
  s.boxes.push_back({Vec3(26, 14, 0), Vec3(32, 44, 21), Label::kBuilding});
  s.start = Vec3(10, 30, 12);
  s.goal = Vec3(48, 30, 12);
  return s;
}

TimingOptions small_options() {
  TimingOptions options;
  options.mode_sets = {*parse_mode_set("TEST1"), *parse_mode_set("TEST4")};
  options.execution_models = {ExecutionModelKind::kJoint};
  options.repeat = 2;
  options.astar_sample_ms = 2.0;
  return options;
}

// Dijkstra over the occupancy map with the MovingAI rules as voxel_grid.h states them, written
// independently of GridAStar: 26 moves, a move allowed only when every node of the box spanned by
// its two ends is inside the lattice and free, cost the Euclidean length in metres.
double dijkstra_cost(const OccupancyMap& map, const NodeIndex& start, const NodeIndex& goal) {
  const LatticeGeometry& g = map.geometry();
  const auto inside = [&](const NodeIndex& n) {
    return n.i >= 0 && n.j >= 0 && n.k >= 0 && n.i < g.size.i && n.j < g.size.j && n.k < g.size.k;
  };
  std::vector<double> dist(g.node_count(), std::numeric_limits<double>::infinity());
  using Entry = std::pair<double, NodeId>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
  dist[g.id(start)] = 0.0;
  open.push({0.0, g.id(start)});
  while (!open.empty()) {
    const auto [d, id] = open.top();
    open.pop();
    if (d > dist[id]) continue;
    const NodeIndex a = g.index(id);
    if (a == goal) return d;
    for (int dx = -1; dx <= 1; ++dx) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dz = -1; dz <= 1; ++dz) {
          if (dx == 0 && dy == 0 && dz == 0) continue;
          bool free = true;
          for (int x = std::min(0, dx); x <= std::max(0, dx) && free; ++x) {
            for (int y = std::min(0, dy); y <= std::max(0, dy) && free; ++y) {
              for (int z = std::min(0, dz); z <= std::max(0, dz) && free; ++z) {
                const NodeIndex n{a.i + x, a.j + y, a.k + z};
                free = inside(n) && !map.occupied(n);
              }
            }
          }
          if (!free) continue;
          const NodeIndex b{a.i + dx, a.j + dy, a.k + dz};
          const double step =
              Vec3(dx * g.resolution.x(), dy * g.resolution.y(), dz * g.resolution.z()).norm();
          if (d + step < dist[g.id(b)]) {
            dist[g.id(b)] = d + step;
            open.push({d + step, g.id(b)});
          }
        }
      }
    }
  }
  return std::numeric_limits<double>::infinity();
}

std::vector<std::string> keys_of(const Json& object) {
  std::vector<std::string> keys;
  for (auto it = object.begin(); it != object.end(); ++it) keys.push_back(it.key());
  return keys;
}

// One timing run shared by the tests below (about a second).
const TimingResult& timed() {
  static const TimingResult result = [] {
    const Scenario scenario = detour_scenario();
    auto timing = run_timing(std::span<const Scenario>(&scenario, 1), small_options());
    EXPECT_TRUE(timing.ok()) << (timing.ok() ? "" : timing.error().message);
    return timing.ok() ? *timing : TimingResult{};
  }();
  return result;
}

TEST(Timing, RowsHoldThePlannersCountsAndConsistentTimes) {
  const TimingResult& result = timed();
  ASSERT_EQ(result.scenarios.size(), 1u);
  ASSERT_EQ(result.rows.size(), 2u);
  EXPECT_FALSE(result.interrupted);
  const PlanningSession session(detour_scenario());
  for (const TimingRow& row : result.rows) {
    SCOPED_TRACE(row.modes);
    EXPECT_EQ(row.scenario, "timing-detour");
    ASSERT_EQ(row.status, PlanStatus::kFound) << row.message;
    EXPECT_EQ(row.samples, 2);
    EXPECT_TRUE(row.repeatable);
    // The timing re-runs the pipeline's steps itself (to time them apart): it must plan exactly
    // what PlanningSession::plan plans.
    PlannerOptions options;
    options.modes = *parse_mode_set(row.modes);
    options.execution_model = row.execution_model;
    const Plan plan = session.plan(options);
    ASSERT_EQ(plan.status, PlanStatus::kFound);
    EXPECT_EQ(row.cost_m3, plan.smoothed.cost_m3);
    EXPECT_EQ(row.expanded, plan.stats.expanded);
    EXPECT_EQ(row.generated, plan.stats.generated);
    EXPECT_EQ(row.edges_evaluated, plan.stats.edges_evaluated);
    EXPECT_EQ(row.peak_bytes, plan.stats.peak_bytes);
    EXPECT_GT(row.expanded, 0u);
    EXPECT_GE(row.edges_evaluated, row.generated);
    // Two samples: the median is their mean, so the medians add up like the samples do.
    EXPECT_NEAR(row.total_ms.median, row.search_ms.median + row.postprocess_ms.median, 1e-9);
    EXPECT_LE(row.total_ms.min, row.total_ms.median);
    EXPECT_GT(row.search_ms.min, 0.0);
    EXPECT_LE(row.search_loop_ms.median, row.search_ms.median);
    EXPECT_NEAR(row.expansions_per_s.median, double(row.expanded) / (row.search_ms.median * 1e-3),
                1e-6 * row.expansions_per_s.median);
    EXPECT_NEAR(row.edges_per_s.max, double(row.edges_evaluated) / (row.search_ms.min * 1e-3),
                1e-6 * row.edges_per_s.max);
    EXPECT_DOUBLE_EQ(row.peak_bytes_per_generated, double(row.peak_bytes) / double(row.generated));
    const AStarTiming& astar = result.scenarios.front().astar;
    ASSERT_GT(astar.time_ms.median, 0.0);
    EXPECT_DOUBLE_EQ(row.ratio_total, row.total_ms.median / astar.time_ms.median);
    EXPECT_DOUBLE_EQ(row.ratio_search, row.search_ms.median / astar.time_ms.median);
    EXPECT_GT(row.ratio_total, 1.0);  // the uncertainty-aware search does more than the A*
  }
}

TEST(Timing, PlainAStarFindsTheCheapestLatticePath) {
  const ScenarioTiming& s = timed().scenarios.at(0);
  const PlanningSession session(detour_scenario());
  const LatticeGeometry& g = session.map().geometry();
  EXPECT_EQ(s.nodes, g.node_count());
  EXPECT_EQ(s.occupied, session.map().occupied_count());
  EXPECT_EQ(s.astar.status, "found");
  EXPECT_EQ(s.astar.start, *g.nearest(session.scenario().start));
  EXPECT_EQ(s.astar.goal, *g.nearest(session.scenario().goal));
  const double expected = dijkstra_cost(session.map(), s.astar.start, s.astar.goal);
  EXPECT_NEAR(s.astar.cost_m, expected, 1e-9);
  // The building forces a detour: longer than the straight 38 m.
  EXPECT_GT(s.astar.cost_m, 38.0 + 1.0);
  EXPECT_GT(s.astar.expanded, 0u);
  EXPECT_GE(s.astar.generated, s.astar.expanded);
  EXPECT_GE(s.astar.batch, 1u);
  EXPECT_GT(s.astar.time_ms.median, 0.0);
  EXPECT_LE(s.astar.time_ms.min, s.astar.time_ms.median);
  EXPECT_NEAR(s.astar.expansions_per_s.median,
              double(s.astar.expanded) / (s.astar.time_ms.median * 1e-3),
              1e-6 * s.astar.expansions_per_s.median);
  EXPECT_GT(s.setup.availability_ms.median, 0.0);
  EXPECT_GT(s.setup.session_ms, 0.0);
  EXPECT_NEAR(s.setup.total_ms.median,
              s.setup.map_ms.median + s.setup.availability_ms.median +
                  s.setup.distance_field_ms.median + s.setup.cost_to_go_ms.median,
              1e-9);
}

TEST(Timing, JsonHasTheDocumentedShape) {
  const TimingResult& result = timed();
  const std::string text = timing_json(result);
  ASSERT_FALSE(text.empty());
  EXPECT_EQ(text.back(), '\n');
  const Json json = Json::parse(text);
  EXPECT_EQ(keys_of(json), (std::vector<std::string>{"format", "machine", "settings", "interrupted",
                                                     "scenarios", "rows"}));
  EXPECT_EQ(json["format"], "corridor-timing/1");
  const Json& machine = json["machine"];
  EXPECT_EQ(keys_of(machine),
            (std::vector<std::string>{"nproc", "cpu_model", "compiler", "build_type", "assertions",
                                      "load_average_start", "load_average_end", "date_utc",
                                      "process_peak_rss_mib"}));
  EXPECT_GT(machine["nproc"].get<int>(), 0);
  EXPECT_FALSE(machine["compiler"].get<std::string>().empty());
  EXPECT_EQ(json["settings"]["repeat"], 2);
  EXPECT_EQ(json["settings"]["threads"], 1);

  ASSERT_EQ(json["scenarios"].size(), 1u);
  const Json& scenario = json["scenarios"][0];
  EXPECT_EQ(keys_of(scenario), (std::vector<std::string>{"scenario", "file", "nodes", "occupied",
                                                         "setup_ms", "astar", "dijkstra"}));
  EXPECT_EQ(keys_of(scenario["setup_ms"]),
            (std::vector<std::string>{"map", "availability", "distance_field", "cost_to_go",
                                      "total", "session"}));
  const Json& astar = scenario["astar"];
  EXPECT_EQ(keys_of(astar), (std::vector<std::string>{
                                "status", "start", "goal", "cost_m", "path_nodes", "expanded",
                                "generated", "build_ms", "batch", "time_ms", "expansions_per_s"}));
  EXPECT_EQ(astar["cost_m"].get<double>(), result.scenarios[0].astar.cost_m);
  EXPECT_GT(astar["expanded"].get<std::uint64_t>(), 0u);
  // The full Dijkstra settles every node S fits that is connected to the goal: counted here
  // from the session's own table.
  const Json& dijkstra = scenario["dijkstra"];
  EXPECT_EQ(keys_of(dijkstra), (std::vector<std::string>{"nodes_settled", "time_ms"}));
  const PlanningSession session(detour_scenario());
  const LatticeGeometry& g = session.map().geometry();
  const CostToGo table =
      CostToGo::compute(session.context(), g.id(*g.nearest(session.scenario().goal)));
  std::size_t settled = 0;
  for (std::size_t n = 0; n < g.node_count(); ++n) settled += std::isfinite(table.at(NodeId(n)));
  EXPECT_EQ(dijkstra["nodes_settled"].get<std::size_t>(), settled);
  EXPECT_GT(settled, g.node_count() / 4);

  ASSERT_EQ(json["rows"].size(), 2u);
  for (const Json& row : json["rows"]) {
    EXPECT_EQ(keys_of(row),
              (std::vector<std::string>{"scenario", "modes", "execution_model", "status", "cost_m3",
                                        "expanded", "generated", "edges_evaluated", "peak_bytes",
                                        "peak_mib", "peak_bytes_per_generated", "repeatable",
                                        "samples", "time_ms", "expansions_per_s", "edges_per_s",
                                        "ratio_to_astar", "ratio_to_dijkstra"}));
    EXPECT_EQ(keys_of(row["time_ms"]),
              (std::vector<std::string>{"search", "search_loop", "postprocess", "total"}));
    EXPECT_EQ(keys_of(row["time_ms"]["total"]), (std::vector<std::string>{"median", "min"}));
    EXPECT_EQ(row["status"], "found");
    EXPECT_EQ(row["execution_model"], "joint");
    // The written ratio is the written planner median over the written A* median, up to the
    // file's rounding (planner times to 1e-4 ms, A* times to 1e-6 ms, ratios to 0.01).
    const double planner = row["time_ms"]["total"]["median"].get<double>();
    const double baseline = astar["time_ms"]["median"].get<double>();
    ASSERT_GT(baseline, 0.0);
    const double ratio = row["ratio_to_astar"]["total"].get<double>();
    EXPECT_NEAR(ratio, planner / baseline,
                0.006 + 6e-5 / baseline + 6e-7 * planner / (baseline * baseline));
    // The Dijkstra yardstick: the written ratio is the planner's median over the written
    // cost-to-go median (both to 1e-4 ms, the ratio to 1e-3).
    const double dijkstra_ms = scenario["dijkstra"]["time_ms"]["median"].get<double>();
    ASSERT_GT(dijkstra_ms, 0.0);
    EXPECT_EQ(dijkstra_ms, scenario["setup_ms"]["cost_to_go"]["median"].get<double>());
    EXPECT_NEAR(row["ratio_to_dijkstra"]["total"].get<double>(), planner / dijkstra_ms,
                0.0006 + 6e-5 * (1.0 + planner / dijkstra_ms) / dijkstra_ms);
  }
  EXPECT_EQ(json["rows"][0]["modes"], "TEST1");
  EXPECT_EQ(json["rows"][1]["modes"], "TEST4");
}

TEST(Timing, TableHasOneLinePerRunAndScenario) {
  const std::string table = timing_table(timed());
  EXPECT_NE(table.find("| timing-detour | TEST1 | joint | found |"), std::string::npos) << table;
  EXPECT_NE(table.find("| timing-detour | TEST4 | joint | found |"), std::string::npos) << table;
  EXPECT_NE(table.find("| timing-detour | 7200 |"), std::string::npos) << table;
}

TEST(Timing, RefusesBadOptionsAndStopsWhenCancelled) {
  const Scenario scenario = detour_scenario();
  const std::span<const Scenario> one(&scenario, 1);
  TimingOptions options = small_options();
  options.repeat = 0;
  const auto refused = run_timing(one, options);
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.error().code, ErrorCode::kInvalidInput);

  options = small_options();
  options.mode_sets.clear();
  EXPECT_FALSE(run_timing(one, options).ok());

  std::atomic<bool> cancel{true};
  options = small_options();
  options.planner.cancel = &cancel;
  const auto stopped = run_timing(one, options);
  ASSERT_TRUE(stopped.ok());
  EXPECT_TRUE(stopped->interrupted);
  EXPECT_TRUE(stopped->rows.empty());
  EXPECT_EQ(Json::parse(timing_json(*stopped))["interrupted"], true);
}

TEST(Timing, MedianOfEvenAndOddCounts) {
  EXPECT_EQ(summarize({}).median, 0.0);
  EXPECT_EQ(summarize({3.0, 1.0, 2.0}).median, 2.0);
  EXPECT_EQ(summarize({3.0, 1.0, 2.0}).min, 1.0);
  EXPECT_EQ(summarize({4.0, 1.0, 2.0, 3.0}).median, 2.5);
}

}  // namespace
}  // namespace corridor
