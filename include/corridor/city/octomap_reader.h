// OctoMap occupancy trees as a scenario map (issue 13): `.bt` (binary: free/occupied leaves) and
// `.ot` (full: occupancy probabilities) through liboctomap.
//
// Resampling to the lattice: a node's cell is the box of one resolution around it. The node is
// occupied when any leaf overlapping its cell (by a positive volume) is occupied, i.e. its
// occupancy probability exceeds the threshold (the scenario's `occupancy_threshold`, else the
// tree's own, 0.5 by default): conservative, a thin wall inside a coarse cell still blocks it.
// It is free when leaves overlap it and all are free, and unknown when none does (outside the
// scan): `unknown: occupied` (the default, what a planner must assume of space nobody saw) or
// `free`. Occupied nodes are labelled building (their faces may carry wall following), unknown
// ones taken as occupied are labelled other. The tree has no ground semantics: every column's
// terrain is the lattice's bottom layer.
//
// A tree is checked against its own header: the node count the header announces must be the
// count read (a truncated file is refused with both numbers), and the id must be OcTree.
#pragma once

#include <cstddef>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "corridor/city/city_model.h"
#include "corridor/core/result.h"
#include "corridor/core/stop.h"
#include "corridor/map/lattice.h"

namespace corridor::city {

// OctomapTree::read refuses larger files unread: liboctomap holds ~40 bytes of tree per byte of
// a .bt file, so 512 MiB is about 20 GB of memory already.
inline constexpr std::size_t kMaxOctomapFileBytes = std::size_t(512) << 20;

struct OctomapResampleOptions {
  std::optional<double> occupancy_threshold;  // probability in (0, 1); default: the tree's
  bool unknown_is_occupied = true;
  // Polled every 1024 leaves; a stopped resampling returns the map as far as it got (check
  // stop->stopped()).
  const StopCondition* stop = nullptr;
};

class OctomapTree {
 public:
  static Result<OctomapTree> read(const std::string& path);
  OctomapTree(OctomapTree&&) noexcept;
  OctomapTree& operator=(OctomapTree&&) noexcept;
  ~OctomapTree();

  double resolution() const;
  std::size_t node_count() const;
  std::size_t leaf_count() const;
  CityBox box() const;  // metric bounding box of the tree's known leaves, tree coordinates

  // Labels and terrain on `lattice`, whose node positions are in the tree's frame shifted by
  // -`tree_offset` (node position + tree_offset = tree coordinates). `counts` receives the nodes
  // per outcome ("occupied", "free", "unknown") when given.
  OccupancyMap resample(const LatticeGeometry& lattice, const Vec3& tree_offset,
                        const OctomapResampleOptions& options,
                        std::map<std::string, long long>* counts = nullptr) const;

 private:
  struct Impl;
  explicit OctomapTree(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace corridor::city
