// Reads the Monte Carlo trajectories `corridor simulate --json-trajectories N` writes into its
// corridor-sim/1 report, for the viewer.
#include <array>
#include <cmath>
#include <nlohmann/json.hpp>

#include "corridor/core/text.h"
#include "corridor/core/files.h"
#include "corridor/simulation/simulation_report.h"
#include "corridor/view/viewer_page.h"

namespace corridor {
namespace {

using Json = nlohmann::json;

// A report with trajectories is a few MB; beyond this it is not one.
constexpr std::size_t kMaxReportBytes = std::size_t(512) << 20;
// A report nests 5 levels (runs, trajectories, points, coordinates).
constexpr int kMaxReportNesting = 32;

Result<Vec3> read_point(const Json& j, const std::string& where) {
  if (!j.is_array() || j.size() != 3) {
    return make_error(ErrorCode::kInvalidInput, where + ": expected [x, y, z]");
  }
  Vec3 p;
  for (int a = 0; a < 3; ++a) {
    const Json& v = j[std::size_t(a)];
    if (!v.is_number() || !std::isfinite(v.get<double>())) {
      return make_error(ErrorCode::kInvalidInput, where + ": expected finite numbers");
    }
    p[a] = v.get<double>();
  }
  return p;
}

}  // namespace

Result<SimulationTracks> read_simulation_tracks(const std::string& path) {
  // A FIFO or device is refused unread, a file above the cap unread (core/files.h).
  const Result<std::string> read = read_regular_file(path, kMaxReportBytes, "a simulation report");
  if (!read) return read.error();
  const std::string& text = *read;
  // nlohmann-json recurses per level: a nesting bomb is refused before it is parsed.
  if (const std::size_t deep = json_nesting_beyond(text, kMaxReportNesting);
      deep != std::string::npos) {
    return make_error(ErrorCode::kInvalidInput,
                      path + ": nested deeper than " + std::to_string(kMaxReportNesting) +
                          " levels at byte " + std::to_string(deep) + ": not a simulation report");
  }
  const Json j = Json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) {
    return make_error(ErrorCode::kInvalidInput, path + ": not a JSON object");
  }
  const auto format = j.find("format");
  if (format == j.end() || !format->is_string() || *format != kSimulationReportFormat) {
    return make_error(ErrorCode::kInvalidInput, path + ": key 'format': expected \"" +
                                                    std::string(kSimulationReportFormat) + "\"");
  }
  SimulationTracks out;
  const auto scenario = j.find("scenario");
  if (scenario == j.end() || !scenario->is_string()) {
    return make_error(ErrorCode::kInvalidInput, path + ": key 'scenario': expected a string");
  }
  out.scenario = scenario->get<std::string>();
  const auto runs = j.find("runs");
  if (runs == j.end() || !runs->is_number_unsigned()) {
    return make_error(ErrorCode::kInvalidInput, path + ": key 'runs': expected a count");
  }
  out.runs = runs->get<std::size_t>();
  const auto plan = j.find("plan");
  if (plan == j.end() || !plan->is_object()) {
    return make_error(ErrorCode::kInvalidInput, path + ": key 'plan': expected an object");
  }
  const auto collisions = plan->find("collisions");
  const auto rate = plan->find("collision_rate");
  if (collisions == plan->end() || !collisions->is_number_unsigned() || rate == plan->end() ||
      !rate->is_number()) {
    return make_error(ErrorCode::kInvalidInput,
                      path + ": key 'plan.collisions' / 'plan.collision_rate': expected numbers");
  }
  out.collisions = collisions->get<std::size_t>();
  out.collision_rate = rate->get<double>();
  const auto tracks = plan->find("trajectories");
  if (tracks == plan->end()) {
    return make_error(ErrorCode::kInvalidInput,
                      path +
                          ": no key 'plan.trajectories': write the report with `corridor "
                          "simulate ... --json-trajectories N -o REPORT`");
  }
  if (!tracks->is_array()) {
    return make_error(ErrorCode::kInvalidInput,
                      path + ": key 'plan.trajectories': expected a list");
  }
  for (std::size_t t = 0; t < tracks->size(); ++t) {
    const Json& track = (*tracks)[t];
    const std::string where = path + ": plan.trajectories[" + std::to_string(t) + "]";
    if (!track.is_object())
      return make_error(ErrorCode::kInvalidInput, where + ": expected an object");
    SimulatedTrack s;
    const auto run = track.find("run");
    const auto collided = track.find("collided");
    const auto positions = track.find("positions");
    const auto collision = track.find("collision");
    if (run == track.end() || !run->is_number_unsigned() || collided == track.end() ||
        !collided->is_boolean() || positions == track.end() || !positions->is_array() ||
        collision == track.end()) {
      return make_error(ErrorCode::kInvalidInput,
                        where +
                            ": expected keys run (count), collided (bool), collision, "
                            "positions (list)");
    }
    s.run = run->get<std::size_t>();
    s.collided = collided->get<bool>();
    if (!collision->is_null()) {
      Result<Vec3> p = read_point(*collision, where + ".collision");
      if (!p) return p.error();
      s.collision = *p;
    }
    s.points.reserve(positions->size());
    for (std::size_t k = 0; k < positions->size(); ++k) {
      Result<Vec3> p = read_point((*positions)[k], where + ".positions[" + std::to_string(k) + "]");
      if (!p) return p.error();
      s.points.push_back(*p);
    }
    out.tracks.push_back(std::move(s));
  }
  return out;
}

}  // namespace corridor
