// Private to the search module: storage that grows with what a search reaches, not with the
// lattice (issue 16: city-scale maps).
//
// A search over a city touches a corridor of the lattice. Dense tables sized by nodes x mode
// pairs (the state table, the static clearance bits) cost their full size whatever the search
// reaches, and one vector of labels doubles (and copies) as it grows, holding up to twice what it
// needs. Here:
//  - `PagedTable<T>` maps a dense index (a state, a node) to a value, allocating a page of
//    2^kPageBits values on the first write into it; reads of untouched pages return the default
//    without allocating. Its memory is the pages the search wrote into.
//  - `PagedVector<T>` is a vector in pages of 2^kPageBits elements: push_back never moves an
//    element, so references stay valid while it grows, and its memory is at most one page more
//    than its elements; `SlotPool<T>` is one whose released slots are reused.
//
// Both are deterministic (no hashing, no addresses in the order of anything). Not thread-safe.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

namespace corridor::internal {

template <class T, int kPageBits>
class PagedTable {
 public:
  static constexpr std::size_t kPageSize = std::size_t(1) << kPageBits;

  PagedTable(std::size_t size, const T& fill)
      : fill_(fill), pages_((size + kPageSize - 1) >> kPageBits) {}

  T get(std::size_t index) const {
    const std::unique_ptr<T[]>& page = pages_[index >> kPageBits];
    return page ? page[index & (kPageSize - 1)] : fill_;
  }
  // The value at `index`, writable; allocates its page (filled with the default) on first use.
  T& at(std::size_t index) {
    std::unique_ptr<T[]>& page = pages_[index >> kPageBits];
    if (!page) {
      page = std::make_unique_for_overwrite<T[]>(kPageSize);
      for (std::size_t i = 0; i < kPageSize; ++i) page[i] = fill_;
      ++allocated_;
    }
    return page[index & (kPageSize - 1)];
  }
  void set(std::size_t index, const T& value) { at(index) = value; }

  std::size_t bytes() const {
    return allocated_ * kPageSize * sizeof(T) + pages_.capacity() * sizeof(pages_[0]);
  }

 private:
  T fill_;
  std::vector<std::unique_ptr<T[]>> pages_;
  std::size_t allocated_ = 0;
};

template <class T, int kPageBits>
class PagedVector {
 public:
  static constexpr std::size_t kPageSize = std::size_t(1) << kPageBits;

  std::size_t size() const { return size_; }
  T& operator[](std::size_t i) { return pages_[i >> kPageBits][i & (kPageSize - 1)]; }
  const T& operator[](std::size_t i) const { return pages_[i >> kPageBits][i & (kPageSize - 1)]; }

  // Appends a value-initialized element (elements are never removed, so a page's slots are
  // fresh from its allocation) and returns it.
  T& emplace_back() {
    if ((size_ >> kPageBits) == pages_.size()) pages_.push_back(std::make_unique<T[]>(kPageSize));
    return (*this)[size_++];
  }
  void push_back(const T& value) { emplace_back() = value; }

  std::size_t bytes() const {
    return pages_.size() * kPageSize * sizeof(T) + pages_.capacity() * sizeof(pages_[0]);
  }

 private:
  std::vector<std::unique_ptr<T[]>> pages_;
  std::size_t size_ = 0;
};

// Values in pages that never move (a PagedVector), with the slots of released ones reused
// first (last released, first reused: deterministic): the beliefs a search still needs.
template <class T, int kPageBits>
class SlotPool {
 public:
  std::uint32_t acquire() {
    if (!free_.empty()) {
      const std::uint32_t slot = free_.back();
      free_.pop_back();
      return slot;
    }
    records_.emplace_back();
    return std::uint32_t(records_.size() - 1);
  }
  void release(std::uint32_t slot) { free_.push_back(slot); }
  T& operator[](std::uint32_t slot) { return records_[slot]; }
  const T& operator[](std::uint32_t slot) const { return records_[slot]; }
  std::size_t bytes() const { return records_.bytes() + free_.capacity() * sizeof(std::uint32_t); }

 private:
  PagedVector<T, kPageBits> records_;
  std::vector<std::uint32_t> free_;
};

}  // namespace corridor::internal
