// Private to the search module: the A* open list of the strategy planner (paper section V.E).
//
// Entries leave in increasing (f, h, state, move, label) order, exactly as one binary heap under
// LowerPriority would give them, but only the entries of the current f bucket (width w) are kept
// as a heap; later ones wait unsorted in their bucket. A search pops and pushes millions of
// entries whose f grows slowly, so the heap a pop walks stays small and in cache instead of
// spanning megabytes (issue 6: the sift-down of one large heap was the largest stall of the
// downtown search). The width changes the speed, never the order.
//
// Not thread-safe; one per search.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <queue>
#include <vector>

namespace corridor::internal {

// Search state: node, navigation mode and guidance mode of the edge into it.
using StateId = std::uint64_t;

// An open-list entry is either a label to expand, or a lazy move: the edges from an expanded
// parent along one lattice move, not yet propagated, keyed by a lower bound of their cost (the
// same for every pair of modes of the successor).
struct OpenEntry {
  double f;
  double h;
  double g;            // label: its cost; lazy move: the floor of the cost through the move
  StateId state;       // label: its state; lazy move: the successor node's first state
  std::int32_t label;  // label: its index; lazy move: the parent's label
  std::int8_t move;    // lazy move: the lattice move from the parent; -1 for a label
};
// std::priority_queue pops the largest: "a after b" means a has lower priority. At equal keys a
// label goes before a lazy move into the same node.
struct LowerPriority {
  bool operator()(const OpenEntry& a, const OpenEntry& b) const {
    if (a.f != b.f) return a.f > b.f;
    if (a.h != b.h) return a.h > b.h;
    if (a.state != b.state) return a.state > b.state;
    if (a.move != b.move) return a.move > b.move;
    return a.label > b.label;
  }
};

// Buckets are floor(f / w); a bucket is made a heap when it becomes current. An entry whose
// bucket is behind the current one (a cost rounded below its floor) joins the current heap, where
// it is the smallest, as it would be in one heap. Buckets more than kRing ahead wait in a heap
// of their own and move into the ring as it reaches them.
class OpenList {
 public:
  explicit OpenList(double bucket_width)
      : width_(bucket_width > 0.0 && std::isfinite(bucket_width) ? bucket_width : 1.0),
        ring_(kRing) {}

  bool empty() const { return size_ == 0; }
  std::size_t size() const { return size_; }
  // Bytes of the entries' buffers (their capacities: what the list holds from the allocator).
  std::size_t bytes() const {
    return capacity_ * sizeof(OpenEntry) + ring_.capacity() * sizeof(std::vector<OpenEntry>);
  }

  void push(const OpenEntry& entry) {
    ++size_;
    const std::uint64_t bucket = bucket_of(entry.f);
    if (bucket <= current_) {
      append(heap_, entry);
      std::push_heap(heap_.begin(), heap_.end(), LowerPriority{});
    } else if (bucket - current_ < kRing) {
      append(ring_[bucket % kRing], entry);
      ++in_ring_;
    } else {
      append(far_, entry);
      std::push_heap(far_.begin(), far_.end(), LowerPriority{});
    }
  }

  // Precondition: !empty().
  OpenEntry pop() {
    if (heap_.empty()) advance();
    std::pop_heap(heap_.begin(), heap_.end(), LowerPriority{});
    const OpenEntry top = heap_.back();
    heap_.pop_back();
    --size_;
    return top;
  }

 private:
  static constexpr std::uint64_t kRing = 4096;
  static constexpr std::uint64_t kLast = std::uint64_t(1) << 62;

  void append(std::vector<OpenEntry>& entries, const OpenEntry& entry) {
    const std::size_t before = entries.capacity();
    entries.push_back(entry);
    capacity_ += entries.capacity() - before;
  }

  std::uint64_t bucket_of(double f) const {
    const double b = f / width_;
    // Keys are >= 0; a negative one counts as the first bucket, and huge or non-finite keys all
    // go to the last, in heap order among themselves.
    if (!(b > 0.0)) return std::isnan(b) ? kLast : 0;
    return b < double(kLast) ? std::uint64_t(b) : kLast;
  }

  // Makes the next non-empty bucket current (heap_ is empty and some entry waits).
  void advance() {
    if (in_ring_ == 0) {
      // Jump to the far heap's first bucket.
      current_ = bucket_of(far_.front().f) - 1;
    }
    do {
      ++current_;
      // Entries of the far heap whose bucket the ring now covers move into it.
      while (!far_.empty() && bucket_of(far_.front().f) - current_ < kRing) {
        const std::uint64_t bucket = bucket_of(far_.front().f);
        std::pop_heap(far_.begin(), far_.end(), LowerPriority{});
        append(ring_[bucket % kRing], far_.back());
        ++in_ring_;
        far_.pop_back();
      }
    } while (ring_[current_ % kRing].empty());
    std::vector<OpenEntry>& slot = ring_[current_ % kRing];
    in_ring_ -= slot.size();
    heap_.swap(slot);
    // The finished bucket's buffer (now in the slot, empty) is freed rather than kept: every
    // slot keeping the largest buffer it ever held made the ring hold several times the live
    // entries (issue 16: about 700 MB of the 1.85 GB of downtown at 2 m).
    capacity_ -= slot.capacity();
    std::vector<OpenEntry>().swap(slot);
    std::make_heap(heap_.begin(), heap_.end(), LowerPriority{});
  }

  double width_;
  std::uint64_t current_ = 0;
  std::vector<OpenEntry> heap_;  // bucket current_, a heap
  // Bucket b, current_ < b < current_ + kRing, at ring_[b % kRing].
  std::vector<std::vector<OpenEntry>> ring_;
  std::size_t in_ring_ = 0;
  std::vector<OpenEntry> far_;  // buckets from current_ + kRing on, a heap
  std::size_t size_ = 0;
  std::size_t capacity_ = 0;  // entries the buffers above can hold
};

}  // namespace corridor::internal
