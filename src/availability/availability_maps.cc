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

namespace {

// What the pass by layers finds in one layer, in node order: the nodes (index within the layer)
// that see a landmark, with their counts and indices, and those with a wall face in range, with
// the building node of each normal.
struct LayerFindings {
  std::vector<std::uint32_t> landmark_nodes;
  std::vector<std::uint32_t> landmark_counts;
  std::vector<std::uint32_t> landmark_indices;
  std::vector<std::uint32_t> face_nodes;
  std::vector<std::array<NodeId, 4>> face_buildings;
};

}  // namespace

// Two passes, so that no per-node table but the results is ever held (issue 16): by layers the
// wall faces and landmark visibility (each node's own layer, line-of-sight samples), kept
// sparse; then by rows of columns the sky view (one obstacle walk serves every layer of a column;
// a row's angles live only while its nodes are decided) and every rule, which writes the mask.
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
  const std::size_t layer_nodes = g.column_count();

  // Polled per row of nodes and, with landmarks, per node (each tests every landmark), then per
  // column (the sky view): a stopped computation leaves nodes without any mode.
  std::vector<LayerFindings> layers(std::size_t(g.size.k));
  parallel_for(g.size.k, threads, [&](int k) {
    if (stop_requested(stop, "availability maps (wall faces)")) return;
    const WallFaceLayer faces(map, k);
    const LandmarkCamera camera(params.camera_fov_deg);
    LayerFindings& found = layers[std::size_t(k)];
    for (int j = 0; j < g.size.j; ++j) {
      if (stop_requested(stop, "availability maps (optical flow, landmarks, walls)")) return;
      for (int i = 0; i < g.size.i; ++i) {
        const NodeIndex n{i, j, k};
        const NodeId id = g.id(n);
        if (map.occupied(id)) continue;
        const auto in_layer = std::uint32_t(id - layer_nodes * std::size_t(k));
        if (!landmarks.empty()) {
          if (stop_requested(stop, "availability maps (landmark visibility)")) return;
          const Vec3 p = g.position(n);
          std::uint32_t visible = 0;
          for (std::size_t l = 0; l < landmarks.size(); ++l) {
            if (camera.in_view(p, landmarks[l]) && line_of_sight(map, p, landmarks[l])) {
              found.landmark_indices.push_back(std::uint32_t(l));
              ++visible;
            }
          }
          if (visible > 0) {
            found.landmark_nodes.push_back(in_layer);
            found.landmark_counts.push_back(visible);
          }
        }
        if (faces.empty()) continue;
        const std::array<WallFace, 4> candidates = faces.nearest(n, params.wall_range);
        std::array<NodeId, 4> buildings;
        bool any = false;
        for (std::size_t q = 0; q < 4; ++q) {
          buildings[q] = candidates[q].distance >= 0.0 ? candidates[q].building : kNoFace;
          any = any || candidates[q].distance >= 0.0;
        }
        if (any) {
          found.face_nodes.push_back(in_layer);
          found.face_buildings.push_back(buildings);
        }
      }
    }
  });

  // Concatenated in node order, each layer freed once copied.
  const bool stopped = stop != nullptr && stop->stopped();
  out.landmark_nodes_ = NodeSubset(g.node_count());
  out.face_nodes_ = NodeSubset(g.node_count());
  std::size_t landmark_count = 0, index_count = 0, face_count = 0;
  for (const LayerFindings& found : layers) {
    landmark_count += found.landmark_nodes.size();
    index_count += found.landmark_indices.size();
    face_count += found.face_nodes.size();
  }
  if (!stopped) {
    out.landmark_offsets_.reserve(landmark_count + 1);
    out.landmark_indices_.reserve(index_count);
    out.face_buildings_.reserve(face_count);
    std::uint32_t total = 0;
    for (std::size_t k = 0; k < layers.size(); ++k) {
      LayerFindings& found = layers[k];
      const std::size_t first = layer_nodes * k;
      for (std::size_t r = 0; r < found.landmark_nodes.size(); ++r) {
        out.landmark_nodes_.insert(NodeId(first + found.landmark_nodes[r]));
        out.landmark_offsets_.push_back(total);
        total += found.landmark_counts[r];
      }
      out.landmark_indices_.insert(out.landmark_indices_.end(), found.landmark_indices.begin(),
                                   found.landmark_indices.end());
      for (const std::uint32_t c : found.face_nodes) out.face_nodes_.insert(NodeId(first + c));
      out.face_buildings_.insert(out.face_buildings_.end(), found.face_buildings.begin(),
                                 found.face_buildings.end());
      found = {};
    }
    out.landmark_offsets_.push_back(total);
  } else {
    out.landmark_offsets_.assign(1, 0);
  }
  layers = {};
  out.landmark_nodes_.finish();
  out.face_nodes_.finish();
  // Consistent if incomplete: no landmark and no wall anywhere, modes only where computed.
  if (stopped) return out;

  const SkyViewField sky(map);
  const OpticalFlowField optical_flow(map, params.camera_fov_deg,
                                      params.optical_flow_max_elevation_variance);
  const auto rules = make_rules(map, params);
  // The GPS rule's threshold, by the rule's own expression (src/modes/gps/availability.cc).
  const double gps_threshold_rad = params.gps_sky_view_deg * std::numbers::pi / 180.0;
  const std::size_t row_nodes = std::size_t(g.size.i) * std::size_t(g.size.k);
  parallel_for(g.size.j, threads, [&](int j) {
    std::vector<SkyViewBounds> row_sky(row_nodes);
    sky.decide_row(j, gps_threshold_rad, row_sky, stop);
    if (stop != nullptr && stop->stopped()) return;
    for (int k = 0; k < g.size.k; ++k) {
      for (int i = 0; i < g.size.i; ++i) {
        const NodeIndex n{i, j, k};
        const NodeId id = g.id(n);
        if (map.occupied(id)) continue;
        const SkyViewBounds& bounds =
            row_sky[std::size_t(k) * std::size_t(g.size.i) + std::size_t(i)];
        const AvailabilityProbe probe{
            n,
            id,
            g.position(n),
            bounds.lower_rad > gps_threshold_rad ? bounds.lower_rad : bounds.upper_rad,
            optical_flow.available(n),
            std::uint32_t(out.visible_landmarks(id).size()),
            bounds.lower_rad,
            bounds.upper_rad};
        std::uint8_t mask = 0;
        for (std::size_t m = 0; m < rules.size(); ++m) {
          if (rules[m] && rules[m]->available(probe)) mask |= bit(NavigationMode(m));
        }
        out.navigation_mask_[id] = mask;
      }
    }
  });
  return out;
}

