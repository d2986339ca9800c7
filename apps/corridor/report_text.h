// Text a person reads on the terminal: mode lists, availability tables, plan summaries.
#pragma once

#include <cstdio>
#include <string>
#include <vector>

#include "corridor/core/modes.h"
#include "corridor/pipeline/planning_session.h"
#include "corridor/search/plan.h"

namespace corridor::app {

std::string describe_modes(const ModeSet& modes);

// Per altitude layer: free nodes and the share of them where each mode is available.
void print_availability_table(const PlanningSession& session, std::FILE* out);

// A stretch of a path flown with one pair of modes.
struct ScheduleEntry {
  double from_m = 0.0;
  double to_m = 0.0;
  NavigationMode navigation = NavigationMode::kIns;
  GuidanceMode guidance = GuidanceMode::kWaypoint;
};
std::vector<ScheduleEntry> mode_schedule(const PlanPath& path);

void print_plan_summary(const Plan& plan, std::FILE* out);

}  // namespace corridor::app
