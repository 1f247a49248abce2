#include "engine/event_heap.hpp"

namespace riser {

void EventHeap::build(const std::vector<double>& keys) {
  const int n = static_cast<int>(keys.size());
  heap_.resize(n);
  pos_.resize(n);
  for (int i = 0; i < n; ++i) place(i, {keys[i], i});
  for (int p = (n - 2) / kArity; p >= 0 && n > 1; --p) sift_down(p, heap_[p]);
}

void EventHeap::update(int i, double key) {
  const int pos = pos_[i];
  const Entry e{key, i};
  if (less(e, heap_[pos])) {
    sift_up(pos, e);
  } else {
    sift_down(pos, e);
  }
}

void EventHeap::sift_up(int pos, Entry e) {
  while (pos > 0) {
    const int parent = (pos - 1) / kArity;
    if (!less(e, heap_[parent])) break;
    place(pos, heap_[parent]);
    pos = parent;
  }
  place(pos, e);
}

void EventHeap::sift_down(int pos, Entry e) {
  const int n = static_cast<int>(heap_.size());
  while (true) {
    const int first = kArity * pos + 1;
    if (first >= n) break;
    const int last = first + kArity < n ? first + kArity : n;
    int best = first;
    for (int c = first + 1; c < last; ++c)
      if (less(heap_[c], heap_[best])) best = c;
    if (!less(heap_[best], e)) break;
    place(pos, heap_[best]);
    pos = best;
  }
  place(pos, e);
}

}  // namespace riser
