// The benchmark's side by side of the single-label and the Pareto search (issue 17): every run
// planned with both, the Pareto plans written next to the others, the report's findings checked
// against plans made independently, and a broken nesting reported as broken.
#include "corridor/report/benchmark.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <tuple>

#include "corridor/io/scenario.h"
#include "corridor/pipeline/planning_session.h"
#include "corridor/report/benchmark_report.h"

namespace corridor {
namespace {

// A 12 m block on the line from start to goal, too tall to fly over under the 21 m ceiling with
// S's 6 m: every mode set goes round an end. Small enough for each search to take a fraction
// of a second, and a case where the single-label search breaks the nesting (its TEST4 raw path
// costs more than TEST1's: a cheaper but more uncertain label takes a state first) and the
// Pareto search does not.
constexpr const char* kSlotScenario = R"(name: slot
map:
  origin: [-22, -10, 0]
  resolution: [2, 2, 3]
  size: [23, 23, 8]
terrain:
  elevation: 0
obstacles:
  - box: {min: [-6, 14, 0], max: [6, 18, 12]}
    label: building
landmarks:
  - [0, 6, 0]
start: [0, 0, 12]
goal: [0, 30, 12]
)";

class ParetoComparison : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ =
        std::filesystem::temp_directory_path() / ("corridor-bench-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
    file_ = (dir_ / "slot.yaml").string();
    std::ofstream(file_) << kSlotScenario;
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  BenchmarkOptions options() const {
    BenchmarkOptions o;
    o.scenarios = {file_};
    for (const char* m : {"TEST1", "TEST2", "TEST3", "TEST4"}) {
      o.mode_sets.push_back(*parse_mode_set(m));
    }
    o.execution_models = {ExecutionModelKind::kJoint};
    o.compare_pareto = {file_};
    return o;
  }

  std::filesystem::path dir_;
  std::string file_;
};

const Finding* find(const std::vector<Finding>& findings, ClaimKind kind) {
  const auto f = std::find_if(findings.begin(), findings.end(),
                              [&](const Finding& x) { return x.kind == kind; });
  return f == findings.end() ? nullptr : &*f;
}

TEST_F(ParetoComparison, EveryRunIsPlannedWithBothSearchesAndTheFindingsFollowThePlans) {
  BenchmarkOptions o = options();
  o.output_dir = (dir_ / "out").string();
  o.jobs = 2;
  const Result<BenchmarkResult> result = run_benchmark(o);
  ASSERT_TRUE(result) << result.error().message;
  ASSERT_EQ(result->rows.size(), 4u);

  // A Pareto plan made again outside the benchmark has the same costs to the bit.
  const PlanningSession session(load_scenario(file_).value());
  for (const BenchmarkRow& row : result->rows) {
    SCOPED_TRACE(row.modes);
    ASSERT_TRUE(row.pareto);
    EXPECT_EQ(row.plan.stats.search, "single");
    EXPECT_EQ(row.pareto->stats.search, "pareto");
    ASSERT_EQ(row.plan.status, PlanStatus::kFound);
    ASSERT_EQ(row.pareto->status, PlanStatus::kFound);
    PlannerOptions alone;
    alone.modes = *parse_mode_set(row.modes);
    alone.execution_model = ExecutionModelKind::kJoint;
    alone.search = SearchKind::kPareto;
    if (row.modes == "TEST2") {  // one of them, to keep the test quick
      const Plan direct = session.plan(alone);
      EXPECT_EQ(direct.raw.cost_m3, row.pareto->raw.cost_m3);
      EXPECT_EQ(direct.smoothed.cost_m3, row.pareto->smoothed.cost_m3);
      EXPECT_EQ(direct.stats.labels, row.pareto->stats.labels);
    }
    EXPECT_LE(row.pareto->raw.cost_m3, row.plan.raw.cost_m3 * (1.0 + 1e-9));
    EXPECT_GE(row.pareto->stats.max_labels_per_state, 1u);
    EXPECT_LE(row.pareto->stats.max_labels_per_state, alone.pareto_max_labels);
    // Both plan files, each saying which search made it.
    for (const std::string& file : {row.plan_file, row.pareto_plan_file}) {
      std::ifstream in(file);
      ASSERT_TRUE(in) << file;
      const std::string text((std::istreambuf_iterator<char>(in)), {});
      const bool pareto_file = file == row.pareto_plan_file;
      EXPECT_EQ(text.find("\"pareto\"") != std::string::npos, pareto_file) << file;
    }
    EXPECT_NE(row.plan_file, row.pareto_plan_file);
  }

  const std::vector<Finding> findings = check_findings(*result);
  const Finding* nested = find(findings, ClaimKind::kParetoNested);
  const Finding* no_costlier = find(findings, ClaimKind::kParetoNoCostlier);
  ASSERT_TRUE(nested && no_costlier);
  const auto pareto_raw = [&](const char* modes) {
    for (const BenchmarkRow& row : result->rows) {
      if (row.modes == modes) return row.pareto->raw.cost_m3;
    }
    return 0.0;
  };
  const double slack = 1.0 + 1e-9;
  const bool nests = pareto_raw("TEST2") <= pareto_raw("TEST1") * slack &&
                     pareto_raw("TEST3") <= pareto_raw("TEST1") * slack &&
                     pareto_raw("TEST4") <= pareto_raw("TEST2") * slack &&
                     pareto_raw("TEST4") <= pareto_raw("TEST3") * slack;
  EXPECT_EQ(nested->holds, nests) << nested->evidence;
  EXPECT_TRUE(nested->holds) << nested->evidence;
  EXPECT_TRUE(no_costlier->holds) << no_costlier->evidence;
  // What the comparison is for: here the single-label search's raw TEST4 costs more than its
  // TEST1, which the report's own finding says.
  const Finding* single_nested = find(findings, ClaimKind::kSearchNested);
  ASSERT_TRUE(single_nested);
  EXPECT_FALSE(single_nested->holds) << single_nested->evidence;

  const std::string report = benchmark_report(*result);
  const auto section = report.find("## Single-label against Pareto search");
  ASSERT_NE(section, std::string::npos);
  for (const char* modes : {"TEST1", "TEST2", "TEST3", "TEST4"}) {
    EXPECT_NE(report.find(std::string("| slot | ") + modes + " | joint |", section),
              std::string::npos)
        << modes;
  }
}

TEST_F(ParetoComparison, ABrokenNestingIsReportedAsBroken) {
  // Findings are computed from the rows alone: a Pareto TEST4 costlier than its TEST1 must come
  // out as "does not hold", with the pair named.
  BenchmarkResult result;
  for (const auto& [modes, single, pareto] :
       {std::tuple{"TEST1", 100.0, 90.0}, std::tuple{"TEST4", 95.0, 95.0}}) {
    BenchmarkRow row;
    row.scenario = "made-up";
    row.modes = modes;
    row.plan.status = PlanStatus::kFound;
    row.plan.raw.cost_m3 = single;
    row.pareto = row.plan;
    row.pareto->raw.cost_m3 = pareto;
    result.rows.push_back(row);
  }
  const std::vector<Finding> findings = check_findings(result);
  const Finding* nested = find(findings, ClaimKind::kParetoNested);
  ASSERT_TRUE(nested);
  EXPECT_FALSE(nested->holds);
  EXPECT_NE(nested->evidence.find("TEST4 <= TEST1: 95 vs 90 (**broken**)"), std::string::npos)
      << nested->evidence;
  const Finding* no_costlier = find(findings, ClaimKind::kParetoNoCostlier);
  ASSERT_TRUE(no_costlier);
  EXPECT_TRUE(no_costlier->holds) << no_costlier->evidence;

  result.rows[1].pareto->raw.cost_m3 = 96.0;  // now costlier than its own single-label plan
  const std::vector<Finding> again = check_findings(result);
  const Finding* worse = find(again, ClaimKind::kParetoNoCostlier);
  ASSERT_TRUE(worse);
  EXPECT_FALSE(worse->holds);
}

TEST_F(ParetoComparison, RefusesAScenarioNotBenchmarkedAndAParetoBaseSearch) {
  BenchmarkOptions o = options();
  o.compare_pareto = {(dir_ / "other.yaml").string()};
  Result<BenchmarkResult> result = run_benchmark(o);
  ASSERT_FALSE(result);
  EXPECT_EQ(result.error().code, ErrorCode::kInvalidInput);
  EXPECT_NE(result.error().message.find("other.yaml"), std::string::npos);

  o = options();
  o.planner.search = SearchKind::kPareto;
  result = run_benchmark(o);
  ASSERT_FALSE(result);
  EXPECT_NE(result.error().message.find("single-label"), std::string::npos);
}

}  // namespace
}  // namespace corridor
