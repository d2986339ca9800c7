// A subset of the lattice's nodes, numbered in node order: the index of a sparse per-node table.
//
// Tables that hold something for a few nodes only (the wall faces of the nodes near a building,
// the landmarks a node sees) keep their entries densely, in node order, and find a node's entry
// by its rank in the subset: one bit per node and one running count per 64 nodes, 0.19 bytes a
// node, where a 4-byte slot per node cost 4 (issue 16: the set-up tables of a 160 M node map).
// A rank costs one look-up of the word and of its count and one popcount.
//
// Built once (insert in any order, then finish), immutable afterwards; queries are thread-safe.
#pragma once

#include <bit>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "corridor/map/lattice.h"

namespace corridor {

class NodeSubset {
 public:
  NodeSubset() = default;
  explicit NodeSubset(std::size_t node_count) : words_((node_count + 63) / 64, 0) {}

  // Before finish() only.
  void insert(NodeId id) { words_[id >> 6] |= std::uint64_t(1) << (id & 63); }
  // Counts the members: rank() and size() are valid from here on.
  void finish() {
    counts_.resize(words_.size() + 1);
    std::uint32_t total = 0;
    for (std::size_t w = 0; w < words_.size(); ++w) {
      counts_[w] = total;
      total += std::uint32_t(std::popcount(words_[w]));
    }
    counts_[words_.size()] = total;
  }

  bool contains(NodeId id) const {
    return ((words_[id >> 6] >> (id & 63)) & std::uint64_t(1)) != 0;
  }
  // The number of members before `id` (the index of id's entry when it is a member).
  std::uint32_t rank(NodeId id) const {
    const std::uint64_t below = words_[id >> 6] & ((std::uint64_t(1) << (id & 63)) - 1);
    return counts_[id >> 6] + std::uint32_t(std::popcount(below));
  }
  std::size_t size() const { return counts_.empty() ? 0 : counts_.back(); }
  std::size_t bytes() const {
    return words_.capacity() * sizeof(std::uint64_t) + counts_.capacity() * sizeof(std::uint32_t);
  }

 private:
  std::vector<std::uint64_t> words_;
  std::vector<std::uint32_t> counts_;  // members before each word; one more at the end: the total
};

}  // namespace corridor
