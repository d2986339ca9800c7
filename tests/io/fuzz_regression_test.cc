// Inputs the fuzzers of fuzz/ found (docs/reliability.md), each of which now gets a message
// instead of a hang or a crash; and the fuzzers' seed corpora, which must stay valid files (a
// seed the readers refuse would make the fuzzers start from error paths only).
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <future>
#include <limits>
#include <string>
#include <vector>

#include "corridor/io/plan_io.h"
#include "corridor/io/scenario.h"

namespace corridor {
namespace {

const std::filesystem::path kSourceDir = CORRIDOR_SOURCE_DIR;
const std::filesystem::path kFuzzData = kSourceDir / "tests" / "io" / "data" / "fuzz";

// Runs `read` on another thread and returns its result, or ends the whole test program when it
// takes longer than `limit`: the yaml-cpp hang allocates without bound, so waiting for ctest's
// timeout could exhaust the machine's memory first.
template <class Read>
auto within(std::chrono::seconds limit, const std::string& what, Read read) {
  auto future = std::async(std::launch::async, read);
  if (future.wait_for(limit) == std::future_status::timeout) {
    std::fprintf(stderr, "%s: still running after %lld s: the hang is back\n", what.c_str(),
                 static_cast<long long>(limit.count()));
    std::fflush(stderr);
    std::_Exit(EXIT_FAILURE);
  }
  return future.get();
}

constexpr std::chrono::seconds kLimit{20};

std::vector<std::filesystem::path> files_in(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.is_regular_file()) files.push_back(entry.path());
  }
  return files;
}

// --- Scenario reader: yaml-cpp 0.7's LoadAll looped for ever on a document starting with ','.

struct StallCase {
  std::string text;
  std::string where;  // line:column of the ',' counted by hand
};

TEST(FuzzRegression, CommaStartingADocumentIsASyntaxErrorNotAHang) {
  const std::vector<StallCase> cases = {
      {",", "<fuzz>:1:1:"},
      {" , x", "<fuzz>:1:2:"},
      {"name: a\n---\n,", "<fuzz>:3:1:"},
      {"# comment\n\n  ,\n", "<fuzz>:3:3:"},
  };
  for (const StallCase& c : cases) {
    const Result<Scenario> s =
        within(kLimit, "parse_scenario(\"" + c.text + "\")", [&] {
          return parse_scenario(c.text, "<fuzz>");
        });
    ASSERT_FALSE(s.ok()) << c.text;
    EXPECT_EQ(s.error().code, ErrorCode::kInvalidInput) << c.text;
    EXPECT_EQ(s.error().message.rfind(c.where, 0), 0u) << c.text << ": " << s.error().message;
    EXPECT_NE(s.error().message.find("YAML syntax error"), std::string::npos)
        << s.error().message;
  }
}

TEST(FuzzRegression, ScenarioTimeoutArtifactIsRefusedQuickly) {
  // The fuzzer's own input (a mutated scenarios/downtown.yaml); its stray ',' is at line 7,
  // column 3 (the "  , max:" line).
  const std::string path = (kFuzzData / "scenario-timeout-7dc11c6a.yaml").string();
  const Result<Scenario> s = within(kLimit, path, [&] { return load_scenario(path); });
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().message.rfind(path + ":7:3: YAML syntax error", 0), 0u)
      << s.error().message;
}

TEST(FuzzRegression, StallCheckKeepsMultiDocumentAndFlowBehaviour) {
  // Commas inside flow collections and a second, empty document are not stalls: the first
  // reads, the second is still refused as a second document.
  const std::string good =
      "name: a\nmap: {origin: [0, 0, 0], resolution: [1, 1, 1], size: [3, 3, 3]}\n"
      "start: [0, 0, 1]\ngoal: [2, 2, 1]\n";
  const Result<Scenario> read = parse_scenario(good, "<fuzz>");
  ASSERT_TRUE(read.ok()) << read.error().message;
  EXPECT_EQ(read->lattice.size.i, 3);
  const Result<Scenario> two = parse_scenario(good + "---\n", "<fuzz>");
  ASSERT_FALSE(two.ok());
  EXPECT_NE(two.error().message.find("second YAML document"), std::string::npos)
      << two.error().message;
}

