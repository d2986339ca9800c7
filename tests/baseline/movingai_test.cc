#include "corridor/baseline/movingai.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <string>

#include "corridor/baseline/grid_astar.h"

namespace corridor::baseline {
namespace {

// The public MovingAI sample lives next to the repository (../shared/movingai); the environment
// variable CORRIDOR_MOVINGAI_DIR points elsewhere.
std::filesystem::path movingai_dir() {
  if (const char* dir = std::getenv("CORRIDOR_MOVINGAI_DIR")) return dir;
  return std::filesystem::path(CORRIDOR_SOURCE_DIR) / ".." / "shared" / "movingai";
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(MovingAi, SimpleMapCostsEqualThePublishedOptima) {
  const std::filesystem::path map_path = movingai_dir() / "Simple.3dmap";
  const std::filesystem::path scen_path = movingai_dir() / "Simple.3dmap.3dscen";
  if (!std::filesystem::exists(map_path) || !std::filesystem::exists(scen_path)) {
    GTEST_SKIP() << "MovingAI sample not found in " << movingai_dir();
  }
  auto grid = read_movingai_map(map_path.string());
  ASSERT_TRUE(grid.ok()) << grid.error().message;
  EXPECT_EQ(grid->size(), (NodeIndex{105, 132, 105}));
  EXPECT_EQ(grid->blocked_count(), 512u);  // 513 lines, one of them the header; no duplicates
  auto scenario = read_movingai_scenario(scen_path.string(), *grid);
  ASSERT_TRUE(scenario.ok()) << scenario.error().message;
  EXPECT_EQ(scenario->map_name, "Simple.3dmap");
  ASSERT_EQ(scenario->problems.size(), 10000u);

  GridAStar astar(std::move(grid).value());
  double max_error = 0.0;
  std::uint64_t expanded = 0;
  const auto begin = std::chrono::steady_clock::now();
  for (const MovingAiProblem& problem : scenario->problems) {
    const GridSearchResult result = astar.search(problem.start, problem.goal, {false, 0});
    ASSERT_EQ(result.status, GridSearchStatus::kFound) << "line " << problem.line;
    const double error = std::abs(result.cost - problem.optimal_cost);
    // The published costs have 8 decimals.
    EXPECT_LE(error, 1e-6) << "line " << problem.line << ": " << result.cost << " vs "
                           << problem.optimal_cost;
    max_error = std::max(max_error, error);
    expanded += result.expanded;
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  std::printf(
      "Simple.3dmap: 10000 problems, max error %.3g, %.1f us per problem, %.3g "
      "expansions/s\n",
      max_error, 1e6 * seconds / 10000.0, double(expanded) / seconds);
}

TEST(MovingAi, PathsOnTheSimpleMapAreValidAndAddUp) {
  const std::filesystem::path map_path = movingai_dir() / "Simple.3dmap";
  const std::filesystem::path scen_path = movingai_dir() / "Simple.3dmap.3dscen";
  if (!std::filesystem::exists(map_path) || !std::filesystem::exists(scen_path)) {
    GTEST_SKIP() << "MovingAI sample not found in " << movingai_dir();
  }
  auto grid = read_movingai_map(map_path.string());
  ASSERT_TRUE(grid.ok());
  auto scenario = read_movingai_scenario(scen_path.string(), *grid);
  ASSERT_TRUE(scenario.ok());
  const VoxelGrid copy = *grid;
  GridAStar astar(std::move(grid).value());
  for (std::size_t p = 0; p < scenario->problems.size(); p += 50) {
    const MovingAiProblem& problem = scenario->problems[p];
    const GridSearchResult result = astar.search(problem.start, problem.goal);
    ASSERT_EQ(result.status, GridSearchStatus::kFound);
    ASSERT_EQ(result.path.front(), problem.start);
    ASSERT_EQ(result.path.back(), problem.goal);
    double length = 0.0;
    for (std::size_t s = 1; s < result.path.size(); ++s) {
      const NodeIndex& a = result.path[s - 1];
      const NodeIndex& b = result.path[s];
      const int dx = b.i - a.i, dy = b.j - a.j, dz = b.k - a.k;
      ASSERT_LE(std::abs(dx) + std::abs(dy) + std::abs(dz), 3);
      for (int x = std::min(a.i, b.i); x <= std::max(a.i, b.i); ++x) {
        for (int y = std::min(a.j, b.j); y <= std::max(a.j, b.j); ++y) {
          for (int z = std::min(a.k, b.k); z <= std::max(a.k, b.k); ++z) {
            ASSERT_FALSE(copy.blocked({x, y, z})) << "line " << problem.line;
          }
        }
      }
      length += std::sqrt(double(dx * dx + dy * dy + dz * dz));
    }
    EXPECT_NEAR(length, problem.optimal_cost, 1e-6) << "line " << problem.line;
  }
}

const char* const kMap = "voxel 4 3 2\n0 0 0\n3 2 1\n1 1 0\n";

VoxelGrid small_map() {
  auto grid = parse_movingai_map(kMap, "small.3dmap");
  EXPECT_TRUE(grid.ok());
  return std::move(grid).value();
}

TEST(MovingAiReader, ReadsAWellFormedMapAndScenario) {
  const VoxelGrid grid = small_map();
  EXPECT_EQ(grid.size(), (NodeIndex{4, 3, 2}));
  EXPECT_EQ(grid.blocked_count(), 3u);
  EXPECT_TRUE(grid.blocked({3, 2, 1}));
  EXPECT_FALSE(grid.blocked({2, 2, 1}));
  // CRLF line ends, blank lines and tabs are accepted.
  auto scenario = parse_movingai_scenario(
      "version 1\r\nsmall.3dmap\r\n\r\n1 0 0\t3 2 0 3.41421356 1.000\r\n0 2 1 2 0 0 3.0 1.5\n",
      "small.3dscen", grid);
  ASSERT_TRUE(scenario.ok()) << scenario.error().message;
  EXPECT_EQ(scenario->map_name, "small.3dmap");
  ASSERT_EQ(scenario->problems.size(), 2u);
  EXPECT_EQ(scenario->problems[0].start, (NodeIndex{1, 0, 0}));
  EXPECT_EQ(scenario->problems[0].goal, (NodeIndex{3, 2, 0}));
  EXPECT_DOUBLE_EQ(scenario->problems[0].optimal_cost, 3.41421356);
  EXPECT_EQ(scenario->problems[0].line, 4);
  EXPECT_EQ(scenario->problems[1].line, 5);
}

struct BadInput {
  const char* text;
  const char* message;  // expected part of the error, after "file:line: "
};

TEST(MovingAiReader, MapErrorsNameTheLineAndWhatWasExpected) {
  const BadInput cases[] = {
      {"", "bad.3dmap:1: expected the header 'voxel X Y Z', got the end of the file"},
      {"\n\n", "bad.3dmap:3: expected the header 'voxel X Y Z', got the end of the file"},
      {"type octile\n", "bad.3dmap:1: expected the header 'voxel X Y Z', got 'type octile'"},
      {"voxel 4 3\n", "bad.3dmap:1: expected the header 'voxel X Y Z'"},
      {"voxel 4 3 0\n", "bad.3dmap:1: expected a positive integer Z"},
      {"voxel 4 x3 2\n",
       "bad.3dmap:1: expected a positive integer Y in the header 'voxel X Y Z', "
       "got 'x3'"},
      {"voxel 4 3 99999999999999999999\n", "bad.3dmap:1: expected a positive integer Z"},
      {"voxel 4294967296 1 1\n", "bad.3dmap:1: map size X = 4294967296 is larger than the limit"},
      {"voxel 2048 1024 1025\n",
       "bad.3dmap:1: voxel grid of 2048 x 1024 x 1025 = 2149580800 "
       "voxels is larger than the limit of 2147483648"},
      {"voxel 4 3 2\n0 0 0\n1 1\n",
       "bad.3dmap:3: expected 3 fields 'x y z' (a blocked voxel), "
       "got 2: '1 1'"},
      {"voxel 4 3 2\n0 0 0 0\n", "bad.3dmap:2: expected 3 fields"},
      {"voxel 4 3 2\n4 0 0\n", "bad.3dmap:2: expected an integer x in [0, 4), got '4'"},
      {"voxel 4 3 2\n0 -1 0\n", "bad.3dmap:2: expected an integer y in [0, 3), got '-1'"},
      {"voxel 4 3 2\n\n0 0 1.5\n", "bad.3dmap:3: expected an integer z in [0, 2), got '1.5'"},
      {"voxel 4 3 2\n0 0 \x01\xff\n",
       "bad.3dmap:2: expected an integer z in [0, 2), got "
       "'\\x01\\xff'"},
  };
  for (const BadInput& c : cases) {
    const auto grid = parse_movingai_map(c.text, "bad.3dmap");
    ASSERT_FALSE(grid.ok()) << c.text;
    EXPECT_EQ(grid.error().code, ErrorCode::kInvalidInput);
    EXPECT_TRUE(contains(grid.error().message, c.message))
        << "got: " << grid.error().message << "\nwanted: " << c.message;
  }
  // A smaller limit is honoured.
  const auto limited = parse_movingai_map("voxel 10 10 10\n", "m.3dmap", 999);
  ASSERT_FALSE(limited.ok());
  EXPECT_TRUE(contains(limited.error().message, "larger than the limit of 999"));
}

TEST(MovingAiReader, ScenarioErrorsNameTheLineAndWhatWasExpected) {
  const VoxelGrid grid = small_map();
  const BadInput cases[] = {
      {"", "s.3dscen:1: expected 'version 1', got the end of the file"},
      {"version 2\nsmall.3dmap\n", "s.3dscen:1: expected 'version 1', got 'version 2'"},
      {"1 0 0 3 2 0 3.4 1\n", "s.3dscen:1: expected 'version 1'"},
      {"version 1\n", "s.3dscen:2: expected the map's file name, got the end of the file"},
      {"version 1\n1 0 0 3 2 0 3.4 1\n", "s.3dscen:2: expected the map's file name, got a problem"},
      {"version 1\nm\n1 0 0 3 2 0 3.4\n",
       "s.3dscen:3: expected 8 fields 'sx sy sz gx gy gz "
       "optimal_cost ratio', got 7"},
      {"version 1\nm\n1 0 0 3 2 0 3.4 1 9\n", "s.3dscen:3: expected 8 fields"},
      {"version 1\nm\n1 0 0 3 2 7 3.4 1\n",
       "s.3dscen:3: expected an integer gz in [0, 2), got '7'"},
      {"version 1\nm\n1 a 0 3 2 0 3.4 1\n",
       "s.3dscen:3: expected an integer sy in [0, 3), got 'a'"},
      {"version 1\nm\n1 0 0 3 2 0 x 1\n",
       "s.3dscen:3: expected a non-negative number "
       "optimal_cost, got 'x'"},
      {"version 1\nm\n1 0 0 3 2 0 -1 1\n", "s.3dscen:3: expected a non-negative number"},
      {"version 1\nm\n1 0 0 3 2 0 nan 1\n", "s.3dscen:3: expected a non-negative number"},
      {"version 1\nm\n1 0 0 3 2 0 3 inf\n", "s.3dscen:3: expected a number ratio, got 'inf'"},
      {"version 1\nm\n\n0 0 0 3 2 0 3 1\n", "s.3dscen:4: the start (0, 0, 0) is a blocked voxel"},
      {"version 1\nm\n1 0 0 1 1 0 3 1\n", "s.3dscen:3: the goal (1, 1, 0) is a blocked voxel"},
  };
  for (const BadInput& c : cases) {
    const auto scenario = parse_movingai_scenario(c.text, "s.3dscen", grid);
    ASSERT_FALSE(scenario.ok()) << c.text;
    EXPECT_EQ(scenario.error().code, ErrorCode::kInvalidInput);
    EXPECT_TRUE(contains(scenario.error().message, c.message))
        << "got: " << scenario.error().message << "\nwanted: " << c.message;
  }
}

TEST(MovingAiReader, MissingFilesAreIoErrors) {
  const auto map = read_movingai_map("/nonexistent/x.3dmap");
  ASSERT_FALSE(map.ok());
  EXPECT_EQ(map.error().code, ErrorCode::kIo);
  EXPECT_TRUE(contains(map.error().message, "/nonexistent/x.3dmap: cannot open"));
  const auto dir = read_movingai_map(std::filesystem::temp_directory_path().string());
  ASSERT_FALSE(dir.ok());
  EXPECT_EQ(dir.error().code, ErrorCode::kIo);
  const auto scenario = read_movingai_scenario("/nonexistent/x.3dscen", small_map());
  ASSERT_FALSE(scenario.ok());
  EXPECT_EQ(scenario.error().code, ErrorCode::kIo);
}

TEST(MovingAiReader, NeverCrashesOnTruncatedOrRandomInput) {
  // Every prefix of a valid pair of files, random bytes and random byte edits either parse or
  // fail with a located message. (Run under the sanitizer build to catch silent faults too.)
  const std::string map = std::string(kMap) + "2 1 1\n0 2 0\n";
  const std::string scenario =
      "version 1\nsmall.3dmap\n1 0 0 3 2 0 3.41421356 1.000\n"
      "0 2 1 2 0 0 3.0 1.5\n";
  const VoxelGrid grid = small_map();
  int map_errors = 0, scenario_errors = 0;
  for (std::size_t n = 0; n <= map.size(); ++n) {
    const auto parsed = parse_movingai_map(map.substr(0, n), "t.3dmap");
    if (!parsed.ok()) {
      ++map_errors;
      EXPECT_TRUE(contains(parsed.error().message, "t.3dmap:"));
    }
  }
  for (std::size_t n = 0; n <= scenario.size(); ++n) {
    const auto parsed = parse_movingai_scenario(scenario.substr(0, n), "t.3dscen", grid);
    if (!parsed.ok()) {
      ++scenario_errors;
      EXPECT_TRUE(contains(parsed.error().message, "t.3dscen:"));
    }
  }
  EXPECT_GT(map_errors, 5);
  EXPECT_GT(scenario_errors, 20);

  std::mt19937_64 rng(3);
  std::uniform_int_distribution<int> byte(0, 255);
  for (int trial = 0; trial < 2000; ++trial) {
    std::string noise(std::size_t(byte(rng)), '\0');
    for (char& c : noise) c = char(byte(rng));
    std::string edited_map = map, edited_scenario = scenario;
    for (int e = 0; e < 3; ++e) {
      edited_map[std::size_t(byte(rng)) % edited_map.size()] = char(byte(rng));
      edited_scenario[std::size_t(byte(rng)) % edited_scenario.size()] = char(byte(rng));
    }
    for (const std::string& text : {noise, edited_map, std::string("voxel 4 3 2\n") + noise}) {
      const auto parsed = parse_movingai_map(text, "r.3dmap");
      if (!parsed.ok()) {
        EXPECT_TRUE(contains(parsed.error().message, "r.3dmap:"));
      }
    }
    for (const std::string& text :
         {noise, edited_scenario, std::string("version 1\nm\n") + noise}) {
      const auto parsed = parse_movingai_scenario(text, "r.3dscen", grid);
      if (!parsed.ok()) {
        EXPECT_TRUE(contains(parsed.error().message, "r.3dscen:"));
      }
    }
  }
}

}  // namespace
}  // namespace corridor::baseline
