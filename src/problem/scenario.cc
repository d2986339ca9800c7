#include "corridor/problem/scenario.h"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string_view>
#include <tuple>

#include "corridor/core/text.h"
#include "corridor/problem/city_map.h"
#include "corridor/problem/parameter_ranges.h"

namespace corridor {
namespace {

// Built with += rather than a chain of operator+: GCC 12 reports a false -Wrestrict on the chain.
std::string format_vec3(const Vec3& v) {
  std::string out = "[";
  out += shortest_number(v.x());
  out += ", ";
  out += shortest_number(v.y());
  out += ", ";
  out += shortest_number(v.z());
  out += "]";
  return out;
}

std::string format_node(const NodeIndex& n) {
  std::string out = "(";
  out += std::to_string(n.i);
  out += ", ";
  out += std::to_string(n.j);
  out += ", ";
  out += std::to_string(n.k);
  out += ")";
  return out;
}

std::string location(const std::string& source, const SourceMark& mark) {
  if (mark.line <= 0) return source + ": ";
  return source + ":" + std::to_string(mark.line) + ":" + std::to_string(mark.column) + ": ";
}

// Labels of the nodes whose coordinate lies in [lo, hi] on axis `a` do not change when the
// interval is cut to one resolution beyond the lattice, and the cut keeps the map's index
// arithmetic within int range for boxes kilometres away.
bool clip_to_lattice(const LatticeGeometry& g, double& lo, double& hi, int a, int size) {
  const double first = g.origin[a] - g.resolution[a];
  const double last = g.origin[a] + size * g.resolution[a];
  lo = std::max(lo, first);
  hi = std::min(hi, last);
  return lo <= hi;
}

// The first refusal of `validate`, as the reader words it: "key '<path>': <what>".
class Checker {
 public:
  explicit Checker(const Scenario& s) : source_(s.source.empty() ? "<scenario>" : s.source) {}

  bool failed() const { return error_.has_value(); }
  Status status() const {
    if (error_) return *error_;
    return Ok{};
  }

  void fail(const std::string& path, const std::string& what, const SourceMark& mark = {},
            ErrorCode code = ErrorCode::kInvalidInput) {
    if (failed()) return;
    error_ = make_error(code, location(source_, mark) + "key '" + path + "': " + what);
  }

  void number(const std::string& path, double v, const ParameterRange& range) {
    if (failed()) return;
    if (!std::isfinite(v)) {
      fail(path, "expected a finite number" + std::string(*range.words ? " " : "") + range.words +
                     ", got " + shortest_number(v));
    } else if (!range.contains(v)) {
      fail(path, "expected " + expected_number_words(range) + ", got " + shortest_number(v));
    }
  }
  template <class Vector>
  void numbers(const std::string& path, const Vector& v, const ParameterRange& range) {
    for (int a = 0; a < int(v.size()); ++a) {
      number(path + "[" + std::to_string(a) + "]", v[a], range);
    }
  }
  void integer(const std::string& path, long long v, long long lo, long long hi) {
    if (failed() || (v >= lo && v <= hi)) return;
    const std::string words =
        hi >= std::numeric_limits<int>::max()
            ? "an integer >= " + std::to_string(lo)
            : "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
    fail(path, "expected " + words + ", got " + std::to_string(v));
  }

