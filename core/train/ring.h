// The one bounded buffer of every trainer's replay: first in, first out, the oldest item dropped
// once it holds `capacity` items (none kept with capacity 0). Item i is the i-th oldest, so a
// draw of indices picks the same items whatever order they were pushed in before the bound.
#pragma once

#include <cstddef>
#include <deque>
#include <utility>

namespace camx {

template <class T>
class Ring {
 public:
  explicit Ring(size_t capacity = 0) : capacity_(capacity) {}
  void push(T item) {
    if (capacity_ == 0) return;
    if (items_.size() == capacity_) items_.pop_front();
    items_.push_back(std::move(item));
  }
  size_t size() const { return items_.size(); }
  bool empty() const { return items_.empty(); }
  size_t capacity() const { return capacity_; }
  const T& at(size_t i) const { return items_[i]; }
  const T& operator[](size_t i) const { return items_[i]; }
  void clear() { items_.clear(); }
  auto begin() const { return items_.begin(); }
  auto end() const { return items_.end(); }

 private:
  size_t capacity_;
  std::deque<T> items_;
};

}  // namespace camx
