#pragma once
// An indexed min-heap with one entry per particle, keyed by the time of that particle's
// next event. Keys live inside the heap entries, so a sift compares without chasing an
// index into another array; pos_ maps a particle to its entry. Lazy invalidation (DynamO)
// means an entry is only ever moved, never searched for.
#include <cstdint>
#include <vector>

namespace riser {

class EventHeap {
 public:
  // Rebuilds the heap from one key per item (Floyd's O(n) heapify).
  void build(const std::vector<double>& keys);
  // Moves item i to its new key.
  void update(int i, double key);
  int top() const { return heap_[0].item; }
  double top_key() const { return heap_[0].key; }
  double key(int i) const { return heap_[pos_[i]].key; }
  bool empty() const { return heap_.empty(); }
  std::size_t size() const { return heap_.size(); }

 private:
  // Four children per node: half the depth of a binary heap, and the four keys compared at
  // each level share one or two cache lines.
  static constexpr int kArity = 4;
  struct Entry {
    double key;
    int item;
  };
  static bool less(const Entry& a, const Entry& b) {
    // Ties broken by item index so the order never depends on history.
    return a.key < b.key || (a.key == b.key && a.item < b.item);
  }
  void sift_up(int pos, Entry e);
  void sift_down(int pos, Entry e);
  void place(int pos, const Entry& e) {
    heap_[pos] = e;
    pos_[e.item] = pos;
  }

  std::vector<Entry> heap_;
  std::vector<int> pos_;  // item -> heap position
};

}  // namespace riser
