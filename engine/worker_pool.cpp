#include "engine/worker_pool.hpp"

#include <algorithm>
#include <exception>

namespace riser {

WorkerPool::WorkerPool(int threads, std::chrono::microseconds spin_wait)
    : parts_(static_cast<std::size_t>(std::max(threads, 1))), spin_wait_(spin_wait) {
  // parts_ is fixed before any worker starts: a worker reading workers_.size() while the
  // constructor still fills it would see a partial count.
  workers_.reserve(parts_ - 1);
  for (std::size_t k = 1; k < parts_; ++k) workers_.emplace_back([this, k] { work(k); });
}

WorkerPool::~WorkerPool() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  for (auto& w : workers_) w.join();
}

int WorkerPool::automatic_threads() {
  // Beyond a handful of threads the riser's per-step loops are too short to share.
  return static_cast<int>(std::clamp(std::thread::hardware_concurrency(), 1u, 4u));
}

void WorkerPool::for_each_chunk(std::size_t n, const Chunk& body, std::size_t min_parallel) {
  const std::size_t parts = parts_;
  if (parts == 1 || n < std::max<std::size_t>(min_parallel, parts)) {
    if (n > 0) body(0, n);
    return;
  }
  body_ = &body;
  n_ = n;
  pending_.store(static_cast<int>(parts - 1));
  generation_.fetch_add(1);
  // A worker that went to sleep counted itself under the mutex before it last looked at
  // generation_, so either it sees the new generation or it is counted here.
  if (sleepers_.load() > 0) {
    std::lock_guard lock(mutex_);
    wake_.notify_all();
  }
  // The workers hold a pointer to body: a failure on the caller waits for them before it
  // leaves (a step that fails, say, throws from the events beside a worker's task).
  std::exception_ptr failure;
  try {
    body(0, n / parts);
  } catch (...) {
    failure = std::current_exception();
  }
  while (pending_.load() != 0) std::this_thread::yield();
  if (failure) std::rethrow_exception(failure);
}

void WorkerPool::for_each_part(std::size_t n, const Part& body, std::size_t min_parallel) {
  // Chunk k starts at n k / parts (work() below), so its begin names it; a loop run on the
  // caller alone (the whole range) is part 0.
  const std::size_t parts = parts_;
  for_each_chunk(
      n,
      [&](std::size_t begin, std::size_t end) {
        std::size_t part = 0;
        while (end - begin < n && part + 1 < parts && n * (part + 1) / parts <= begin) ++part;
        body(part, begin, end);
      },
      min_parallel);
}

void WorkerPool::for_each_fixed_part(std::size_t n, std::size_t parts, const Part& body, std::size_t min_parallel) {
  auto run_parts = [&](std::size_t first, std::size_t last) {
    for (std::size_t p = first; p < last; ++p) body(p, n * p / parts, n * (p + 1) / parts);
  };
  if (parts_ == 1 || n < min_parallel) {
    run_parts(0, parts);
    return;
  }
  // One chunk per thread, thread t taking parts [parts t / threads, parts (t + 1) / threads).
  const std::size_t threads = parts_;
  for_each_chunk(
      threads,
      [&](std::size_t begin, std::size_t end) {
        for (std::size_t t = begin; t < end; ++t) run_parts(parts * t / threads, parts * (t + 1) / threads);
      },
      0);
}

void WorkerPool::side_by_side(const std::function<void()>& mine, const std::function<void()>& theirs) {
  if (parts_ == 1) {
    mine();
    theirs();
    return;
  }
  // One chunk per thread: the caller's is [0, 1), the first worker's [1, 2).
  for_each_chunk(
      parts_,
      [&](std::size_t begin, std::size_t) {
        if (begin == 0) mine();
        if (begin == 1) theirs();
      },
      0);
}

bool WorkerPool::wait_for_work(std::uint64_t seen) {
  const auto deadline = std::chrono::steady_clock::now() + spin_wait_;
  for (int k = 0;; ++k) {
    if (stopping_.load()) return false;
    if (generation_.load() != seen) return true;
    if ((k & 63) == 63 && std::chrono::steady_clock::now() > deadline) break;
    std::this_thread::yield();
  }
  std::unique_lock lock(mutex_);
  sleepers_.fetch_add(1);
  wake_.wait(lock, [&] { return stopping_.load() || generation_.load() != seen; });
  sleepers_.fetch_sub(1);
  return !stopping_.load();
}

void WorkerPool::work(std::size_t index) {
  std::uint64_t seen = 0;
  const std::size_t parts = parts_;
  while (wait_for_work(seen)) {
    seen = generation_.load();
    const std::size_t n = n_;
    const std::size_t begin = n * index / parts, end = n * (index + 1) / parts;
    if (end > begin) (*body_)(begin, end);
    pending_.fetch_sub(1);
  }
}

}  // namespace riser
