// Issue 12, "what it must show": random finite and extreme values of every physical parameter,
// inside, on and just outside the documented ranges (docs/formats.md, "Parameter ranges"). Each
// scenario is either refused with one clear message, or it plans to a result whose every number
// is finite, whose plan file re-reads with corridor's own reader (and writes the same bytes
// again), and whose paths re-evaluate from scratch as valid (no NaN ever passing a safety test).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "corridor/io/plan_io.h"
#include "corridor/io/scenario.h"
#include "corridor/pipeline/planning_session.h"
#include "corridor/search/path_evaluation.h"

namespace corridor {
namespace {

// How much slower this build runs than a Release build: `make test-sanitize` builds with
// AddressSanitizer at -O1 (gcc defines __SANITIZE_ADDRESS__ then).
#if defined(__SANITIZE_ADDRESS__)
constexpr double kSlowdown = 10.0;
#else
constexpr double kSlowdown = 1.0;
#endif

// One parameter: where it goes in the YAML and its documented range.
struct Parameter {
  const char* section;  // "" for a map key
  const char* key;
  double lo, hi;
  bool lo_open;
  int count;  // 1 for a number, 3 for a vector
};

const std::vector<Parameter> kParameters = {
    {"vehicle", "speed", 0.01, 1000, false, 1},
    {"vehicle", "safety_distance", 0.001, 1e4, false, 3},
    {"noise", "accel_std", 1e-6, 1000, false, 1},
    {"noise", "gps_std", 1e-6, 1e4, false, 6},
    {"noise", "optical_flow_std", 1e-6, 1e4, false, 3},
    {"noise", "landmark_std", 1e-6, 1e4, false, 1},
    {"noise", "range_std", 1e-6, 1e4, false, 1},
    {"noise", "bias_walk_std", 0, 1000, false, 1},
    {"guidance", "kp", 1e-6, 1e4, false, 1},
    {"guidance", "process_std", 0, 1000, false, 1},
    {"filter", "substep_s", 0.001, 10, false, 1},
    {"filter", "initial_bias_std", 0, 1000, false, 1},
    {"availability", "wall_range", 0, 1000, true, 1},
};

std::string number(double v) {
  char text[40];
  std::snprintf(text, sizeof text, "%.17g", v);
  return text;
}

// A value for `p`: log-uniform inside, a bound, just outside, or something absurd.
double draw(const Parameter& p, std::mt19937_64& rng, bool& inside) {
  std::uniform_int_distribution<int> kind(0, 5);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double lo = p.lo > 0 ? p.lo : 1e-9;
  switch (kind(rng)) {
    case 0:
    case 1: {
      inside = true;
      return std::exp(std::log(lo) + unit(rng) * (std::log(p.hi) - std::log(lo)));
    }
    case 2:
      inside = !p.lo_open;
      return p.lo;
    case 3:
      inside = true;
      return p.hi;
    case 4:
      inside = false;
      return unit(rng) < 0.5 ? std::nextafter(p.hi, 1e308) * (1 + 1e-12)
                             : (p.lo > 0 ? p.lo * (1 - 1e-9) : -1e-300);
    default: {
      inside = false;
      const double absurd[] = {1e155, 1e300, 1.7976931348623157e308, -1.0, 1e-300};
      return absurd[std::uniform_int_distribution<int>(0, 4)(rng)];
    }
  }
}

std::string scenario_text(const std::vector<std::pair<const Parameter*, double>>& values) {
  // A small open map without terrain where the defaults below plan: drawn values replace them.
  std::string text =
      "name: property\n"
      "map: {origin: [0, 0, 0], resolution: [2, 2, 2], size: [12, 8, 6]}\n"
      "terrain: none\n"
      "obstacles:\n"
      "  - box: {min: [9, -1, -1], max: [13, 9, 7]}\n"
      "landmarks: [[4, 6, 0], [18, 6, 0]]\n"
      "start: [2, 4, 4]\n"
      "goal: [20, 10, 8]\n";
  const std::vector<std::pair<std::string, std::string>> defaults = {
      {"vehicle.safety_distance", "[1, 1, 1]"},
      {"vehicle.initial_std", "{position: [0.1, 0.1, 0.1], velocity: [0.05, 0.05, 0.05]}"},
      {"filter.bias_state", "true"}};
  for (const char* section : {"vehicle", "noise", "guidance", "filter", "availability"}) {
    std::string body;
    const auto add = [&](const std::string& key, const std::string& value) {
      body += (body.empty() ? "" : ", ") + key + ": " + value;
    };
    for (const auto& [key, value] : defaults) {
      if (key.rfind(std::string(section) + ".", 0) != 0) continue;
      const std::string name = key.substr(key.find('.') + 1);
      bool drawn = false;
      for (const auto& [p, v] : values)
        drawn = drawn || (p->section == std::string(section) && name == p->key);
      if (!drawn) add(name, value);
    }
    for (const auto& [p, v] : values) {
      if (std::string(p->section) != section) continue;
      std::string value;
      if (p->count == 1) {
        value = number(v);
      } else {
        value = "[";
        for (int i = 0; i < p->count; ++i) value += (i ? ", " : "") + number(v);
        value += "]";
      }
      add(p->key, value);
    }
    if (!body.empty()) text += std::string(section) + ": {" + body + "}\n";
  }
  return text;
}

void expect_finite(const PlanPath& path, const std::string& what) {
  EXPECT_TRUE(std::isfinite(path.cost_m3)) << what;
  EXPECT_TRUE(std::isfinite(path.length_m)) << what;
  for (const PlanNode& n : path.nodes) {
    EXPECT_TRUE(n.position.allFinite() && std::isfinite(n.t_s)) << what;
    EXPECT_TRUE(n.P.allFinite()) << what;
    EXPECT_TRUE(n.E.allFinite()) << what;
  }
}

TEST(ParameterRangesProperty, EveryScenarioIsRefusedClearlyOrPlansToFiniteRereadablePlans) {
  std::mt19937_64 rng(20261217);
  int refused = 0, planned = 0, found = 0;
  for (int trial = 0; trial < 120; ++trial) {
    // Two to four parameters changed at once.
    std::vector<std::pair<const Parameter*, double>> values;
    bool all_inside = true;
    const int changed = std::uniform_int_distribution<int>(2, 4)(rng);
    for (int c = 0; c < changed; ++c) {
      const Parameter& p =
          kParameters[std::uniform_int_distribution<std::size_t>(0, kParameters.size() - 1)(rng)];
      bool inside = true;
      const double v = draw(p, rng, inside);
      bool repeated = false;
      for (const auto& [q, _] : values) repeated = repeated || q == &p;
      if (repeated) continue;
      all_inside = all_inside && inside;
      values.emplace_back(&p, v);
    }
    const std::string text = scenario_text(values);
    const std::string what = "trial " + std::to_string(trial) + ":\n" + text;
    const Result<Scenario> scenario = parse_scenario(text, "property.yaml");
    if (!scenario) {
      ++refused;
      const std::string& message = scenario.error().message;
      EXPECT_EQ(scenario.error().code, ErrorCode::kInvalidInput) << what << message;
      EXPECT_EQ(message.find('\n'), std::string::npos) << what << message;
      EXPECT_EQ(message.rfind("property.yaml:", 0), 0u) << what << message;
      // A value outside its range is always refused; one inside only for a reason that spans
      // keys (an unstable gain at the sub-step, too many sub-steps per edge).
      if (all_inside) {
        EXPECT_TRUE(message.find("unstable") != std::string::npos ||
                    message.find("sub-steps") != std::string::npos)
            << what << message;
      }
      continue;
    }
    EXPECT_TRUE(all_inside) << what << "accepted a value outside its documented range";
    ++planned;
    const PlanningSession session(*scenario);
    PlannerOptions options;
    options.modes = ModeSet::all();
    options.max_expansions = 3000;
    // Slow vehicles make every edge thousands of sub-steps; the limit scales with the build's
    // speed so that the same draws are found under the sanitizers (about 10 times slower).
    options.time_limit_s = 0.5 * kSlowdown;
    const Plan plan = session.plan(options);
    found += plan.status == PlanStatus::kFound ? 1 : 0;
    expect_finite(plan.raw, what);
    expect_finite(plan.smoothed, what);
    const std::string json = plan_to_json(plan);
    const Result<Plan> reread = parse_plan(json, "property.json");
    ASSERT_TRUE(reread.ok()) << what << reread.error().message;
    EXPECT_EQ(plan_to_json(*reread), json) << what;
    if (plan.status == PlanStatus::kFound) {
      for (const PlanPath* path : {&plan.raw, &plan.smoothed}) {
        const PathEvaluation again =
            evaluate_path(session.context(), steps_of(*path), options.execution_model);
        EXPECT_TRUE(again.valid) << what << again.problem;
        expect_finite(again.path, what);
      }
    }
  }
  // The draws cover both outcomes (fixed seed: these are exact for this generator).
  EXPECT_GT(refused, 20);
  EXPECT_GT(planned, 10);
  EXPECT_GT(found, 5);
  std::printf("refused %d, planned %d, found %d\n", refused, planned, found);
}

}  // namespace
}  // namespace corridor
