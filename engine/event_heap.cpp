#include "engine/event_heap.hpp"

namespace riser {

void EventHeap::build(const std::vector<double>& keys) {
  const int n = static_cast<int>(keys.size());
  key_ = keys;
  heap_.resize(n);
  pos_.resize(n);
  for (int i = 0; i < n; ++i) place(i, i);
  for (int p = n / 2 - 1; p >= 0; --p) sift_down(p);
}

void EventHeap::update(int i, double key) {
  const double old = key_[i];
  key_[i] = key;
  if (key < old) {
    sift_up(pos_[i]);
  } else {
    sift_down(pos_[i]);
  }
}

void EventHeap::sift_up(int pos) {
  const int item = heap_[pos];
  while (pos > 0) {
    const int parent = (pos - 1) / 2;
    if (!less(item, heap_[parent])) break;
    place(pos, heap_[parent]);
    pos = parent;
  }
  place(pos, item);
}

void EventHeap::sift_down(int pos) {
  const int n = static_cast<int>(heap_.size());
  const int item = heap_[pos];
  while (true) {
    int child = 2 * pos + 1;
    if (child >= n) break;
    if (child + 1 < n && less(heap_[child + 1], heap_[child])) ++child;
    if (!less(heap_[child], item)) break;
    place(pos, heap_[child]);
    pos = child;
  }
  place(pos, item);
}

}  // namespace riser