std::vector<double> sky_view_angles(const OccupancyMap& map, int threads) {
  const LatticeGeometry& g = map.geometry();
  const availability_detail::SkyViewField sky(map);
  std::vector<double> angles(g.node_count(), 0.0);
  const std::size_t row_nodes = std::size_t(g.size.i) * std::size_t(g.size.k);
  parallel_for(g.size.j, threads, [&](int j) {
    std::vector<double> row(row_nodes);
    sky.compute_row(j, row);
    for (int k = 0; k < g.size.k; ++k) {
      for (int i = 0; i < g.size.i; ++i) {
        angles[g.id({i, j, k})] = row[std::size_t(k) * std::size_t(g.size.i) + std::size_t(i)];
      }
    }
  });
  return angles;
}

std::vector<SkyViewBounds> sky_view_bounds(const OccupancyMap& map, double threshold_rad,
                                           int threads) {
  const LatticeGeometry& g = map.geometry();
  const availability_detail::SkyViewField sky(map);
  std::vector<SkyViewBounds> bounds(g.node_count());
  const std::size_t row_nodes = std::size_t(g.size.i) * std::size_t(g.size.k);
  parallel_for(g.size.j, threads, [&](int j) {
    std::vector<SkyViewBounds> row(row_nodes);
    sky.decide_row(j, threshold_rad, row);
    for (int k = 0; k < g.size.k; ++k) {
      for (int i = 0; i < g.size.i; ++i) {
        bounds[g.id({i, j, k})] = row[std::size_t(k) * std::size_t(g.size.i) + std::size_t(i)];
      }
    }
  });
  return bounds;
}

std::span<const std::uint32_t> AvailabilityMaps::visible_landmarks(NodeId node) const {
  if (!landmark_nodes_.contains(node)) return {};
  const std::uint32_t r = landmark_nodes_.rank(node);
  const std::uint32_t begin = landmark_offsets_[r];
  const std::uint32_t end = landmark_offsets_[r + 1];
  return std::span<const std::uint32_t>(landmark_indices_).subspan(begin, end - begin);
}

WallFace AvailabilityMaps::face_seen_from(NodeId node, int q, NodeId building) const {
  return availability_detail::wall_face_seen_from(geometry_, geometry_.index(node), q, building);
}

std::optional<Wall> AvailabilityMaps::wall_for_edge(NodeId node, const Vec3& u) const {
  const std::array<Vec3, 4>& normals = availability_detail::wall_normals();
  const double sin_max = wall_sin_max_ * (1.0 + 1e-12);  // inclusive despite rounding of sin
  if (!face_nodes_.contains(node)) return std::nullopt;
  const std::array<NodeId, 4>& buildings = face_buildings_[face_nodes_.rank(node)];
  int best = -1;
  WallFace best_face;
  // Normals in the tie-break order +x, -x, +y, -y: a later one must be strictly better.
  for (int q = 0; q < 4; ++q) {
    if (buildings[std::size_t(q)] == kNoFace ||
        std::abs(u.dot(normals[std::size_t(q)])) > sin_max) {
      continue;
    }
    const WallFace face = face_seen_from(node, q, buildings[std::size_t(q)]);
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
  if (!face_nodes_.contains(node)) return false;
  const std::array<NodeId, 4>& buildings = face_buildings_[face_nodes_.rank(node)];
  return std::any_of(buildings.begin(), buildings.end(), [](NodeId b) { return b != kNoFace; });
}

std::size_t AvailabilityMaps::bytes() const {
  return navigation_mask_.capacity() + landmark_nodes_.bytes() +
         (landmark_offsets_.capacity() + landmark_indices_.capacity()) * sizeof(std::uint32_t) +
         face_nodes_.bytes() + face_buildings_.capacity() * sizeof(std::array<NodeId, 4>);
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