// --- Plan reader: nlohmann-json throws out_of_range, not parse_error, for a number beyond the
// range of a double, and that exception escaped parse_plan (std::terminate).

std::string plan_text(const std::string& cost, const std::string& time_ms) {
  return R"({"format": "corridor-plan/1", "scenario": "s", "modes": "TEST1",
  "execution_model": "paper", "status": "no_path", "cost_m3": )" +
         cost + R"(, "length_m": 0,
  "raw": {"cost_m3": 0, "length_m": 0, "nodes": []},
  "smoothed": {"cost_m3": 0, "length_m": 0, "nodes": []},
  "stats": {"expanded": 0, "generated": 0, "edges_evaluated": 0, "time_ms": )" +
         time_ms + R"(, "peak_bytes": 0}})";
}

TEST(FuzzRegression, NumbersBeyondDoubleAreRefusedNotThrown) {
  ASSERT_TRUE(parse_plan(plan_text("0", "0"), "<fuzz>").ok());
  // DBL_MAX is finite and stays readable; one decade more is not a double.
  const Result<Plan> max = parse_plan(plan_text("0", "1.7976931348623157e308"), "<fuzz>");
  ASSERT_TRUE(max.ok()) << max.error().message;
  EXPECT_EQ(max->stats.time_ms, std::numeric_limits<double>::max());
  for (const auto& [cost, time_ms] : {std::pair{"1e400", "0"}, std::pair{"-1e400", "0"},
                                      std::pair{"0", "1.8e308"}, std::pair{"0", "-2e308"}}) {
    const Result<Plan> plan = parse_plan(plan_text(cost, time_ms), "<fuzz>");
    ASSERT_FALSE(plan.ok()) << cost << " " << time_ms;
    EXPECT_EQ(plan.error().code, ErrorCode::kInvalidInput);
    EXPECT_EQ(plan.error().message.rfind("<fuzz>: not valid JSON: number overflow", 0), 0u)
        << plan.error().message;
  }
}

TEST(FuzzRegression, PlanCrashArtifactIsRefused) {
  // The fuzzer's own input: a seed plan with an entry of a smoothed node's E mutated to
  // "1.179742192e7334375-05".
  const std::string path = (kFuzzData / "plan-crash-4e8d9b81.json").string();
  const Result<Plan> plan = read_plan(path);
  ASSERT_FALSE(plan.ok());
  EXPECT_EQ(plan.error().message,
            path + ": not valid JSON: number overflow parsing '1.179742192e7334375'");
}

// --- The seeds.

TEST(FuzzSeeds, EveryScenarioSeedReads) {
  const auto files = files_in(kSourceDir / "fuzz" / "corpus" / "scenario");
  ASSERT_FALSE(files.empty());
  for (const auto& f : files) {
    const Result<Scenario> s = load_scenario(f.string());
    EXPECT_TRUE(s.ok()) << f << ": " << s.error().message;
  }
}

TEST(FuzzSeeds, EveryPlanSeedReadsAndRoundTrips) {
  const auto files = files_in(kSourceDir / "fuzz" / "corpus" / "plan");
  ASSERT_GE(files.size(), 2u);
  for (const auto& f : files) {
    const Result<Plan> plan = read_plan(f.string());
    ASSERT_TRUE(plan.ok()) << f << ": " << plan.error().message;
    const PlanWriteOptions options{.record_time = true};
    const std::string text = plan_to_json(*plan, options);
    const Result<Plan> again = parse_plan(text, f.string());
    ASSERT_TRUE(again.ok()) << again.error().message;
    EXPECT_EQ(plan_to_json(*again, options), text) << f;
  }
}

}  // namespace
}  // namespace corridor
