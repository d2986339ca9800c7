#include "corridor/simulation/simulated_guidance.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "corridor/core/mode_descriptor.h"
#include "corridor/core/wall.h"
#include "corridor/pipeline/planning_session.h"
#include "corridor/simulation/flight.h"
#include "corridor/simulation/simulator.h"
#include "support/scenarios.h"

// The simulated guidance loops (simulation/simulated_guidance.h): the paper's two laws against
// hand-computed commands, the contract every registered mode keeps (no line of a mode's own),
// and the simulator's refusal of a leg its mode cannot fly.

namespace corridor {
namespace {

GuidanceParams gains() {
  GuidanceParams g;
  g.kp = 0.4;
  g.kd = 0.9;
  g.range_std = 0.0;
  return g;
}

constexpr std::array<double, 3> kNoFlowNoise{0.0, 0.0, 0.0};

std::unique_ptr<GuidanceLaw> prepared(GuidanceMode mode, const GuidanceParams& params,
                                      const std::array<double, 3>& flow_std,
                                      const GuidanceLeg& leg) {
  Result<std::unique_ptr<GuidanceLaw>> law =
      make_simulated_guidance(mode, params, flow_std)->prepare(leg);
  EXPECT_TRUE(law.ok()) << (law.ok() ? "" : law.error().message);
  return law.ok() ? std::move(*law) : nullptr;
}

TEST(SimulatedWaypoint, CommandsThePdLawOnTheEstimate) {
  GuidanceLeg leg;
  leg.from = Vec3(0, 0, 3);
  leg.to = Vec3(0, 10, 3);
  leg.reference_velocity = Vec3(0, 3.5, 0);
  const auto law = prepared(GuidanceMode::kWaypoint, gains(), kNoFlowNoise, leg);
  ASSERT_NE(law, nullptr);
  GuidanceSubStep step;
  step.reference_position = Vec3(0, 4, 3);
  step.estimate << 1.0, 4.0, 3.0, 0.0, 4.0, 0.0;  // 1 m off in x, 0.5 m/s fast
  step.truth << 9.0, 9.0, 9.0, 9.0, 9.0, 9.0;     // not read
  RunRandom random(1, 0);
  const Vec3 a = law->command(step, random);
  EXPECT_NEAR(a.x(), -0.4, 1e-15);
  EXPECT_NEAR(a.y(), -0.9 * 0.5, 1e-15);
  EXPECT_NEAR(a.z(), 0.0, 1e-15);
}

// A wall whose face is the plane x = 0 (outward normal +x), followed at 5 m along +y.
TEST(SimulatedWallFollowing, PushesBackToTheReferenceDistanceFromTheTrueState) {
  GuidanceLeg leg;
  leg.from = Vec3(5, 0, 3);
  leg.to = Vec3(5, 10, 3);
  leg.reference_velocity = Vec3(0, 3.5, 0);
  const GuidanceReference reference = to_reference(Wall{Vec3::UnitX(), 5.0, Vec3(0, 10, 3)});
  leg.reference = &reference;
  const auto law = prepared(GuidanceMode::kWallFollowing, gains(), kNoFlowNoise, leg);
  ASSERT_NE(law, nullptr);
  GuidanceSubStep step;
  step.reference_position = Vec3(5, 4, 3);
  step.estimate << -50.0, 0.0, 0.0, 0.0, 0.0, 0.0;  // not read
  // On the reference at the right speed: no command.
  step.truth << 5.0, 4.0, 3.0, 0.0, 3.5, 0.0;
  RunRandom random(1, 0);
  Vec3 a = law->command(step, random);
  EXPECT_NEAR(a.norm(), 0.0, 1e-12);
  // 1 m too far from the wall, at the right velocity: -kp along the normal, back toward it.
  step.truth << 6.0, 4.0, 3.0, 0.0, 3.5, 0.0;
  a = law->command(step, random);
  EXPECT_NEAR(a.x(), -0.4, 1e-12);
  EXPECT_NEAR(a.y(), 0.0, 1e-12);
  EXPECT_NEAR(a.z(), 0.0, 1e-12);
  // At the right distance, 1 m/s fast along the wall: the flow reads it, -kd per m/s.
  step.truth << 5.0, 4.0, 3.0, 0.0, 4.5, 0.0;
  a = law->command(step, random);
  EXPECT_NEAR(a.y(), -0.9, 1e-12);
  EXPECT_NEAR(a.x(), 0.0, 1e-12);
}

TEST(SimulatedWallFollowing, RefusesAWallAtNoDistance) {
  GuidanceLeg leg;
  leg.to = Vec3(5, 10, 3);
  const GuidanceReference reference = to_reference(Wall{Vec3::UnitX(), 0.0, Vec3::Zero()});
  leg.reference = &reference;
  const auto law =
      make_simulated_guidance(GuidanceMode::kWallFollowing, gains(), kNoFlowNoise)->prepare(leg);
  ASSERT_FALSE(law.ok());
  EXPECT_NE(law.error().message.find("distance"), std::string::npos) << law.error().message;
}

// A field with a building on its +y side (y from 30 m), faces within wall-following range of the
// free nodes below it.
const PlanningSession& walled_session() {
  static const PlanningSession session([] {
    Scenario s = testing::empty_scenario({31, 21, 6}, Vec3(2, 2, 3));
    s.modes = ModeSet::all();
    s.boxes.push_back({Vec3(0, 30, 0), Vec3(60, 40, 15), Label::kBuilding});
    s.start = Vec3(10, 10, 6);
    s.goal = Vec3(40, 10, 6);
    return s;
  }());
  return session;
}

// Every registered mode, on an edge its availability hook offers: a law is prepared, its commands
// are finite, and it draws the same count of normals whatever the state (simulated_guidance.h:
// the run's stream stays aligned), checked by the next draw of two streams fed different states.
TEST(SimulatedGuidanceRegistry, EveryModeKeepsTheContract) {
  const PlanningSession& session = walled_session();
  const LatticeGeometry& g = session.map().geometry();
  const Scenario& scenario = session.scenario();
  for (int m = 0; m < kGuidanceModeCount; ++m) {
    const GuidanceMode mode = GuidanceMode(m);
    const std::string name(to_string(mode));
    // The first edge along +x into a free node where the mode can be flown.
    std::optional<GuidanceReference> reference;
    NodeIndex end{};
    for (int j = 0; j < g.size.j && !reference; ++j) {
      for (int i = 1; i < g.size.i && !reference; ++i) {
        end = NodeIndex{i, j, 3};
        if (session.map().occupied(g.id(end))) continue;
        reference = session.availability().edge_reference(mode, g.id(end), Vec3::UnitX());
      }
    }
    ASSERT_TRUE(reference.has_value()) << name << ": no edge of the test map offers the mode";
    GuidanceLeg leg;
    leg.to = g.position(end);
    leg.from = leg.to - Vec3(2, 0, 0);
    leg.reference_velocity = Vec3(scenario.vehicle.speed, 0, 0);
    leg.reference = descriptor(mode).needs_edge_reference ? &*reference : nullptr;
    const auto law = prepared(mode, scenario.guidance, scenario.navigation.optical_flow_std, leg);
    ASSERT_NE(law, nullptr) << name;

    GuidanceSubStep nominal;
    nominal.reference_position = leg.from;
    nominal.truth << leg.from, leg.reference_velocity;
    nominal.estimate = nominal.truth;
    GuidanceSubStep off = nominal;
    off.truth.head<3>() += Vec3(0.7, -1.3, 0.4);
    off.truth.tail<3>() += Vec3(-0.2, 0.5, 0.1);
    off.estimate.head<3>() += Vec3(-0.9, 0.2, -0.3);
    RunRandom a(7, 3);
    RunRandom b(7, 3);
    for (int i = 0; i < 5; ++i) {
      const Vec3 ca = law->command(nominal, a);
      const Vec3 cb = law->command(off, b);
      EXPECT_TRUE(ca.allFinite() && cb.allFinite()) << name;
    }
    EXPECT_EQ(a.normal(), b.normal()) << name << " draws a state-dependent count of normals";
  }
}

// The simulator refuses a leg of a mode that needs a reference and has none, naming the leg and
// what is missing (the descriptor's words), before any run.
TEST(SimulatedGuidanceRegistry, ALegWithoutItsReferenceIsRefused) {
  const PlanningSession& session = walled_session();
  std::vector<PathStep> steps;
  for (int i = 5; i <= 7; ++i) {
    steps.push_back({NodeIndex{i, 9, 3}, NavigationMode::kGps, GuidanceMode::kWaypoint});
  }
  Result<Flight> flight = flight_from_steps(session, steps, "test");
  ASSERT_TRUE(flight.ok()) << flight.error().message;
  for (int m = 0; m < kGuidanceModeCount; ++m) {
    const GuidanceModeDescriptor& d = descriptor(GuidanceMode(m));
    if (!d.needs_edge_reference) continue;
    Flight broken = *flight;
    broken.legs[1].guidance = GuidanceMode(m);
    broken.legs[1].reference.reset();
    SimulationOptions options;
    options.runs = 2;
    const Result<MonteCarloResult> mc = simulate_flight(session.context(), broken, options);
    ASSERT_FALSE(mc.ok());
    EXPECT_EQ(mc.error().message, "leg 1 flies " + std::string(d.label) + " but has " +
                                      std::string(d.unavailable_text));
  }
}

}  // namespace
}  // namespace corridor
