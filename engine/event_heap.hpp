#pragma once
// An indexed binary min-heap with one entry per particle, keyed by the time of that
// particle's next event. Lazy invalidation (DynamO) means an entry is only ever moved,
// never searched for.
#include <cstdint>
#include <vector>

namespace riser {

class EventHeap {
 public:
  // Rebuilds the heap from one key per item (Floyd's O(n) heapify).
  void build(const std::vector<double>& keys);
  // Moves item i to its new key.
  void update(int i, double key);
  int top() const { return heap_[0]; }
  double top_key() const { return key_[heap_[0]]; }
  double key(int i) const { return key_[i]; }
  bool empty() const { return heap_.empty(); }
  std::size_t size() const { return heap_.size(); }

 private:
  void sift_up(int pos);
  void sift_down(int pos);
  bool less(int a, int b) const {
    // Ties broken by item index so the order never depends on history.
    return key_[a] < key_[b] || (key_[a] == key_[b] && a < b);
  }
  void place(int pos, int item) {
    heap_[pos] = item;
    pos_[item] = pos;
  }

  std::vector<int> heap_;   // heap position -> item
  std::vector<int> pos_;    // item -> heap position
  std::vector<double> key_; // item -> key
};

}  // namespace riser
