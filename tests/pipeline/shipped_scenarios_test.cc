// Every scenario the repository ships loads and can be planned from: its start and goal lie in
// the lattice and hold the vehicle with its initial covariance under the safety test. A model
// change that makes a shipped endpoint unposable (session 7's cell-widened test did, to
// scenarios/city-scale/delfshaven-2m.yaml, unnoticed for two sessions) fails here by name.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "corridor/io/scenario.h"
#include "corridor/pipeline/planning_session.h"

namespace corridor {
namespace {

std::vector<std::string> shipped(const std::string& folder) {
  std::vector<std::string> files;
  const std::filesystem::path dir = std::filesystem::path(CORRIDOR_SOURCE_DIR) / folder;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() == ".yaml") files.push_back(entry.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

// One expansion: the search starts only when both endpoints are in the lattice and posable.
void expect_plannable(const std::string& file) {
  SCOPED_TRACE(file);
  auto scenario = load_scenario(file);
  ASSERT_TRUE(scenario) << scenario.error().message;
  const PlanningSession session(std::move(*scenario));
  ASSERT_TRUE(session.setup_status()) << session.setup_status().error().message;
  PlannerOptions options;
  options.max_expansions = 1;
  const Plan plan = session.plan(options);
  EXPECT_NE(plan.reason, PlanReason::kEndpointNotPosable) << plan.message;
  EXPECT_NE(plan.reason, PlanReason::kEndpointOutsideMap) << plan.message;
  EXPECT_NE(plan.status, PlanStatus::kNoPath) << plan.message;
}

TEST(ShippedScenarios, EveryScenarioCanBePlannedFrom) {
  const std::vector<std::string> files = shipped("scenarios");
  ASSERT_GE(files.size(), 9u);
  for (const std::string& file : files) expect_plannable(file);
}

TEST(ShippedScenarios, EveryCityScaleScenarioCanBePlannedFrom) {
  const std::vector<std::string> files = shipped("scenarios/city-scale");
  ASSERT_GE(files.size(), 1u);
  for (const std::string& file : files) expect_plannable(file);
}

}  // namespace
}  // namespace corridor