 private:
  std::string source_;
  std::optional<Error> error_;
};

template <class Mode>
std::string mode_names(int count) {
  std::string names;
  for (int m = 0; m < count; ++m) names += (m ? ", " : "") + std::string(to_string(Mode(m)));
  return names;
}

void check_text(Checker& c, const Scenario& s) {
  if (s.name.empty()) c.fail("name", "expected a non-empty name");
  // Both are printed and the name names output files: a "\e[2J" or "\0" in them would rewrite
  // a terminal or cut a path. The description may hold line breaks and tabs; the name is one line.
  for (const auto& [key, text, breaks] :
       {std::tuple{"name", &s.name, false}, {"description", &s.description, true}}) {
    const bool allow_breaks = breaks;
    if (std::any_of(text->begin(), text->end(), [&](char ch) {
          return ((unsigned char)(ch) < 0x20 || ch == 0x7f) &&
                 !(allow_breaks && (ch == '\n' || ch == '\t'));
        })) {
      c.fail(key, std::string("expected text without control characters (escape, NUL") +
                      (allow_breaks ? ")" : ", line breaks)") + ", got \"" +
                      escaped_excerpt(*text, 40) + "\"");
    }
  }
}

void check_map(Checker& c, const Scenario& s) {
  const LatticeGeometry& g = s.lattice;
  c.numbers("map.origin", g.origin, ranges::kCoordinate);
  c.numbers("map.resolution", g.resolution, ranges::kResolution);
  const std::array<int, 3> size = {g.size.i, g.size.j, g.size.k};
  for (std::size_t a = 0; a < 3; ++a) {
    c.integer("map.size[" + std::to_string(a) + "]", size[a], 1, std::numeric_limits<int>::max());
  }
  if (c.failed()) return;
  const Vec3 far =
      g.origin + Vec3((g.size.i - 1) * g.resolution.x(), (g.size.j - 1) * g.resolution.y(),
                      (g.size.k - 1) * g.resolution.z());
  if (!far.allFinite()) {
    c.fail("map.size",
           "the map's far corner origin + (size - 1) * resolution is not a finite number");
  }
  if (s.terrain_elevation) c.number("terrain.elevation", *s.terrain_elevation, ranges::kCoordinate);
  for (std::size_t i = 0; i < s.boxes.size() && !c.failed(); ++i) {
    const std::string path = "obstacles[" + std::to_string(i) + "].box.";
    const BoxObstacle& b = s.boxes[i];
    c.numbers(path + "min", b.min, ranges::kCoordinate);
    c.numbers(path + "max", b.max, ranges::kCoordinate);
    for (int a = 0; a < 3 && !c.failed(); ++a) {
      if (b.min[a] > b.max[a]) {
        constexpr std::array<const char*, 3> kAxes = {"x", "y", "z"};
        c.fail(path + "min", std::string("min must not exceed max on any axis, but on ") +
                                 kAxes[std::size_t(a)] + " min = " + shortest_number(b.min[a]) +
                                 " > max = " + shortest_number(b.max[a]));
      }
    }
  }
  for (std::size_t i = 0; i < s.landmarks.size(); ++i) {
    c.numbers("landmarks[" + std::to_string(i) + "]", s.landmarks[i], ranges::kCoordinate);
  }
}

void check_parameters(Checker& c, const Scenario& s) {
  const VehicleParams& v = s.vehicle;
  c.number("vehicle.speed", v.speed, ranges::kSpeed);
  c.numbers("vehicle.safety_distance", v.safety_distance, ranges::kSafetyDistance);
  c.numbers("vehicle.initial_std.position", v.initial_position_std, ranges::kInitialPositionStd);
  c.numbers("vehicle.initial_std.velocity", v.initial_velocity_std, ranges::kInitialVelocityStd);
  if (s.modes.navigation == 0) {
    c.fail("modes.navigation",
           "expected at least one mode (" + mode_names<NavigationMode>(kNavigationModeCount) + ")");
  }
  if (s.modes.guidance == 0) {
    c.fail("modes.guidance",
           "expected at least one mode (" + mode_names<GuidanceMode>(kGuidanceModeCount) + ")");
  }
  const AvailabilityParams& a = s.availability;
  c.number("availability.gps_sky_view_deg", a.gps_sky_view_deg, ranges::kAngleUpTo180);
  c.numbers("availability.camera_fov_deg", a.camera_fov_deg, ranges::kFieldOfView);
  c.number("availability.optical_flow_max_elevation_variance",
           a.optical_flow_max_elevation_variance, ranges::kElevationVariance);
  c.number("availability.wall_range", a.wall_range, ranges::kWallRange);
  c.number("availability.wall_angle_deg", a.wall_angle_deg, ranges::kWallAngle);
  const NavigationParams& n = s.navigation;
  c.number("noise.accel_std", n.accel_std, ranges::kAccelStd);
  c.numbers("noise.gps_std", n.gps_std, ranges::kMeasurementStd);
  c.numbers("noise.optical_flow_std", n.optical_flow_std, ranges::kMeasurementStd);
  c.number("noise.landmark_std", n.landmark_std, ranges::kMeasurementStd);
  c.number("noise.range_std", s.guidance.range_std, ranges::kMeasurementStd);
  c.number("noise.bias_walk_std", n.bias_walk_std, ranges::kProcessStd);
  const GuidanceParams& g = s.guidance;
  c.number("guidance.kp", g.kp, ranges::kGain);
  if (g.kd) c.number("guidance.kd", *g.kd, ranges::kGain);
  c.number("guidance.process_std", g.process_std, ranges::kProcessStd);
  c.number("filter.initial_bias_std", n.initial_bias_std, ranges::kProcessStd);
  c.number("filter.substep_s", n.substep_s, ranges::kSubstep);
  c.integer("filter.gps_period_substeps", n.gps_period_substeps, 1, ranges::kMaxGpsPeriod);
  if (c.failed()) return;
  if (auto what = closed_loop_instability(s)) c.fail(g.kd ? "guidance.kd" : "guidance.kp", *what);
  if (auto what = edge_substep_excess(s)) c.fail("vehicle.speed", *what);
}

}  // namespace

std::string expected_number_words(const ParameterRange& range) {
  return *range.words == '\0' ? "a number" : std::string("a number ") + range.words;
}

std::size_t physical_memory_bytes() {
  const long pages = sysconf(_SC_PHYS_PAGES);
  const long page_size = sysconf(_SC_PAGE_SIZE);
  if (pages <= 0 || page_size <= 0) return 0;
  return std::size_t(pages) * std::size_t(page_size);
}

std::size_t default_max_nodes() {
  const std::size_t memory = physical_memory_bytes();
  if (memory == 0) return 200'000'000;
  return memory / 2 / kApproxBytesPerNode;
}

std::optional<std::string> outside_reason(const LatticeGeometry& g, const Vec3& p) {
  constexpr std::array<const char*, 3> kAxes = {"x", "y", "z"};
  const std::array<int, 3> sizes = {g.size.i, g.size.j, g.size.k};
  const std::array<char, 3> index_names = {'i', 'j', 'k'};
  std::string reason;
  for (int a = 0; a < 3; ++a) {
    const double lo = g.origin[a];
    const double hi = g.origin[a] + (sizes[std::size_t(a)] - 1) * g.resolution[a];
    const double f = std::round((p[a] - lo) / g.resolution[a]);
    if (f >= 0.0 && f <= sizes[std::size_t(a)] - 1) continue;
    const double beyond_m = p[a] < lo ? lo - p[a] : p[a] - hi;
    if (!reason.empty()) reason += "; ";
    reason += std::string(kAxes[std::size_t(a)]) + " = " + shortest_number(p[a]) + " is " +
              readable_number(beyond_m) + " m " + (p[a] < lo ? "below" : "above") +
              " the map's range [" + shortest_number(lo) + ", " + shortest_number(hi) +
              "] (nearest " + index_names[std::size_t(a)] + " would be " + shortest_number(f) +
              ", the lattice has 0.." + std::to_string(sizes[std::size_t(a)] - 1) + ")";
  }
  if (reason.empty()) return std::nullopt;
  return reason;
}

// The guidance laws are stepped with explicit Euler at the filter's sub-step h (docs/model.md
// section 5): per axis e <- [1 h; -h kp, 1 - h kd] e, or with kp = 0 on the axes wall following
// does not servo. Gains or a sub-step for which that step grows the error would make E grow
// without bound (or turn indefinite under the paper model) on any edge.
std::optional<std::string> closed_loop_instability(const Scenario& s) {
  const double h = s.navigation.substep_s;
  const double kp = s.guidance.kp;
  const double kd = s.guidance.derivative_gain();
  // Spectral radius of [1 h; -h kp, 1 - h kd]: trace t, determinant d.
  const double t = 2.0 - h * kd;
  const double d = 1.0 - h * kd + h * h * kp;
  const double discriminant = 0.25 * t * t - d;
  const double radius =
      discriminant < 0.0 ? std::sqrt(d) : std::abs(0.5 * t) + std::sqrt(discriminant);
  const double free_axis = std::abs(1.0 - h * kd);  // the eigenvalue besides 1 when kp = 0
  if (radius < 1.0 && free_axis <= 1.0) return std::nullopt;
  return "the guidance loop is unstable at the filter's sub-step: with kp = " +
         readable_number(kp) + " 1/s^2, kd = " + readable_number(kd) +
         " 1/s and h = " + readable_number(h) + " s one step multiplies the flown error by up to " +
         readable_number(std::max(radius, free_axis)) +
         "; expected kp h < kd and kp h^2 - 2 kd h + 4 > 0 (smaller gains or filter.substep_s)";
}

// The longest lattice edge (the diagonal) in sub-steps, bounded so that a slow vehicle on a
// coarse lattice with a fine step cannot make one edge (or the set-up) take minutes.
std::optional<std::string> edge_substep_excess(const Scenario& s) {
  const double edge_m = s.lattice.resolution.norm();
  const double duration_s = edge_m / s.vehicle.speed;
  const double substeps = std::ceil(duration_s / s.navigation.substep_s);
  if (substeps <= ranges::kMaxSubstepsPerEdge) return std::nullopt;
  return "a diagonal lattice edge of " + readable_number(edge_m) + " m at " +
         readable_number(s.vehicle.speed) + " m/s takes " + readable_number(duration_s) + " s, " +
         readable_number(substeps) + " filter sub-steps of " +
         readable_number(s.navigation.substep_s) + " s (at most " +
         readable_number(ranges::kMaxSubstepsPerEdge) +
         "); expected a higher vehicle.speed, a longer filter.substep_s or a finer map.resolution";
}

Status validate(const Scenario& s) {
  Checker c(s);
  check_text(c, s);
  check_map(c, s);
  for (const auto& [key, p, mark] :
       {std::tuple{"start", s.start, s.start_mark}, std::tuple{"goal", s.goal, s.goal_mark}}) {
    c.numbers(key, p, ranges::kCoordinate);
    if (c.failed()) break;
    if (auto reason = outside_reason(s.lattice, p)) {
      c.fail(key, format_vec3(p) + " is outside the map: " + *reason, mark);
    }
  }
  check_parameters(c, s);
  return c.status();
}

OccupancyMap build_occupancy_map(const Scenario& scenario, bool with_limits,
                                 const StopCondition* stop) {
  const LatticeGeometry& g = scenario.lattice;
  OccupancyMap map = scenario.city ? scenario.city->map : OccupancyMap(g);
  if (scenario.terrain_elevation && !scenario.city) {
    const double z = *scenario.terrain_elevation;
    if (z >= g.origin.z() - g.resolution.z()) {
      apply_flat_terrain(map, z);
    } else {
      // Entirely below the lattice: no node is ground, but heights are still measured from it.
      for (int j = 0; j < g.size.j; ++j) {
        for (int i = 0; i < g.size.i; ++i) map.set_terrain_elevation(i, j, z);
      }
    }
  }
  const std::array<int, 3> sizes = {g.size.i, g.size.j, g.size.k};
  for (BoxObstacle box : scenario.boxes) {
    if (stop_requested(stop, "labelled map (box obstacles)")) return map;
    bool overlaps = true;
    for (int a = 0; a < 3; ++a) {
      overlaps = overlaps && clip_to_lattice(g, box.min[a], box.max[a], a, sizes[std::size_t(a)]);
    }
    if (overlaps) apply_box(map, box);
  }
  if (with_limits) apply_airspace_limits(map, scenario.limits);
  return map;
}

Status check_endpoints(const Scenario& scenario, const OccupancyMap& map) {
  for (const auto& [key, p, mark] : {std::tuple{"start", scenario.start, scenario.start_mark},
                                     std::tuple{"goal", scenario.goal, scenario.goal_mark}}) {
    const std::string where = location(scenario.source, mark) + "key '" + key + "': ";
    const std::optional<NodeIndex> node = map.geometry().nearest(p);
    if (!node) {
      const auto reason = outside_reason(map.geometry(), p);
      return make_error(ErrorCode::kInvalidInput, where + format_vec3(p) + " is outside the map" +
                                                      (reason ? ": " + *reason : std::string()));
    }
    const Label label = map.label(*node);
    if (is_occupied(label)) {
      return make_error(ErrorCode::kNotPosable,
                        where + format_vec3(p) + " snaps to node " + format_node(*node) + " at " +
                            format_vec3(map.geometry().position(*node)) + ", which is occupied (" +
                            std::string(to_string(label)) + ")");
    }
  }
  return Ok{};
}

}  // namespace corridor
