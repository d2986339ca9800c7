#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <queue>
#include <sstream>

#include "corridor/pipeline/planning_session.h"
#include "corridor/safety/safety.h"
#include "corridor/simulation/shortest_safe_path.h"
#include "corridor/report/simulation_figure.h"
#include "corridor/simulation/simulation_report.h"
#include "support/scenarios.h"

namespace corridor {
namespace {

// A flat field with a long building on the +y side (face at y = 45), the flight line at y = 30:
// far enough for the planner's augmented ellipsoid.
Scenario field_scenario() {
  Scenario s = testing::empty_scenario({61, 31, 8}, Vec3(2, 2, 3));
  s.name = "sim-field";
  s.boxes.push_back({Vec3(0, 46, 0), Vec3(120, 60, 21), Label::kBuilding});
  s.start = Vec3(10, 30, 12);
  s.goal = Vec3(80, 30, 12);
  return s;
}

const PlanningSession& field_session() {
  static const PlanningSession session(field_scenario());
  return session;
}

Plan field_plan() {
  PlannerOptions options;
  options.modes = *parse_mode_set("TEST1");
  return field_session().plan(options);
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(SimulatePlan, ReportIsByteIdenticalForAnyThreadCount) {
  const Plan plan = field_plan();
  ASSERT_EQ(plan.status, PlanStatus::kFound) << plan.message;
  SimulatePlanOptions options;
  options.simulation.runs = 200;
  options.simulation.seed = 5;
  std::vector<std::string> json;
  for (const int threads : {1, 3}) {
    options.simulation.threads = threads;
    Result<SimulationReport> report = simulate_plan(field_session(), plan, options);
    ASSERT_TRUE(report.ok()) << report.error().message;
    json.push_back(simulation_report_to_json(*report));
  }
  EXPECT_EQ(json[0], json[1]);
  options.simulation.seed = 6;
  EXPECT_NE(json[0], simulation_report_to_json(*simulate_plan(field_session(), plan, options)));

  const nlohmann::json j = nlohmann::json::parse(json[0]);
  EXPECT_EQ(j["format"], "corridor-sim/1");
  EXPECT_EQ(j["runs"], 200);
  EXPECT_EQ(j["seed"], 5);
  EXPECT_EQ(j["scenario"], "sim-field");
  const double rate = j["collision_rate"];
  EXPECT_LE(j["collision_ci"][0].get<double>(), rate);
  EXPECT_GE(j["collision_ci"][1].get<double>(), rate);
  const auto& nodes = j["plan"]["nodes"];
  ASSERT_EQ(nodes.size(), plan.smoothed.nodes.size());
  for (const auto& node : nodes) {
    ASSERT_EQ(node["sample_cov_e"].size(), 6u);
    ASSERT_EQ(node["sample_cov_xtilde"][5].size(), 6u);
    for (const char* model : {"paper", "joint"}) {
      EXPECT_TRUE(node[model]["nees_mean"].is_number());
      EXPECT_TRUE(node[model]["inside_2sigma"].is_number());
    }
  }
  EXPECT_TRUE(j["baseline"].is_object());
  // The plan's predicted E of its own model is the plan's E.
  EXPECT_EQ(nodes.back()["predicted"]["E_joint"][0][0].get<double>(),
            plan.smoothed.nodes.back().E(0, 0));
}

TEST(SimulatePlan, RefusesPlansItCannotFly) {
  Plan plan = field_plan();
  SimulatePlanOptions options;
  options.simulation.runs = 10;
  Plan foreign = plan;
  foreign.scenario = "elsewhere";
  EXPECT_FALSE(simulate_plan(field_session(), foreign, options).ok());
  Plan missing = plan;
  missing.status = PlanStatus::kNoPath;
  EXPECT_FALSE(simulate_plan(field_session(), missing, options).ok());
  // A path through the building fails re-evaluation.
  Plan broken = plan;
  broken.smoothed.nodes.back().index = NodeIndex{40, 25, 4};
  EXPECT_FALSE(simulate_plan(field_session(), broken, options).ok());
}

TEST(SimulatePlan, WritesJsonMarkdownAndFigure) {
  const Plan plan = field_plan();
  SimulatePlanOptions options;
  options.simulation.runs = 50;
  Result<SimulationReport> report = simulate_plan(field_session(), plan, options);
  ASSERT_TRUE(report.ok());
  const std::filesystem::path dir =
      std::filesystem::path(CORRIDOR_BINARY_DIR) / "simulation_test_output" /
      std::to_string(::getpid());  // ctest runs tests in parallel processes
  std::filesystem::create_directories(dir);
  Result<ReportFiles> files =
      write_simulation_report(field_session(), *report, (dir / "field.json").string());
  ASSERT_TRUE(files.ok()) << files.error().message;
  EXPECT_EQ(files->json, (dir / "field.json").string());
  EXPECT_EQ(files->markdown, (dir / "field.md").string());
  EXPECT_EQ(read_file(files->json), simulation_report_to_json(*report));
  const std::string png = read_file(files->figure);
  ASSERT_GT(png.size(), 8u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  const std::string md = read_file(files->markdown);
  EXPECT_NE(md.find("| plan |"), std::string::npos);
  EXPECT_NE(md.find("| baseline |"), std::string::npos);
  EXPECT_NE(md.find("field.png"), std::string::npos);
  EXPECT_EQ(report_files("out/r").json, "out/r.json");
  EXPECT_EQ(report_files("out/r.json").figure, "out/r.png");
}

// Textbook Dijkstra with the exact safety test (no distance field, no heuristic, no caching).
double dijkstra_length(const PlanningSession& session) {
  const LatticeGeometry& g = session.map().geometry();
  const ExactSafetyTest exact(session.map());
  const Mat3 S = safety_shape(session.scenario().vehicle.safety_distance);
  const NodeId start = g.id(*g.nearest(session.scenario().start));
  const NodeId goal = g.id(*g.nearest(session.scenario().goal));
  std::vector<double> dist(g.node_count(), std::numeric_limits<double>::infinity());
  using Item = std::pair<double, NodeId>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  dist[start] = 0.0;
  open.push({0.0, start});
  while (!open.empty()) {
    const auto [d, n] = open.top();
    open.pop();
    if (d > dist[n]) continue;
    if (n == goal) return d;
    const NodeIndex a = g.index(n);
    for (int dk = -1; dk <= 1; ++dk) {
      for (int dj = -1; dj <= 1; ++dj) {
        for (int di = -1; di <= 1; ++di) {
          const NodeIndex b{a.i + di, a.j + dj, a.k + dk};
          if ((di | dj | dk) == 0 || !g.contains(b) || session.map().occupied(b)) continue;
          const Vec3 pa = g.position(a), pb = g.position(b);
          if (!exact.traversable(pa, S, pb, S)) continue;
          const double next = d + (pb - pa).norm();
          if (next < dist[g.id(b)]) {
            dist[g.id(b)] = next;
            open.push({next, g.id(b)});
          }
        }
      }
    }
  }
  return std::numeric_limits<double>::infinity();
}

TEST(ShortestSafePath, MatchesDijkstraAroundRandomObstacles) {
  for (const unsigned seed : {1u, 2u, 3u}) {
    Scenario s = testing::empty_scenario({30, 30, 6}, Vec3(2, 2, 3));
    s.vehicle.safety_distance = Vec3(3, 3, 2);
    testing::add_random_obstacles(s, 0.04, seed);
    s.start = Vec3(6, 6, 6);
    s.goal = Vec3(52, 50, 9);
    // Keep the endpoints clear.
    std::erase_if(s.boxes, [&](const BoxObstacle& b) {
      return (b.min - s.start).norm() < 5.0 || (b.min - s.goal).norm() < 5.0;
    });
    const PlanningSession session(s);
    Result<ShortestPath> path = shortest_safe_path(session.context());
    const double reference = dijkstra_length(session);
    if (!std::isfinite(reference)) {
      EXPECT_FALSE(path.ok()) << seed;
      continue;
    }
    ASSERT_TRUE(path.ok()) << path.error().message;
    EXPECT_NEAR(path->length_m, reference, 1e-9) << seed;
    // The path is what it claims: neighbours, each edge traversable with S by the exact test.
    const LatticeGeometry& g = session.map().geometry();
    const ExactSafetyTest exact(session.map());
    const Mat3 S = safety_shape(s.vehicle.safety_distance);
    double length = 0.0;
    for (std::size_t k = 1; k < path->nodes.size(); ++k) {
      ASSERT_TRUE(are_neighbours(path->nodes[k - 1], path->nodes[k]));
      const Vec3 a = g.position(path->nodes[k - 1]), b = g.position(path->nodes[k]);
      EXPECT_TRUE(exact.traversable(a, S, b, S));
      length += (b - a).norm();
    }
    EXPECT_NEAR(length, path->length_m, 1e-9);
  }
}

TEST(ShortestSafePath, IsTheStraightLineInAnEmptyWorldAndFliesGpsWhereAvailable) {
  Scenario s = testing::empty_scenario({30, 30, 8}, Vec3(2, 2, 3));
  s.start = Vec3(10, 10, 12);
  s.goal = Vec3(40, 40, 12);
  const PlanningSession session(s);
  Result<ShortestPath> path = shortest_safe_path(session.context());
  ASSERT_TRUE(path.ok());
  EXPECT_NEAR(path->length_m, std::sqrt(2.0) * 30.0, 1e-9);
  for (const PathStep& step : baseline_steps(session.context(), path->nodes)) {
    EXPECT_EQ(step.navigation, NavigationMode::kGps);  // open sky everywhere
    EXPECT_EQ(step.guidance, GuidanceMode::kWaypoint);
  }
  s.start = Vec3(10, 10, 3);  // S reaches the ground: not posable
  const PlanningSession low(s);
  const auto refused = shortest_safe_path(low.context());
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.error().code, ErrorCode::kNotPosable);
}

// Without any noise the flight is the nominal line: S touches the building nodes (y = 46) from
// y = 38 (8 m, on the ellipsoid's boundary) and clears them from y = 36 (10 m).
TEST(Collisions, NoiselessFlightsCollideExactlyWhenTheLineDoes) {
  Scenario s = field_scenario();
  testing::remove_uncertainty(s);
  const PlanningSession session(s);
  for (const int j : {18, 19}) {
    std::vector<PathStep> steps;
    for (int i = 5; i <= 30; i += 5)
      steps.push_back({NodeIndex{i, j, 4}, NavigationMode::kIns, GuidanceMode::kWaypoint});
    Result<Flight> flight = flight_from_steps(session, steps, "line");
    ASSERT_TRUE(flight.ok());
    SimulationOptions options;
    options.runs = 20;
    const auto mc = simulate_flight(session.context(), *flight, options);
    ASSERT_TRUE(mc.ok());
    EXPECT_EQ(mc->collisions(), j == 19 ? 20u : 0u) << j;
  }
}

// The collision flags against a brute-force check of the kept true paths: every occupied node
// near densely sampled points of each sub-step's motion.
TEST(Collisions, FlagsAgreeWithBruteForceOnTruePaths) {
  const PlanningSession& session = field_session();
  std::vector<PathStep> steps;
  for (int i = 5; i <= 40; i += 5)
    steps.push_back({NodeIndex{i, 18, 4}, NavigationMode::kIns, GuidanceMode::kWaypoint});
  Result<Flight> flight = flight_from_steps(session, steps, "ins");
  ASSERT_TRUE(flight.ok());
  SimulationOptions options;
  options.runs = 150;
  options.sample_trajectories = 150;
  const auto mc = simulate_flight(session.context(), *flight, options);
  ASSERT_TRUE(mc.ok());
  const LatticeGeometry& g = session.map().geometry();
  const Vec3 semi = session.scenario().vehicle.safety_distance;
  const auto min_quadratic = [&](const Vec3& p) {
    double best = std::numeric_limits<double>::infinity();
    const NodeIndex c = g.nearest_unclamped(p);
    const int ri = int(std::ceil(semi.x() / g.resolution.x())) + 1;
    const int rj = int(std::ceil(semi.y() / g.resolution.y())) + 1;
    const int rk = int(std::ceil(semi.z() / g.resolution.z())) + 1;
    for (int k = c.k - rk; k <= c.k + rk; ++k) {
      for (int j = c.j - rj; j <= c.j + rj; ++j) {
        for (int i = c.i - ri; i <= c.i + ri; ++i) {
          const NodeIndex n{i, j, k};
          if (!g.contains(n) || !session.map().occupied(n)) continue;
          const Vec3 d = (g.position(n) - p).cwiseQuotient(semi);
          best = std::min(best, d.squaredNorm());
        }
      }
    }
    return best;
  };
  std::size_t collided = 0;
  for (std::size_t r = 0; r < mc->trajectories.size(); ++r) {
    const auto& path = mc->trajectories[r];
    double worst = min_quadratic(path.front());
    for (std::size_t k = 1; k < path.size(); ++k) {
      for (int s = 1; s <= 8; ++s) {
        worst = std::min(worst, min_quadratic(path[k - 1] + (s / 8.0) * (path[k] - path[k - 1])));
      }
    }
    const bool flagged = mc->outcomes[r].collided;
    if (worst <= 1.0) {
      EXPECT_TRUE(flagged) << "run " << r << " min " << worst;
    }
    if (flagged) {
      EXPECT_LE(worst, 1.02) << "run " << r;
    }
    collided += flagged ? 1 : 0;
  }
  // 20 s of INS-only flight with 2 m of margin from the building: both outcomes occur.
  EXPECT_GT(collided, 10u);
  EXPECT_LT(collided, 140u);
}

}  // namespace
}  // namespace corridor
