#include "corridor/view/viewer_page.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <string_view>

#include "corridor/core/mode_descriptor.h"
#include "corridor/core/text.h"
#include "corridor/core/files.h"
#include "corridor/report/benchmark.h"
#include "corridor/report/figures.h"
#include "corridor/safety/safety.h"
#include "viewer_assets.h"

namespace corridor {
namespace {

using Json = nlohmann::ordered_json;

// Availability bits of a node in the scene: the navigation mask (bit m for mode m) and, above
// every registered mode's bit, wall following.
constexpr unsigned kWallBit = 1u << unsigned(kNavigationModeCount);
static_assert(kNavigationModeCount < 8, "the scene's availability bytes hold the wall bit");

// Voxel classes of the merged boxes.
enum VoxelClass : std::uint8_t {
  kNone = 0,
  kBuildingClass = 1,
  kOtherClass = 2,
  kGroundClass = 3,
  kGpsDeniedClass = 4,
};

// Positions to the millimetre: what a viewer can show, and short in the page.
double millimetre(double x) {
  const double r = std::round(x * 1000.0) / 1000.0;
  return r == 0.0 ? 0.0 : r;  // no "-0"
}

// Six significant digits, for shapes (m^2) whose scale varies over orders of magnitude.
double significant6(double x) {
  if (!std::isfinite(x) || x == 0.0) return 0.0;
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", x);
  return std::strtod(text, nullptr);
}

void append_vec3(Json& flat, const Vec3& p) {
  for (int a = 0; a < 3; ++a) flat.push_back(millimetre(p[a]));
}

Json vec3_json(const Vec3& p) {
  Json j = Json::array();
  append_vec3(j, p);
  return j;
}

// Upper triangle of a symmetric 3 x 3 shape: xx, xy, xz, yy, yz, zz.
void append_shape(Json& flat, const Mat3& m) {
  for (int r = 0; r < 3; ++r) {
    for (int c = r; c < 3; ++c) flat.push_back(significant6(0.5 * (m(r, c) + m(c, r))));
  }
}

std::string hex(const Rgb& c) {
  char text[8];
  std::snprintf(text, sizeof text, "#%02x%02x%02x", c.r, c.g, c.b);
  return text;
}

Json path_json(const PlanPath& path, const std::optional<Mat3>& safety) {
  Json p = Json::array(), t = Json::array(), nav = Json::array(), guid = Json::array();
  Json ex = Json::array(), aug = Json::array();
  for (const PlanNode& node : path.nodes) {
    append_vec3(p, node.position);
    t.push_back(millimetre(node.t_s));
    nav.push_back(node.navigation ? int(*node.navigation) : -1);
    guid.push_back(node.guidance ? int(*node.guidance) : -1);
    const Mat3 E_X = node.E.topLeftCorner<3, 3>();
    append_shape(ex, 4.0 * E_X);
    if (safety) append_shape(aug, augmented_shape(E_X, *safety));
  }
  Json j;
  j["cost_m3"] = path.cost_m3;
  j["length_m"] = path.length_m;
  j["p"] = std::move(p);
  j["t"] = std::move(t);
  j["nav"] = std::move(nav);
  j["guid"] = std::move(guid);
  j["ex"] = std::move(ex);
  j["aug"] = safety ? std::move(aug) : Json();
  return j;
}

Json boxes_json(const LatticeGeometry& g, std::span<const NodeBox> boxes) {
  Json flat = Json::array();
  for (const NodeBox& b : boxes) {
    const Vec3 lo = g.position(b.begin) - 0.5 * g.resolution;
    const Vec3 hi = g.position({b.end.i - 1, b.end.j - 1, b.end.k - 1}) + 0.5 * g.resolution;
    append_vec3(flat, lo);
    append_vec3(flat, hi);
  }
  return flat;
}

std::string base64(std::span<const std::uint8_t> bytes) {
  static constexpr char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = (unsigned(bytes[i]) << 16) | (unsigned(bytes[i + 1]) << 8) | bytes[i + 2];
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += kAlphabet[(v >> 6) & 63];
    out += kAlphabet[v & 63];
  }
  if (i < bytes.size()) {
    const bool two = i + 1 < bytes.size();
    const unsigned v = (unsigned(bytes[i]) << 16) | (two ? unsigned(bytes[i + 1]) << 8 : 0u);
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += two ? kAlphabet[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

// The world's part of the scene: boxes, landmarks, availability.
void add_world(Json& scene, const ViewerWorld& world, const PlanPath& shown,
               std::size_t max_availability_nodes, Json& notes) {
  const LatticeGeometry& g = world.map.geometry();
  const std::size_t count = g.node_count();
  std::vector<std::uint8_t> classes(count, kNone);
  for (std::size_t id = 0; id < count; ++id) {
    switch (world.map.label(NodeId(id))) {
      case Label::kBuilding:
        classes[id] = kBuildingClass;
        break;
      case Label::kOther:
        classes[id] = kOtherClass;
        break;
      case Label::kGround:
        classes[id] = kGroundClass;
        break;
      case Label::kFree:
        if (!world.availability.available(NodeId(id), NavigationMode::kGps)) {
          classes[id] = kGpsDeniedClass;
        }
        break;
    }
  }
  Json boxes;
  boxes["building"] = boxes_json(g, merge_voxels(g, classes, kBuildingClass));
  boxes["other"] = boxes_json(g, merge_voxels(g, classes, kOtherClass));
  boxes["ground"] = boxes_json(g, merge_voxels(g, classes, kGroundClass));
  boxes["gps_denied"] = boxes_json(g, merge_voxels(g, classes, kGpsDeniedClass));
  scene["boxes"] = std::move(boxes);

  Json landmarks = Json::array();
  for (const Vec3& l : world.scenario.landmarks) append_vec3(landmarks, l);
  scene["landmarks"] = std::move(landmarks);

  if (count > max_availability_nodes) {
    notes.push_back("availability layers left out: the map's " + std::to_string(count) +
                    " nodes exceed " + std::to_string(max_availability_nodes));
    scene["availability"] = Json();
    return;
  }
  // One byte a node: the navigation mask (bit 0, INS, marks a free node) and wall in range.
  std::vector<std::uint8_t> nodes(count, 0);
  for (std::size_t id = 0; id < count; ++id) {
    if (world.map.occupied(NodeId(id))) continue;
    nodes[id] = std::uint8_t(world.availability.navigation_mask(NodeId(id)) |
                             (world.availability.wall_in_range(NodeId(id)) ? kWallBit : 0u));
  }
  Json availability;
  Json bits;
  bits["free"] = bit(NavigationMode::kIns);
  for (int m = 1; m < kNavigationModeCount; ++m) {
    bits[std::string(to_string(NavigationMode(m)))] = bit(NavigationMode(m));
  }
  bits["wall"] = kWallBit;
  availability["bits"] = std::move(bits);
  // The slice opens at the layer the plan flies most (the start's when there is no path).
  int layer = 0;
  if (!shown.empty()) {
    std::vector<int> counts(std::size_t(g.size.k), 0);
    for (const PlanNode& n : shown.nodes) {
      if (n.index.k >= 0 && n.index.k < g.size.k) ++counts[std::size_t(n.index.k)];
    }
    layer = int(std::max_element(counts.begin(), counts.end()) - counts.begin());
  } else if (const auto start = g.nearest(world.scenario.start)) {
    layer = start->k;
  }
  availability["default_layer"] = layer;
  availability["nodes"] = base64(nodes);
  scene["availability"] = std::move(availability);
}

Json palette_json() {
  Json navigation;
  for (int m = 0; m < kNavigationModeCount; ++m) {
    navigation[std::string(to_string(NavigationMode(m)))] =
        hex(navigation_colour(NavigationMode(m)));
  }
  Json p;
  p["navigation"] = std::move(navigation);
  p["corridor"] = hex(palette::kCorridorFill);
  p["augmented"] = hex(palette::kAugmentedOutline);
  p["building"] = "#9aa0aa";
  p["other"] = "#8fb3c9";
  p["ground"] = hex(palette::kGround);
  p["gps_denied"] = "#f2b632";
  p["start"] = "#111111";
  p["goal"] = "#f28e2b";
  p["landmark"] = hex(Rgb{148, 103, 189});
  p["vehicle"] = "#e4572e";
  p["trajectory"] = "#5a6270";
  p["collision"] = "#c00000";
  Json availability;
  for (int m = 0; m < kNavigationModeCount; ++m) {
    if (descriptor(NavigationMode(m)).availability_title.empty()) continue;
    availability[std::string(to_string(NavigationMode(m)))] =
        hex(navigation_colour(NavigationMode(m)));
  }
  availability["wall"] = hex(palette::kWallFollowing);
  p["availability"] = std::move(availability);
  return p;
}

}  // namespace

std::vector<NodeBox> merge_voxels(const LatticeGeometry& geometry,
                                  std::span<const std::uint8_t> classes, std::uint8_t cls) {
  const int nx = geometry.size.i, ny = geometry.size.j, nz = geometry.size.k;
  std::vector<NodeBox> boxes;
  if (classes.size() != geometry.node_count()) return boxes;
  std::vector<bool> covered(classes.size(), false);
  const auto free_to_take = [&](int i, int j, int k) {
    const NodeId id = geometry.id({i, j, k});
    return classes[id] == cls && !covered[id];
  };
  for (int k = 0; k < nz; ++k) {
    for (int j = 0; j < ny; ++j) {
      for (int i = 0; i < nx; ++i) {
        if (!free_to_take(i, j, k)) continue;
        int i1 = i + 1;
        while (i1 < nx && free_to_take(i1, j, k)) ++i1;
        const auto row_free = [&](int jj, int kk) {
          for (int ii = i; ii < i1; ++ii) {
            if (!free_to_take(ii, jj, kk)) return false;
          }
          return true;
        };
        int j1 = j + 1;
        while (j1 < ny && row_free(j1, k)) ++j1;
        int k1 = k + 1;
        const auto rect_free = [&](int kk) {
          for (int jj = j; jj < j1; ++jj) {
            if (!row_free(jj, kk)) return false;
          }
          return true;
        };
        while (k1 < nz && rect_free(k1)) ++k1;
        for (int kk = k; kk < k1; ++kk) {
          for (int jj = j; jj < j1; ++jj) {
            for (int ii = i; ii < i1; ++ii) covered[geometry.id({ii, jj, kk})] = true;
          }
        }
        boxes.push_back({{i, j, k}, {i1, j1, k1}});
      }
    }
  }
  return boxes;
}

std::string viewer_scene_json(const ViewerInput& input) {
  const Plan& plan = input.plan;
  Json scene;
  Json notes = Json::array();
  scene["format"] = kViewFormat;
  scene["title"] = input.title.empty()
                       ? plan.scenario + " · " + plan.modes + " · " +
                             std::string(to_string(plan.execution_model))
                       : input.title;
  const ViewerWorld* world = input.world;
  if (world) {
    scene["scenario"] = {{"name", world->scenario.name},
                         {"description", world->scenario.description}};
    const LatticeGeometry& g = world->map.geometry();
    scene["lattice"] = {{"origin", vec3_json(g.origin)},
                        {"resolution", vec3_json(g.resolution)},
                        {"size", {g.size.i, g.size.j, g.size.k}}};
    scene["safety_distance"] = vec3_json(world->scenario.vehicle.safety_distance);
  } else {
    scene["scenario"] = Json();
    scene["lattice"] = Json();
    scene["safety_distance"] = Json();
    notes.push_back(
        "no scenario given (--scenario): buildings, availability, landmarks and the "
        "augmented corridor are not shown");
  }
  scene["palette"] = palette_json();

  const PlanPath& shown = plan.smoothed.empty() ? plan.raw : plan.smoothed;
  const PlanPath* first_path = !plan.raw.empty() ? &plan.raw : &plan.smoothed;
  scene["start"] = first_path->empty() ? (world ? vec3_json(world->scenario.start) : Json())
                                       : vec3_json(first_path->nodes.front().position);
  scene["goal"] =
      world ? vec3_json(world->scenario.goal)
            : (first_path->empty() ? Json() : vec3_json(first_path->nodes.back().position));
  if (world) {
    add_world(scene, *world, shown, input.max_availability_nodes, notes);
  } else {
    scene["boxes"] = Json();
    scene["landmarks"] = Json::array();
    scene["availability"] = Json();
  }

  const std::optional<Mat3> safety =
      world ? std::optional<Mat3>(safety_shape(world->scenario.vehicle.safety_distance))
            : std::nullopt;
  Json p;
  p["status"] = std::string(to_string(plan.status));
  p["message"] = plan.message;
  p["modes"] = plan.modes;
  p["execution_model"] = std::string(to_string(plan.execution_model));
  p["cost_m3"] = shown.cost_m3;
  p["length_m"] = shown.length_m;
  p["flight_time_s"] = shown.flight_time_s();
  p["expanded"] = plan.stats.expanded;
  p["generated"] = plan.stats.generated;
  if (!shown.empty()) {
    const ModeShares shares = mode_shares(shown);
    Json navigation, guidance;
    for (int m = 0; m < kNavigationModeCount; ++m) {
      if (shares.navigation[std::size_t(m)] > 0.0) {
        navigation[std::string(to_string(NavigationMode(m)))] =
            significant6(shares.navigation[std::size_t(m)]);
      }
    }
    for (int m = 0; m < kGuidanceModeCount; ++m) {
      if (shares.guidance[std::size_t(m)] > 0.0) {
        guidance[std::string(to_string(GuidanceMode(m)))] =
            significant6(shares.guidance[std::size_t(m)]);
      }
    }
    p["shares"] = {{"navigation", std::move(navigation)}, {"guidance", std::move(guidance)}};
  } else {
    p["shares"] = Json();
  }
  p["raw"] = plan.raw.empty() ? Json() : path_json(plan.raw, safety);
  p["smoothed"] = plan.smoothed.empty() ? Json() : path_json(plan.smoothed, safety);
  scene["plan"] = std::move(p);
  if (plan.status != PlanStatus::kFound) {
    notes.push_back("the plan's status is " + std::string(to_string(plan.status)) +
                    (plan.message.empty() ? std::string() : ": " + plan.message));
  }

  if (const SimulationTracks* sim = input.simulation) {
    Json tracks = Json::array();
    for (const SimulatedTrack& track : sim->tracks) {
      Json points = Json::array();
      for (const Vec3& q : track.points) append_vec3(points, q);
      tracks.push_back({{"run", track.run},
                        {"collided", track.collided},
                        {"collision", track.collision ? vec3_json(*track.collision) : Json()},
                        {"points", std::move(points)}});
    }
    scene["simulation"] = {{"runs", sim->runs},
                           {"collisions", sim->collisions},
                           {"collision_rate", significant6(sim->collision_rate)},
                           {"trajectories", std::move(tracks)}};
  } else {
    scene["simulation"] = Json();
  }
  scene["notes"] = std::move(notes);
  std::string text = scene.dump(-1, ' ', false, Json::error_handler_t::replace);
  // Inside <script> the text must not end the element: '<' only occurs in JSON strings, where
  // \u003c means the same.
  std::string safe;
  safe.reserve(text.size());
  for (const char c : text) {
    if (c == '<') {
      safe += "\\u003c";
    } else {
      safe += c;
    }
  }
  return safe;
}

bool viewer_available() { return view_detail::kViewerBuilt; }

std::string viewer_unavailable_reason() { return view_detail::kViewerUnavailableReason; }

std::string viewer_three_version() { return view_detail::kThreeVersion; }

Result<std::string> viewer_page(const ViewerInput& input) {
  if (!viewer_available()) {
    return make_error(ErrorCode::kInternal, viewer_unavailable_reason());
  }
  const std::string_view page = view_detail::kPageTemplate;
  const std::string title = input.title.empty()
                                ? "corridor: " + input.plan.scenario + " (" + input.plan.modes +
                                      ", " + std::string(to_string(input.plan.execution_model)) + ")"
                                : input.title;
  const std::pair<std::string_view, std::string> fills[] = {
      {"{{TITLE}}", xml_escape(title)},
      {"{{THREE_VERSION}}", view_detail::kThreeVersion},
      {"{{THREE_LICENSE}}", view_detail::kThreeLicense},
      {"{{DATA}}", viewer_scene_json(input)},
      {"{{SCRIPT}}", view_detail::kViewerScript},
  };
  std::string out;
  std::size_t at = 0;
  for (const auto& [placeholder, value] : fills) {
    const std::size_t found = page.find(placeholder, at);
    if (found == std::string_view::npos) {
      return make_error(ErrorCode::kInternal,
                        "the viewer's page template has no " + std::string(placeholder));
    }
    out.append(page.substr(at, found - at));
    out += value;
    at = found + placeholder.size();
  }
  out.append(page.substr(at));
  return out;
}

Status write_viewer_page(const ViewerInput& input, const std::string& path) {
  Result<std::string> page = viewer_page(input);
  if (!page) return page.error();
  // A temporary file renamed into place, never through a link (core/files.h).
  return write_file_atomically(path, *page);
}

}  // namespace corridor
