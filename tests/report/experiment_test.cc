// What the paper's experiment must show, checked on the suite's scenario files (issue: "checked
// by tests on the scenarios, not by eye"). The checks read the plans directly; they do not use
// the report's own finding code.
#include <gtest/gtest.h>

#include <map>
#include <string>

#include "corridor/io/scenario.h"
#include "corridor/pipeline/planning_session.h"

namespace corridor {
namespace {

std::string scenario_path(const std::string& name) {
  return std::string(CORRIDOR_SOURCE_DIR) + "/scenarios/" + name + ".yaml";
}

class Experiment {
 public:
  explicit Experiment(const std::string& name)
      : session_(std::move(load_scenario(scenario_path(name)).value())) {}

  const Plan& plan(const std::string& modes, ExecutionModelKind model) {
    const std::string key = modes + "/" + std::string(to_string(model));
    auto it = plans_.find(key);
    if (it == plans_.end()) {
      PlannerOptions options;
      options.modes = *parse_mode_set(modes);
      options.execution_model = model;
      it = plans_.emplace(key, session_.plan(options)).first;
    }
    return it->second;
  }
  const PlanningSession& session() const { return session_; }

 private:
  PlanningSession session_;
  std::map<std::string, Plan> plans_;
};

// Metres of the smoothed path flown at the start's layer over nodes without GPS, and of them
// under wall following; sampled every 0.25 m.
struct Exposure {
  double denied_m = 0.0;
  double denied_wall_m = 0.0;
};
Exposure exposure(const PlanningSession& session, const PlanPath& path) {
  Exposure e;
  const LatticeGeometry& g = session.map().geometry();
  const int level = path.nodes.front().index.k;
  for (std::size_t n = 1; n < path.nodes.size(); ++n) {
    const Vec3 a = path.nodes[n - 1].position, b = path.nodes[n].position;
    const int samples = std::max(1, int((b - a).norm() / 0.25));
    for (int s = 0; s < samples; ++s) {
      const auto node = g.nearest(a + ((s + 0.5) / samples) * (b - a));
      if (!node || node->k != level) continue;
      if (session.availability().available(g.id(*node), NavigationMode::kGps)) continue;
      e.denied_m += (b - a).norm() / samples;
      if (path.nodes[n].guidance == GuidanceMode::kWallFollowing) {
        e.denied_wall_m += (b - a).norm() / samples;
      }
    }
  }
  return e;
}

constexpr ExecutionModelKind kModels[] = {ExecutionModelKind::kPaper, ExecutionModelKind::kJoint};

// Cases where the claim is known not to hold, with the reason the report gives. Recorded here
// so that the test fails when they change (fixed, or new ones), instead of being weakened.
struct KnownFinding {
  const char* scenario;
  ExecutionModelKind model;
  bool smoothed;  // the smoothed plans break it (the raw search result holds)
};
constexpr KnownFinding kKnown[] = {
    // Smoothing shortens the all-GPS TEST1 detour more than TEST4's, whose raw path (cheaper)
    // crosses a short optical-flow stretch: see the report's explanation.
    {"wall", ExecutionModelKind::kPaper, true},
    {"wall", ExecutionModelKind::kJoint, true},
};

bool known(const std::string& scenario, ExecutionModelKind model, bool smoothed) {
  for (const KnownFinding& k : kKnown) {
    if (scenario == k.scenario && model == k.model && smoothed == k.smoothed) return true;
  }
  return false;
}

void expect_test4_at_most_test1(const std::string& name, Experiment& x, ExecutionModelKind model) {
  const Plan& t1 = x.plan("TEST1", model);
  const Plan& t4 = x.plan("TEST4", model);
  ASSERT_EQ(t1.status, PlanStatus::kFound) << name << ": " << t1.message;
  ASSERT_EQ(t4.status, PlanStatus::kFound) << name << ": " << t4.message;
  for (const bool smoothed : {false, true}) {
    const double c1 = smoothed ? t1.smoothed.cost_m3 : t1.raw.cost_m3;
    const double c4 = smoothed ? t4.smoothed.cost_m3 : t4.raw.cost_m3;
    const bool holds = c4 <= c1 * (1 + 1e-9);
    EXPECT_EQ(holds, !known(name, model, smoothed))
        << name << " " << to_string(model) << (smoothed ? " smoothed" : " raw") << ": TEST4 " << c4
        << " vs TEST1 " << c1 << " m^3 (update kKnown and the report if this changed)";
  }
}

TEST(Experiment, Test4NeverCostsMoreThanTest1OnTheSmallScenarios) {
  for (const std::string name : {"wall", "gap", "canyon", "field"}) {
    Experiment x(name);
    for (ExecutionModelKind model : kModels) expect_test4_at_most_test1(name, x, model);
  }
}

TEST(Experiment, Test4NeverCostsMoreThanTest1Downtown) {
  Experiment x("downtown");
  expect_test4_at_most_test1("downtown", x, ExecutionModelKind::kJoint);
}

TEST(Experiment, CanyonNeedsWallFollowingAtTheFlightLevel) {
  Experiment x("canyon");
  for (ExecutionModelKind model : kModels) {
    std::map<std::string, double> length;
    for (const std::string modes : {"TEST1", "TEST2", "TEST3", "TEST4"}) {
      const Plan& p = x.plan(modes, model);
      ASSERT_EQ(p.status, PlanStatus::kFound) << modes << ": " << p.message;
      length[modes] = p.smoothed.length_m;
      const Exposure e = exposure(x.session(), p.smoothed);
      if (modes == "TEST1" || modes == "TEST2") {
        EXPECT_LT(e.denied_m, 1.0) << modes << " " << to_string(model);
      } else {
        // The canyon is 60 m long; flying it means most of that at the flight level, following
        // a wall while GPS is denied.
        EXPECT_GT(e.denied_wall_m, 50.0) << modes << " " << to_string(model);
      }
    }
    for (const std::string modes : {"TEST3", "TEST4"}) {
      EXPECT_LT(length[modes], length["TEST1"]) << modes << " " << to_string(model);
      EXPECT_LT(length[modes], length["TEST2"]) << modes << " " << to_string(model);
    }
  }
}

TEST(Experiment, FieldUsesLandmarkNavigation) {
  Experiment x("field");
  for (ExecutionModelKind model : kModels) {
    const Plan& p = x.plan("TEST4", model);
    ASSERT_EQ(p.status, PlanStatus::kFound) << p.message;
    double landmark_m = 0.0;
    for (std::size_t n = 1; n < p.smoothed.nodes.size(); ++n) {
      if (p.smoothed.nodes[n].navigation == NavigationMode::kLandmark) {
        landmark_m += (p.smoothed.nodes[n].position - p.smoothed.nodes[n - 1].position).norm();
      }
    }
    EXPECT_GT(landmark_m, 10.0) << to_string(model);
  }
}

}  // namespace
}  // namespace corridor
