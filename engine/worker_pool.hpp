#pragma once
// A fixed set of threads that split a loop over [0, n) into contiguous chunks, one per
// thread, the caller taking the first. Loops run through it write only their own indices
// (or their own slots of a buffer reduced afterwards in index order), so results are the
// same bit for bit whatever the number of threads.
//
// A step of the riser shares several loops of a fraction of a millisecond each. Waking a
// sleeping thread costs about 30 us on this machine's virtual cores (BM_WorkerPoolRoundTrip),
// so an idle worker first waits spinning, yielding its core to any other runnable thread,
// for up to spin_wait, and only then sleeps.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace riser {

// Sums over particles that must not depend on the number of threads are split into this
// many fixed parts (WorkerPool::for_each_fixed_part), each summed in index order by one
// thread, and the parts then added in part order: two, as the machines this code is tuned
// for have two cores, whose caches each keep their own part.
inline constexpr std::size_t kFixedSumParts = 2;

class WorkerPool {
 public:
  using Chunk = std::function<void(std::size_t begin, std::size_t end)>;

  // threads counts the caller; 1 runs every loop on the caller alone.
  explicit WorkerPool(int threads, std::chrono::microseconds spin_wait = std::chrono::microseconds(3000));
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  int threads() const { return static_cast<int>(parts_); }

  // Runs body over [0, n) and returns when every chunk is done. Loops shorter than
  // min_parallel run on the caller: handing them over costs more than they do.
  static constexpr std::size_t kMinParallel = 1024;
  void for_each_chunk(std::size_t n, const Chunk& body, std::size_t min_parallel = kMinParallel);

  // for_each_chunk that also tells each chunk its number, part in [0, threads()), for
  // results kept per chunk (a maximum, a list) and combined afterwards in part order.
  using Part = std::function<void(std::size_t part, std::size_t begin, std::size_t end)>;
  void for_each_part(std::size_t n, const Part& body, std::size_t min_parallel = kMinParallel);

  // Splits [0, n) into `parts` chunks fixed by n and parts alone, part p being
  // [n p / parts, n (p + 1) / parts), and runs them over the threads, a thread taking a
  // contiguous run of parts (one each when the counts match). For results kept per part and
  // combined in part order that must not depend on the number of threads, such as sums
  // accumulated per part: with fewer threads than parts a thread runs several in turn.
  void for_each_fixed_part(std::size_t n, std::size_t parts, const Part& body, std::size_t min_parallel = kMinParallel);

  // Runs two independent tasks at once, `mine` on the caller and `theirs` on the first
  // worker, and returns when both are done; with one thread, one after the other. The
  // tasks must not touch the same data (and must not use the pool themselves).
  void side_by_side(const std::function<void()>& mine, const std::function<void()>& theirs);

  // The number of threads "auto" means on this machine.
  static int automatic_threads();

 private:
  void work(std::size_t index);
  bool wait_for_work(std::uint64_t seen);

  const std::size_t parts_;  // the caller and the workers
  std::vector<std::thread> workers_;
  std::chrono::microseconds spin_wait_;
  std::mutex mutex_;
  std::condition_variable wake_;
  const Chunk* body_ = nullptr;  // published by the release increment of generation_
  std::size_t n_ = 0;
  std::atomic<std::uint64_t> generation_{0};
  std::atomic<int> pending_{0};
  std::atomic<int> sleepers_{0};
  std::atomic<bool> stopping_{false};
};

}  // namespace riser
