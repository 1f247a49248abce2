#include "engine/calendar_queue.hpp"

#include <algorithm>
#include <cmath>

namespace riser {

void CalendarQueue::build(const std::vector<double>& keys, double horizon) {
  const int n = static_cast<int>(keys.size());
  ++epoch_;
  horizon_ = horizon;
  node_.resize(n);
  overflow_prev_.resize(n);
  overflow_head_ = -1;
  count_in_year_ = 0;
  current_ = 0;
  min_item_ = -1;
  min_valid_ = false;
  // Width from the density of the earliest keys: about two entries per bucket there.
  sample_.clear();
  for (int i = n - 1; i >= 0; --i) {
    node_[i] = {keys[i], -1, kBeyondHorizon};
    if (keys[i] <= horizon && keys[i] < kInfinity) sample_.push_back(keys[i]);
  }
  const int near = static_cast<int>(sample_.size());
  buckets_ = std::max(16, 2 * near);
  head_.assign(buckets_, -1);
  if (sample_.empty()) {
    year_start_ = 0.0;
    width_ = 1.0;
  } else {
    const std::size_t q = std::min(sample_.size() - 1, std::max<std::size_t>(8, sample_.size() / 10));
    std::nth_element(sample_.begin(), sample_.begin() + q, sample_.end());
    year_start_ = *std::min_element(sample_.begin(), sample_.begin() + q + 1);
    const double span = sample_[q] - year_start_;
    width_ = q > 0 && span > 0.0 ? 2.0 * span / static_cast<double>(q) : 1.0;
    if (!std::isfinite(width_) || width_ <= 0.0) width_ = 1.0;
  }
  set_width(width_);
  pops_this_year_ = 0;
  // In reverse, so that each list runs in index order (the order does not matter for the
  // pops, which compare keys and indices, only for a repeatable layout).
  for (int i = n - 1; i >= 0; --i)
    if (keys[i] <= horizon) link(i, bucket_for(keys[i]));
}

void CalendarQueue::set_width(double width) {
  // Wide enough that its inverse is finite (a zero offset times infinity is no number).
  width_ = std::max(width, 1e-300);
  inverse_width_ = 1.0 / width_;
}

int CalendarQueue::bucket_for(double key) const {
  // A product, not a quotient: monotone in the key all the same, which is all the order
  // of the buckets needs.
  const double offset = (key - year_start_) * inverse_width_;
  if (!(offset < static_cast<double>(buckets_))) return kOverflow;
  // A key before the current bucket (round-off before "now") joins the current bucket;
  // every key in a later bucket is larger, so the order is kept.
  return offset < static_cast<double>(current_) ? current_ : static_cast<int>(offset);
}

void CalendarQueue::link(int i, int bucket) {
  if (bucket == kBeyondHorizon) {
    node_[i].bucket = kBeyondHorizon;
    return;
  }
  node_[i].bucket = bucket;
  if (bucket == kOverflow) {
    node_[i].next = overflow_head_;
    overflow_prev_[i] = -1;
    if (overflow_head_ >= 0) overflow_prev_[overflow_head_] = i;
    overflow_head_ = i;
    return;
  }
  // A year's bucket is linked one way: linking touches the head and i alone, not the
  // entry it displaces (beyond the caches, a write to a line of its own).
  node_[i].next = head_[bucket];
  head_[bucket] = i;
  ++count_in_year_;
}

void CalendarQueue::unlink(int i) {
  const int b = node_[i].bucket;
  if (b == kBeyondHorizon) return;
  const int after = node_[i].next;
  if (b == kOverflow) {
    // The overflow list can be long: linked both ways, the links back on the side.
    const int before = overflow_prev_[i];
    (before >= 0 ? node_[before].next : overflow_head_) = after;
    if (after >= 0) overflow_prev_[after] = before;
    return;
  }
  // A bucket holds about two entries: the walk to i is short (a crowded one is split when
  // it comes up, rescan_current).
  int* link = &head_[b];
  while (*link != i) link = &node_[*link].next;
  *link = after;
  --count_in_year_;
}

void CalendarQueue::update(int i, double key) {
  const bool was_min = i == min_item_;
  if (was_min) ++pops_this_year_;  // the driver moves the top once it has handled it
  unlink(i);
  node_[i].key = key;
  const int b = key <= horizon_ ? bucket_for(key) : kBeyondHorizon;
  link(i, b);
  if (was_min) {
    min_valid_ = false;
  } else if (min_valid_ && b == current_ && (min_item_ < 0 || less(i, min_item_))) {
    min_item_ = i;
  }
}

bool CalendarQueue::rescan_current() {
  min_item_ = -1;
  int count = 0;
  for (int j = head_[current_]; j >= 0; j = node_[j].next, ++count)
    if (min_item_ < 0 || less(j, min_item_)) min_item_ = j;
  entries_scanned_ += static_cast<std::uint64_t>(count);
  min_valid_ = true;
  // A crowded bucket would be scanned again at every pop, O(n) each: one item far faster
  // than the rest (a particle between two walls), or keys in a tight cluster. Narrower
  // buckets from its minimum spread the crowd; equal keys cannot be spread, hence the test
  // that the width at least halves (which also bounds how often this repeats).
  constexpr int kCrowded = 32;
  if (count <= kCrowded) return true;
  double largest = -kInfinity;
  for (int j = head_[current_]; j >= 0; j = node_[j].next) largest = std::max(largest, node_[j].key);
  const double start = node_[min_item_].key;
  const double width = 2.0 * (largest - start) / static_cast<double>(count);
  if (!(width > 0.0 && width < 0.5 * width_)) return true;
  start_year(start, width);
  return false;
}

void CalendarQueue::settle() {
  while (true) {
    if (!min_valid_ && !rescan_current()) continue;
    if (min_item_ >= 0) return;
    if (count_in_year_ > 0) {  // a later bucket of this year holds the minimum
      do ++current_; while (head_[current_] < 0);
      min_valid_ = false;
      continue;
    }
    // This year is empty: the next starts at the earliest overflow key, with a width from
    // the rate observed this year.
    double earliest = kInfinity;
    for (int j = overflow_head_; j >= 0; j = node_[j].next) earliest = std::min(earliest, node_[j].key);
    if (!(earliest < kInfinity)) return;  // only "never" keys: top_key() is infinite
    double width = width_;
    if (pops_this_year_ > 0) width = 2.0 * width_ * buckets_ / static_cast<double>(pops_this_year_);
    start_year(earliest, width);
  }
}

void CalendarQueue::move_all_to_overflow() {
  for (int b = 0; b < buckets_; ++b) {
    while (head_[b] >= 0) {
      const int j = head_[b];
      unlink(j);
      link(j, kOverflow);
    }
  }
}

void CalendarQueue::start_year(double year_start, double width) {
  move_all_to_overflow();
  ++epoch_;
  year_start_ = year_start;
  set_width(width);
  current_ = 0;
  pops_this_year_ = 0;
  for (int j = overflow_head_; j >= 0;) {
    const int after = node_[j].next;
    const int b = bucket_for(node_[j].key);
    if (b != kOverflow) {
      unlink(j);
      link(j, b);
    }
    j = after;
  }
  min_valid_ = false;
}

}  // namespace riser
