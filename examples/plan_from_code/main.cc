// plan_from_code: builds a scenario in code (no YAML), plans it with a PlanningSession and prints
// the outcome: status, cost, length, flight time and the navigation and guidance mode schedule.
//
// The world: a 120 m x 120 m block with flat ground, two box buildings side by side across the
// direct line from start to goal with a 12 m street between them, and two ground landmarks the
// downward camera can recognise. Every parameter not set here keeps its default (docs/model.md).
#include <cstdio>
#include <string>
#include <utility>

#include "corridor/pipeline/planning_session.h"
#include "corridor/problem/scenario.h"

namespace {

corridor::Scenario two_buildings() {
  corridor::Scenario scenario;
  scenario.name = "two-buildings";
  scenario.source = "<plan_from_code>";
  scenario.lattice.origin = corridor::Vec3(-60.0, -20.0, 0.0);
  scenario.lattice.resolution = corridor::Vec3(3.0, 3.0, 3.0);
  scenario.lattice.size = corridor::NodeIndex{41, 41, 11};  // x, y in [-60, 60] and [-20, 100] m
  scenario.terrain_elevation = 0.0;                         // flat ground: layer k = 0
  scenario.boxes = {
      {corridor::Vec3(-36.0, 30.0, 0.0), corridor::Vec3(-6.0, 54.0, 18.0),
       corridor::Label::kBuilding},
      {corridor::Vec3(6.0, 30.0, 0.0), corridor::Vec3(36.0, 54.0, 18.0),
       corridor::Label::kBuilding},
  };
  scenario.landmarks = {corridor::Vec3(0.0, 20.0, 0.0), corridor::Vec3(-15.0, 70.0, 0.0)};
  scenario.start = corridor::Vec3(0.0, -5.0, 12.0);
  scenario.goal = corridor::Vec3(0.0, 85.0, 12.0);
  return scenario;
}

}  // namespace

int main() {
  corridor::Scenario scenario = two_buildings();
  // A scenario built in code is checked as the file reader checks one: ranges, lattice, gains.
  if (corridor::Status valid = corridor::validate(scenario); !valid) {
    std::fprintf(stderr, "plan_from_code: %s\n", valid.error().message.c_str());
    return 1;
  }
  const corridor::PlanningSession session(std::move(scenario));
  // A start or goal inside a building or outside the lattice: say which, do not plan.
  if (corridor::Status endpoints = corridor::check_endpoints(session.scenario(), session.map());
      !endpoints) {
    std::fprintf(stderr, "plan_from_code: %s\n", endpoints.error().message.c_str());
    return 1;
  }
  corridor::PlannerOptions options;
  options.modes = corridor::parse_mode_set("TEST4").value();
  options.execution_model = corridor::ExecutionModelKind::kJoint;
  const corridor::Plan plan = session.plan(options);

  std::printf("scenario  %s, modes %s, execution model %s\n", plan.scenario.c_str(),
              plan.modes.c_str(), std::string(corridor::to_string(plan.execution_model)).c_str());
  std::printf("status    %s\n", std::string(corridor::to_string(plan.status)).c_str());
  if (plan.status != corridor::PlanStatus::kFound) {
    std::printf("reason    %s\n", plan.message.c_str());
    return 2;
  }
  const corridor::PlanPath& path = plan.smoothed;
  std::printf("cost      %.3f m^3\n", path.cost_m3);
  std::printf("length    %.3f m, flight time %.3f s, %zu waypoints\n", path.length_m,
              path.flight_time_s(), path.nodes.size());
  // The schedule: each stretch flown with one pair of modes, in metres along the path.
  std::printf("schedule\n");
  double along_m = 0.0;
  double stretch_start_m = 0.0;
  for (std::size_t n = 1; n < path.nodes.size(); ++n) {
    const corridor::PlanNode& node = path.nodes[n];
    along_m += (node.position - path.nodes[n - 1].position).norm();
    const bool last = n + 1 == path.nodes.size();
    if (last || path.nodes[n + 1].navigation != node.navigation ||
        path.nodes[n + 1].guidance != node.guidance) {
      std::printf("  %7.1f - %7.1f m  %-13s %s\n", stretch_start_m, along_m,
                  std::string(corridor::to_string(*node.navigation)).c_str(),
                  std::string(corridor::to_string(*node.guidance)).c_str());
      stretch_start_m = along_m;
    }
  }
  return 0;
}
