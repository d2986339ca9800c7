// The 3D viewer: one self-contained HTML page (`corridor view`, docs/formats.md "Exports") that shows
// a plan in its world with three.js, opened from disk with no network.
//
// The page carries three things: the viewer's script (viewer/src/main.js bundled with three.js
// at build time, see viewer/build.mjs), three.js's MIT licence, and the scene as JSON
// (corridor-view/1, below). The scene is what the planner saw, not a re-drawing of the input:
//  - the lattice's occupied nodes merged into boxes (greedy meshing, `merge_voxels`), one voxel
//    per node reaching half a resolution either side, by label (building, other, ground);
//  - GPS-denied space: the free nodes where the availability maps deny GPS, merged the same way;
//  - per node, the availability of every navigation mode and of wall following (one byte a
//    node, base64), drawn by the page as a horizontal slice at a chosen layer;
//  - the raw and the smoothed path, their modes and, per node, the 2-sigma shape 4 E_X of the
//    execution corridor and the augmented ellipsoid's shape M (safety.h), both interpolated
//    linearly between nodes as the safety test does;
//  - with a simulation report, the sampled true trajectories of its Monte Carlo and where each
//    that collided first touched an obstacle.
// Positions are written to the millimetre and shapes to six significant digits; the same input
// writes the same bytes.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "corridor/availability/availability_maps.h"
#include "corridor/core/result.h"
#include "corridor/problem/scenario.h"
#include "corridor/map/lattice.h"
#include "corridor/search/plan.h"

namespace corridor {

inline constexpr const char* kViewFormat = "corridor-view/1";

// A box of lattice nodes [begin, end) per axis.
struct NodeBox {
  NodeIndex begin;
  NodeIndex end;
  friend bool operator==(const NodeBox&, const NodeBox&) = default;
};

// Greedy meshing: covers every node with classes[id] == cls by disjoint boxes of nodes of that
// class, grown along x, then y, then z from the first uncovered node in storage order. Exact
// (covers those nodes and nothing else); a box of the lattice's full layer is one box.
std::vector<NodeBox> merge_voxels(const LatticeGeometry& geometry,
                                  std::span<const std::uint8_t> classes, std::uint8_t cls);

// One true trajectory of a Monte Carlo run, as `corridor simulate --json-trajectories` writes it.
struct SimulatedTrack {
  std::size_t run = 0;
  bool collided = false;
  std::optional<Vec3> collision;  // true position at the first contact
  std::vector<Vec3> points;
};

struct SimulationTracks {
  std::string scenario;
  std::size_t runs = 0;
  std::size_t collisions = 0;
  double collision_rate = 0.0;
  std::vector<SimulatedTrack> tracks;  // of the plan's flight
};

// Reads the plan flight's trajectories of a corridor-sim/1 report. Refuses a file that is not
// corridor-sim/1, and one without trajectories (naming the option that writes them).
Result<SimulationTracks> read_simulation_tracks(const std::string& path);

// The world of a scenario as the planner sees it: its map and availability maps.
struct ViewerWorld {
  const Scenario& scenario;
  const OccupancyMap& map;
  const AvailabilityMaps& availability;
};

struct ViewerInput {
  ViewerInput(const Plan& plan_, const ViewerWorld* world_ = nullptr,
              const SimulationTracks* simulation_ = nullptr)
      : plan(plan_), world(world_), simulation(simulation_) {}

  const Plan& plan;
  const ViewerWorld* world = nullptr;               // buildings, availability, landmarks
  const SimulationTracks* simulation = nullptr;     // Monte Carlo trajectories
  std::string title;                                // empty: from the plan
  std::size_t max_availability_nodes = 16'000'000;  // larger maps: no availability layers
};

// The scene as corridor-view/1 JSON (compact, deterministic).
std::string viewer_scene_json(const ViewerInput& input);

// Whether this build carries the viewer (npm was found when it was configured), and if not why.
bool viewer_available();
std::string viewer_unavailable_reason();
// The three.js version the page embeds.
std::string viewer_three_version();

// The whole page; an error (kInternal) when this build has no viewer.
Result<std::string> viewer_page(const ViewerInput& input);
// Writes the page to `path` through a temporary file beside it, renamed into place: a failed
// write leaves no partial page (kIo naming the file).
Status write_viewer_page(const ViewerInput& input, const std::string& path);

}  // namespace corridor
