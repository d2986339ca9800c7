#include "corridor/availability/availability_maps.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <numbers>
#include <thread>

#include "availability_detail.h"

namespace corridor {

// Each registered navigation mode defines its rule in src/modes/<name>/availability.cc.
#define CORRIDOR_MODE_DECLARE(id, name)                                                       \
  namespace modes::name {                                                                     \
  std::unique_ptr<AvailabilityRule> make_availability_rule(const OccupancyMap& map,           \
                                                           const AvailabilityParams& params); \
  }
CORRIDOR_NAVIGATION_MODES(CORRIDOR_MODE_DECLARE)
#undef CORRIDOR_MODE_DECLARE

namespace {

// The rule of every registered mode, by mode id.
std::array<std::unique_ptr<AvailabilityRule>, kNavigationModeCount> make_rules(
    const OccupancyMap& map, const AvailabilityParams& params) {
  using Factory =
      std::unique_ptr<AvailabilityRule> (*)(const OccupancyMap&, const AvailabilityParams&);
#define CORRIDOR_MODE_ENTRY(id, name) &modes::name::make_availability_rule,
  static constexpr std::array<Factory, kNavigationModeCount> kFactories = {
      CORRIDOR_NAVIGATION_MODES(CORRIDOR_MODE_ENTRY)};
#undef CORRIDOR_MODE_ENTRY
  std::array<std::unique_ptr<AvailabilityRule>, kNavigationModeCount> rules;
  for (std::size_t m = 0; m < rules.size(); ++m) {
    if ((params.computed_modes & bit(NavigationMode(m))) != 0)
      rules[m] = kFactories[m](map, params);
  }
  return rules;
}

// Runs `task(t)` for t in [0, tasks) on `threads` threads. Tasks are handed out one at a time
// (the low layers, among the buildings, cost more than the open sky above), and each task writes
// only its own nodes, so the result does not depend on the thread count. An exception in a
// worker (std::bad_alloc on a map too large for the memory left) stops the others and is
// rethrown here, on the caller's thread, where the command turns it into its exit code; escaping
// a std::thread it would abort the program.
void parallel_for(int tasks, int threads, const std::function<void(int)>& task) {
  const int count = std::clamp(threads, 1, std::max(tasks, 1));
  if (count == 1) {
    for (int t = 0; t < tasks; ++t) task(t);
    return;
  }
  std::atomic<int> next{0};
  std::mutex failure_mutex;
  std::exception_ptr failure;
  const auto work = [&] {
    try {
      for (int i = next.fetch_add(1); i < tasks; i = next.fetch_add(1)) task(i);
    } catch (...) {
      next.store(tasks);  // no further task starts
      const std::lock_guard lock(failure_mutex);
      if (!failure) failure = std::current_exception();
    }
  };
  std::vector<std::thread> pool;
  try {
    pool.reserve(std::size_t(count - 1));
    for (int worker = 1; worker < count; ++worker) pool.emplace_back(work);
  } catch (...) {
    // No thread (or no memory for one): the threads started and this one do the work.
  }
  work();
  for (std::thread& thread : pool) thread.join();
  if (failure) std::rethrow_exception(failure);
}

}  // namespace

AvailabilityMaps AvailabilityMaps::compute(const OccupancyMap& map, std::span<const Vec3> landmarks,
                                           const AvailabilityParams& params, int threads,
                                           const StopCondition* stop) {
  using namespace availability_detail;
  const LatticeGeometry& g = map.geometry();
  AvailabilityMaps out;
  out.params_ = params;
  out.geometry_ = g;
  out.wall_sin_max_ = std::sin(params.wall_angle_deg * std::numbers::pi / 180.0);
  out.navigation_mask_.assign(g.node_count(), 0);
  out.sky_view_.assign(g.node_count(), 0.0);
  out.face_slot_.assign(g.node_count(), kNoFaces);

  const SkyViewField sky(map);
  const OpticalFlowField optical_flow(map, params.camera_fov_deg,
                                      params.optical_flow_max_elevation_variance);
  const LandmarkCamera camera(params.camera_fov_deg);
  const auto rules = make_rules(map, params);
  const std::size_t layer_nodes = std::size_t(g.size.i) * std::size_t(g.size.j);
  // Visible landmarks per layer, concatenated in node order afterwards.
  std::vector<std::vector<std::uint32_t>> layer_counts(std::size_t(g.size.k));
  std::vector<std::vector<std::uint32_t>> layer_indices(std::size_t(g.size.k));
  // Face candidates per layer, in node order, concatenated afterwards (face_slot_ holds the
  // index within the layer until then).
  std::vector<std::vector<std::array<WallFace, 4>>> layer_faces(std::size_t(g.size.k));

  // The sky view runs by rows of columns (one obstacle look-up then serves every layer of a
  // column); everything else by layers.
  // Polled per column (the sky view), per row of nodes and, with landmarks, per node (each tests
  // every landmark): a stopped computation leaves nodes without any mode.
  parallel_for(g.size.j, threads, [&](int j) { sky.compute_row(j, out.sky_view_, stop); });
  parallel_for(g.size.k, threads, [&](int k) {
    if (stop_requested(stop, "availability maps (wall faces)")) return;
    const WallFaceLayer faces(map, k);
    std::vector<std::uint32_t>& counts = layer_counts[std::size_t(k)];
    std::vector<std::uint32_t>& indices = layer_indices[std::size_t(k)];
    counts.assign(layer_nodes, 0);
    for (int j = 0; j < g.size.j; ++j) {
      if (stop_requested(stop, "availability maps (optical flow, landmarks, walls)")) return;
      for (int i = 0; i < g.size.i; ++i) {
        const NodeIndex n{i, j, k};
        const NodeId id = g.id(n);
        if (map.occupied(id)) continue;
        if (!landmarks.empty() && stop_requested(stop, "availability maps (landmark visibility)"))
          return;
        const Vec3 p = g.position(n);
        std::uint32_t visible = 0;
        for (std::size_t l = 0; l < landmarks.size(); ++l) {
          if (camera.in_view(p, landmarks[l]) && line_of_sight(map, p, landmarks[l])) {
            indices.push_back(std::uint32_t(l));
            ++visible;
          }
        }
        counts[id - layer_nodes * std::size_t(k)] = visible;
        const AvailabilityProbe probe{n,      id, p, out.sky_view_[id], optical_flow.available(n),
                                      visible};
        std::uint8_t mask = 0;
        for (std::size_t m = 0; m < rules.size(); ++m) {
          if (rules[m] && rules[m]->available(probe)) mask |= bit(NavigationMode(m));
        }
        out.navigation_mask_[id] = mask;
        if (!faces.empty()) {
          const std::array<WallFace, 4> candidates = faces.nearest(n, params.wall_range);
          bool any = false;
          for (std::size_t q = 0; q < 4; ++q) {
            any = any || candidates[q].distance >= 0.0;
          }
          if (any) {
            out.face_slot_[id] = std::uint32_t(layer_faces[std::size_t(k)].size());
            layer_faces[std::size_t(k)].push_back(candidates);
          }
        }
      }
    }
  });

  out.landmark_offsets_.assign(g.node_count() + 1, 0);
  if (stop != nullptr && stop->stopped()) {
    // Consistent if incomplete: no landmark and no wall anywhere, modes only where computed.
    out.face_slot_.assign(g.node_count(), kNoFaces);
    return out;
  }
  std::uint32_t total = 0;
  for (int k = 0; k < g.size.k; ++k) {
    const std::vector<std::uint32_t>& counts = layer_counts[std::size_t(k)];
    for (std::size_t c = 0; c < layer_nodes; ++c) {
      out.landmark_offsets_[layer_nodes * std::size_t(k) + c] = total;
      total += counts[c];
    }
    const std::vector<std::uint32_t>& indices = layer_indices[std::size_t(k)];
    out.landmark_indices_.insert(out.landmark_indices_.end(), indices.begin(), indices.end());
  }
  out.landmark_offsets_[g.node_count()] = total;
  for (int k = 0; k < g.size.k; ++k) {
    const std::uint32_t first = std::uint32_t(out.faces_.size());
    for (std::size_t c = 0; c < layer_nodes; ++c) {
      std::uint32_t& slot = out.face_slot_[layer_nodes * std::size_t(k) + c];
      if (slot != kNoFaces) slot += first;
    }
    std::vector<std::array<WallFace, 4>>& faces = layer_faces[std::size_t(k)];
    out.faces_.insert(out.faces_.end(), faces.begin(), faces.end());
    faces = {};
  }
  return out;
}

std::span<const std::uint32_t> AvailabilityMaps::visible_landmarks(NodeId node) const {
  const std::uint32_t begin = landmark_offsets_[node];
  const std::uint32_t end = landmark_offsets_[node + 1];
  return std::span<const std::uint32_t>(landmark_indices_).subspan(begin, end - begin);
}

std::optional<Wall> AvailabilityMaps::wall_for_edge(NodeId node, const Vec3& u) const {
  const std::array<Vec3, 4>& normals = availability_detail::wall_normals();
  const double sin_max = wall_sin_max_ * (1.0 + 1e-12);  // inclusive despite rounding of sin
  const std::uint32_t slot = face_slot_[node];
  if (slot == kNoFaces) return std::nullopt;
  int best = -1;
  WallFace best_face;
  // Normals in the tie-break order +x, -x, +y, -y: a later one must be strictly better.
  for (int q = 0; q < 4; ++q) {
    const WallFace& face = faces_[slot][std::size_t(q)];
    if (face.distance < 0.0 || std::abs(u.dot(normals[std::size_t(q)])) > sin_max) continue;
    if (best < 0 || availability_detail::face_preferred(face, best_face)) {
      best = q;
      best_face = face;
    }
  }
  if (best < 0) return std::nullopt;
  const Vec3& n = normals[std::size_t(best)];
  const Vec3 centre =
      geometry_.position(best_face.building) + 0.5 * geometry_.resolution.cwiseProduct(n);
  return Wall{n, best_face.distance, centre};
}

bool AvailabilityMaps::wall_in_range(NodeId node) const {
  if (face_slot_[node] == kNoFaces) return false;
  const std::array<WallFace, 4>& faces = faces_[face_slot_[node]];
  return std::any_of(faces.begin(), faces.end(),
                     [](const WallFace& f) { return f.distance >= 0.0; });
}

namespace {

template <class Predicate>
double share_of_free_nodes(int k, const OccupancyMap& map, Predicate available) {
  const LatticeGeometry& g = map.geometry();
  std::size_t free_nodes = 0;
  std::size_t hits = 0;
  for (int j = 0; j < g.size.j; ++j) {
    for (int i = 0; i < g.size.i; ++i) {
      const NodeId id = g.id({i, j, k});
      if (map.occupied(id)) continue;
      ++free_nodes;
      if (available(id)) ++hits;
    }
  }
  return free_nodes == 0 ? 0.0 : double(hits) / double(free_nodes);
}

}  // namespace

double AvailabilityMaps::layer_share(int k, NavigationMode mode, const OccupancyMap& map) const {
  return share_of_free_nodes(k, map, [&](NodeId id) { return available(id, mode); });
}

double AvailabilityMaps::layer_share_wall(int k, const OccupancyMap& map) const {
  return share_of_free_nodes(k, map, [&](NodeId id) { return wall_in_range(id); });
}

}  // namespace corridor
