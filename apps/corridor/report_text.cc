#include "report_text.h"

#include <algorithm>

namespace corridor::app {

std::string describe_modes(const ModeSet& modes) {
  std::string text;
  for (int m = 0; m < kNavigationModeCount; ++m) {
    if (!modes.has(NavigationMode(m))) continue;
    if (!text.empty()) text += ", ";
    text += to_string(NavigationMode(m));
  }
  text += "; ";
  bool first = true;
  for (int m = 0; m < kGuidanceModeCount; ++m) {
    if (!modes.has(GuidanceMode(m))) continue;
    if (!first) text += ", ";
    text += to_string(GuidanceMode(m));
    first = false;
  }
  return text;
}

void print_availability_table(const PlanningSession& session, std::FILE* out) {
  const OccupancyMap& map = session.map();
  const AvailabilityMaps& av = session.availability();
  const LatticeGeometry& g = map.geometry();
  // A column per paper mode and per extension the vehicle has, as wide as its heading.
  struct Column {
    NavigationMode mode;
    std::string heading;
    int width;
  };
  std::vector<Column> columns;
  for (int m = 0; m < kNavigationModeCount; ++m) {
    const auto mode = NavigationMode(m);
    if (m >= kPaperNavigationModeCount && !session.scenario().modes.has(mode)) continue;
    std::string heading(mode == NavigationMode::kOpticalFlow ? "oflow" : to_string(mode));
    const int width = std::max(6, int(heading.size()));
    columns.push_back({mode, std::move(heading), width});
  }
  std::fprintf(out, "availability per layer (%% of free nodes)\n");
  std::fprintf(out, "  %3s %7s %8s", "k", "z m", "free");
  for (const Column& c : columns) std::fprintf(out, " %*s", c.width, c.heading.c_str());
  std::fprintf(out, " %6s\n", "wall");
  for (int k = 0; k < g.size.k; ++k) {
    std::size_t free = 0;
    for (int j = 0; j < g.size.j; ++j) {
      for (int i = 0; i < g.size.i; ++i) free += map.occupied(NodeIndex{i, j, k}) ? 0 : 1;
    }
    std::fprintf(out, "  %3d %7.1f %8zu", k, g.origin.z() + k * g.resolution.z(), free);
    for (const Column& c : columns) {
      if (free == 0) {
        std::fprintf(out, " %*s", c.width, "-");
      } else {
        std::fprintf(out, " %*.1f", c.width, 100.0 * av.layer_share(k, c.mode, map));
      }
    }
    if (free == 0) {
      std::fprintf(out, " %6s\n", "-");
    } else {
      std::fprintf(out, " %6.1f\n", 100.0 * av.layer_share_wall(k, map));
    }
  }
}

std::vector<ScheduleEntry> mode_schedule(const PlanPath& path) {
  std::vector<ScheduleEntry> schedule;
  double s = 0.0;
  for (std::size_t n = 1; n < path.nodes.size(); ++n) {
    const PlanNode& node = path.nodes[n];
    const double length = (node.position - path.nodes[n - 1].position).norm();
    const NavigationMode nav = node.navigation.value_or(NavigationMode::kIns);
    const GuidanceMode guid = node.guidance.value_or(GuidanceMode::kWaypoint);
    if (schedule.empty() || schedule.back().navigation != nav || schedule.back().guidance != guid) {
      schedule.push_back({s, s + length, nav, guid});
    } else {
      schedule.back().to_m = s + length;
    }
    s += length;
  }
  return schedule;
}

void print_plan_summary(const Plan& plan, std::FILE* out) {
  std::fprintf(out, "plan       %s, modes %s, execution model %s\n", plan.scenario.c_str(),
               plan.modes.c_str(), std::string(to_string(plan.execution_model)).c_str());
  std::fprintf(out, "status     %s\n", std::string(to_string(plan.status)).c_str());
  if (!plan.message.empty()) std::fprintf(out, "reason     %s\n", plan.message.c_str());
  if (plan.status == PlanStatus::kFound) {
    std::fprintf(out, "cost       %.1f m^3 (raw path %.1f m^3)\n", plan.smoothed.cost_m3,
                 plan.raw.cost_m3);
    std::fprintf(out, "length     %.1f m (raw %.1f m), flight time %.1f s, %zu waypoints\n",
                 plan.smoothed.length_m, plan.raw.length_m, plan.smoothed.flight_time_s(),
                 plan.smoothed.nodes.size());
    std::fprintf(out, "schedule   (smoothed path, metres along it)\n");
    for (const ScheduleEntry& e : mode_schedule(plan.smoothed)) {
      std::fprintf(out, "  %7.1f - %7.1f m  %-13s %s\n", e.from_m, e.to_m,
                   std::string(to_string(e.navigation)).c_str(),
                   std::string(to_string(e.guidance)).c_str());
    }
  } else if (!plan.raw.empty()) {
    std::fprintf(out, "partial    %zu nodes, %.1f m toward the goal (raw path in the plan file)\n",
                 plan.raw.nodes.size(), plan.raw.length_m);
  }
  std::fprintf(out,
               "search     %llu expanded, %llu generated, %llu edges evaluated, %.1f ms, "
               "peak %.1f MiB\n",
               static_cast<unsigned long long>(plan.stats.expanded),
               static_cast<unsigned long long>(plan.stats.generated),
               static_cast<unsigned long long>(plan.stats.edges_evaluated), plan.stats.time_ms,
               double(plan.stats.peak_bytes) / (1024.0 * 1024.0));
  if (plan.stats.search != "single") {
    std::fprintf(out, "labels     %llu stored (%s search), at most %llu at one state\n",
                 static_cast<unsigned long long>(plan.stats.labels), plan.stats.search.c_str(),
                 static_cast<unsigned long long>(plan.stats.max_labels_per_state));
  }
  if (plan.stats.risk_limit) {
    if (plan.stats.risk_bound) {
      std::fprintf(out, "risk       collision probability <= %.3g (limit %.3g, docs/risk.md)\n",
                   *plan.stats.risk_bound, *plan.stats.risk_limit);
    } else {
      std::fprintf(out, "risk       limit %.3g\n", *plan.stats.risk_limit);
    }
  }
}

}  // namespace corridor::app
