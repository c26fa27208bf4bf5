#pragma once
//! \file The priority queue of both decimation methods (internal): a 4-ary min-heap with lazy
//! deletion. Entries that went stale (a vertex changed since they were pushed) are skipped by the
//! caller when popped, and dropped in bulk by filter() when they outnumber the live ones. Half as
//! deep as a binary heap, with the children of a node side by side in memory: popping is most of a
//! decimation's time.

#include <algorithm>
#include <cstddef>
#include <utility>
#include <vector>

namespace core::decimation {

//! `IsBefore(a, b)` must be a strict total order, so that the pop order (and the result) is
//! deterministic.
template <class Entry, class IsBefore>
class QuaternaryHeap {
 public:
  void assign(std::vector<Entry> entries) {
    items_ = std::move(entries);
    if (items_.size() < 2) return;
    for (std::size_t i = (items_.size() - 2) / 4 + 1; i-- > 0;) sift_down(i);
  }
  bool empty() const { return items_.empty(); }
  std::size_t size() const { return items_.size(); }
  const Entry& top() const { return items_.front(); }
  void push(const Entry& e) {
    items_.push_back(e);
    std::size_t i = items_.size() - 1;
    while (i > 0) {
      const std::size_t parent = (i - 1) / 4;
      if (!before_(e, items_[parent])) break;
      items_[i] = items_[parent];
      i = parent;
    }
    items_[i] = e;
  }
  void pop() {
    items_.front() = items_.back();
    items_.pop_back();
    if (!items_.empty()) sift_down(0);
  }
  //! Keeps the entries `is_live` accepts.
  template <class F>
  void filter(F&& is_live) {
    std::vector<Entry> kept;
    kept.reserve(items_.size() / 2);
    for (const Entry& e : items_) {
      if (is_live(e)) kept.push_back(e);
    }
    assign(std::move(kept));
  }

 private:
  void sift_down(std::size_t i) {
    const Entry e = items_[i];
    const std::size_t n = items_.size();
    while (true) {
      const std::size_t first = 4 * i + 1;
      if (first >= n) break;
      std::size_t best = first;
      const std::size_t last = std::min(first + 4, n);
      for (std::size_t c = first + 1; c < last; ++c) {
        if (before_(items_[c], items_[best])) best = c;
      }
      if (!before_(items_[best], e)) break;
      items_[i] = items_[best];
      i = best;
    }
    items_[i] = e;
  }

  std::vector<Entry> items_;
  IsBefore before_;
};

}  // namespace core::decimation
