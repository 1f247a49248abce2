#pragma once
// A calendar queue (Brown 1988) over particles, one entry each, keyed by the time of the
// particle's next event: O(1) moves where a heap pays O(log N) (a move walks the two or so
// entries of its old bucket), and the cost per event does not grow with N. Time is cut into
// buckets of width w_; a "year" of B buckets covers the near future and later keys wait in
// an overflow list until their year comes. The width is re-estimated every year from the
// observed event rate (about two entries per bucket).
//
// It pops in exactly the order of EventHeap, ties broken by item index, so the two are
// interchangeable and the heap serves as its reference in the tests.
//
// A horizon leaves the keys beyond it out altogether: a driver that rebuilds its
// predictions every step (the riser: forces change every velocity) only ever pops the few
// keys inside the step, and building the queue then costs a pass over the keys, not a
// bucket sort of all of them.
#include <cstdint>
#include <vector>

#include "engine/branchless.hpp"
#include "engine/huge_page_allocator.hpp"
#include "engine/prefetch.hpp"

namespace riser {

class CalendarQueue {
 public:
  // Keys above horizon are left out until the next build; top() and top_key() then see
  // only the keys at or below it.
  void build(const std::vector<double>& keys, double horizon = kInfinity);
  void update(int i, double key);
  int top() {
    settle();
    return min_item_;
  }
  double top_key() {
    settle();
    return min_item_ >= 0 ? node_[min_item_].key : kInfinity;
  }
  double key(int i) const { return node_[i].key; }
  std::size_t size() const { return node_.size(); }
  // For prefetching: the buckets are numbered from the year's first, the current one holds
  // the earliest keys, and epoch() changes whenever the numbering starts anew.
  int current_bucket() const { return current_; }
  std::uint64_t epoch() const { return epoch_; }
  int first_in_bucket(int b) const { return b < buckets_ ? head_[b] : -1; }
  int next_in_bucket(int i) const { return node_[i].next; }
  // Bucket b's entry after `skip` others, if the ones before it are in the cache (asked for
  // by the calls with smaller skips), so that the list is followed without waiting. How
  // long a bucket's list is, is a coin toss: a missing entry reads and asks for entry 0
  // instead of branching.
  void prefetch_entry_after(int b, int skip) const {
    int i = b < buckets_ ? head_[b] : -1;
    for (int k = 0; k < skip; ++k) i = next_or_none(i);
    prefetch(&node_[slot_or_zero(i)]);
  }
  // The entry after i in its bucket, -1 after the last and after none (-1).
  int next_or_none(int i) const { return node_[slot_or_zero(i)].next | (i >> 31); }
  // What update(i) reads first: i's entry.
  void prefetch_entry(int i) const { prefetch(&node_[i]); }
  // Entries looked at in finding the minima so far: about two a pop when the width fits.
  std::uint64_t entries_scanned() const { return entries_scanned_; }

 private:
  static constexpr double kInfinity = __builtin_huge_val();
  static constexpr int kOverflow = -1;
  static constexpr int kBeyondHorizon = -2;  // in no list

  bool less(int a, int b) const {
    return node_[a].key < node_[b].key || (node_[a].key == node_[b].key && a < b);
  }
  int bucket_for(double key) const;  // kOverflow beyond the current year
  void link(int i, int bucket);
  void unlink(int i);
  // Finds the current bucket's minimum; false, with new and narrower buckets, when the
  // bucket held too many entries.
  bool rescan_current();
  // Moves to the first non-empty bucket and caches its minimum.
  void settle();
  void start_year(double year_start, double width);
  void move_all_to_overflow();

  // One node per item, four to a cache line. A year's buckets are linked one way (link);
  // the overflow list both ways, with its links back in overflow_prev_.
  struct Node {
    double key;
    int next, bucket;
  };
  // On huge pages once large (huge_page_allocator.hpp): a move reads a random entry and
  // head. The overflow's links back are read only by the rare moves out of it.
  LargeVector<Node> node_;
  std::vector<int> overflow_prev_;
  LargeVector<int> head_;       // per bucket
  int overflow_head_ = -1;
  int buckets_ = 1;
  double width_ = 1.0, inverse_width_ = 1.0;
  void set_width(double width);
  double horizon_ = kInfinity;
  std::vector<double> sample_;  // scratch of build()
  double year_start_ = 0.0;     // time at the start of bucket 0 of this year
  int current_ = 0;             // bucket holding the earliest keys
  int min_item_ = -1;           // cached minimum of the current bucket
  bool min_valid_ = false;
  std::uint64_t pops_this_year_ = 0;
  int count_in_year_ = 0;       // entries in buckets (not overflow)
  std::uint64_t epoch_ = 0;
  std::uint64_t entries_scanned_ = 0;
};

}  // namespace riser
