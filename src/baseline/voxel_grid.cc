#include "corridor/baseline/voxel_grid.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

namespace corridor::baseline {
namespace {

std::array<Move, kMoveCount> make_moves() {
  std::array<Move, kMoveCount> table{};
  int n = 0;
  for (int dz = -1; dz <= 1; ++dz) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        if (dx == 0 && dy == 0 && dz == 0) continue;
        const auto axes = std::uint8_t((dx != 0 ? 1 : 0) | (dy != 0 ? 2 : 0) | (dz != 0 ? 4 : 0));
        table[std::size_t(n++)] = {dx, dy, dz, axes};
      }
    }
  }
  return table;
}

std::string gib_text(double bytes) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f GiB", bytes / double(std::uint64_t{1} << 30));
  return text;
}

std::string size_text(const NodeIndex& size) {
  return std::to_string(size.i) + " x " + std::to_string(size.j) + " x " + std::to_string(size.k);
}

}  // namespace

std::uint64_t default_max_voxels() {
  const long pages = sysconf(_SC_PHYS_PAGES);
  const long page_size = sysconf(_SC_PAGE_SIZE);
  if (pages <= 0 || page_size <= 0) return kMaxVoxels;
  const std::uint64_t memory = std::uint64_t(pages) * std::uint64_t(page_size);
  return std::min(kMaxVoxels, memory / 2 / kApproxBytesPerVoxel);
}

const std::array<Move, kMoveCount>& moves() {
  static const std::array<Move, kMoveCount> table = make_moves();
  return table;
}

VoxelGrid::VoxelGrid(const NodeIndex& size, std::vector<std::uint8_t> cells)
    : size_(size), padded_{size.i + 2, size.j + 2, size.k + 2}, cells_(std::move(cells)) {}

Result<VoxelGrid> VoxelGrid::create(const NodeIndex& size, std::uint64_t max_voxels) {
  if (size.i <= 0 || size.j <= 0 || size.k <= 0) {
    return make_error(ErrorCode::kInvalidInput,
                      "voxel grid of " + size_text(size) + ": every size must be positive");
  }
  const std::uint64_t voxels =
      std::uint64_t(size.i) * std::uint64_t(size.j) * std::uint64_t(size.k);
  if (voxels > max_voxels) {
    return make_error(ErrorCode::kInvalidInput,
                      "voxel grid of " + size_text(size) + " = " + std::to_string(voxels) +
                          " voxels is larger than the limit of " + std::to_string(max_voxels) +
                          " (searching it would need about " +
                          gib_text(double(voxels) * double(kApproxBytesPerVoxel)) +
                          " of memory at ~" + std::to_string(kApproxBytesPerVoxel) +
                          " bytes per voxel; raise the limit with --max-voxels)");
  }
  // The search numbers padded voxels with 32 bits and its sizes are ints.
  const std::uint64_t limit = std::numeric_limits<std::uint32_t>::max();
  const std::uint64_t padded_i = std::uint64_t(size.i) + 2, padded_j = std::uint64_t(size.j) + 2,
                      padded_k = std::uint64_t(size.k) + 2;
  const std::uint64_t padded_plane = padded_i * padded_j;  // < 2^64: each factor < 2^32
  if (padded_plane > limit || padded_plane * padded_k > limit) {
    return make_error(ErrorCode::kInvalidInput,
                      "voxel grid of " + size_text(size) +
                          ": with its one-voxel margin it has more than 2^32 voxels, which the "
                          "search cannot number");
  }
  const NodeIndex padded{size.i + 2, size.j + 2, size.k + 2};
  std::vector<std::uint8_t> cells(padded_plane * std::uint64_t(padded.k), 1);
  for (int k = 0; k < size.k; ++k) {
    for (int j = 0; j < size.j; ++j) {
      const std::size_t row = (std::size_t(k + 1) * std::size_t(padded.j) + std::size_t(j + 1)) *
                                  std::size_t(padded.i) +
                              1;
      std::fill_n(cells.begin() + std::ptrdiff_t(row), size.i, std::uint8_t{0});
    }
  }
  return VoxelGrid(size, std::move(cells));
}

std::uint64_t VoxelGrid::blocked_count() const {
  std::uint64_t count = 0;
  for (int k = 0; k < size_.k; ++k) {
    for (int j = 0; j < size_.j; ++j) {
      const std::uint8_t* row = cells_.data() + padded_index({0, j, k});
      for (int i = 0; i < size_.i; ++i) count += row[i];
    }
  }
  return count;
}

MoveCosts MoveCosts::euclidean(const Vec3& resolution) {
  MoveCosts costs;
  for (std::uint8_t axes = 1; axes < 8; ++axes) {
    double squared = 0.0;
    for (int axis = 0; axis < 3; ++axis) {
      if (axes & (1u << axis)) squared += resolution[axis] * resolution[axis];
    }
    costs.by_axes_[axes] = std::sqrt(squared);
  }
  return costs;
}

double MoveCosts::smallest() const { return std::min({by_axes_[1], by_axes_[2], by_axes_[4]}); }

Result<VoxelGrid> voxel_grid_from(const OccupancyMap& map) {
  const LatticeGeometry& geometry = map.geometry();
  auto grid = VoxelGrid::create(geometry.size, std::numeric_limits<std::uint64_t>::max());
  if (!grid) return grid.error();
  for (int k = 0; k < geometry.size.k; ++k) {
    for (int j = 0; j < geometry.size.j; ++j) {
      for (int i = 0; i < geometry.size.i; ++i) {
        const NodeIndex n{i, j, k};
        if (map.occupied(geometry.id(n))) grid->set_blocked(n, true);
      }
    }
  }
  return grid;
}

}  // namespace corridor::baseline
