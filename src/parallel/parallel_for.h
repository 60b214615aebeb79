// Fork-join over an index range: work(i) for every i in [0, count), taken one at a time from a
// shared atomic counter by `threads` threads (the caller is one of them). work(i, worker) is
// also told which of the threads runs it (0..threads-1; the caller is 0), for scratch memory
// of its own. Each index is one independent unit (a tile, a row band), so results never depend
// on which thread ran it.
//
// The threads are a fixed pool (SPEC §6), started on first use and grown to the largest count
// asked for, so a frame's many stages start no threads and allocate nothing. A job takes the
// pool's mutex only to post itself; items are claimed with one atomic increment each. A
// parallel_for issued while another is running (from a second render thread, or from inside a
// work item) runs on its caller alone: the same results, no deadlock.
//
// A frame is a few dozen short jobs (vertex, setup, bin, tiles; per shadow face too),
// microseconds apart. Waking a thread blocked on a condition variable costs tens of
// microseconds on a virtual machine, more than many of these jobs take, so a worker that
// finishes spins for kSpin before it sleeps, and the caller spins the same while its helpers
// finish: between the jobs of one frame nobody sleeps, and an idle pool (between frames of a
// viewer, after a render) sleeps after kSpin.
#pragma once

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <thread>
#include <type_traits>
#include <vector>

#include "core/float_mode.h"

#if defined(__x86_64__) || defined(_M_X64) || defined(__i386__)
#include <immintrin.h>
#endif

namespace facet {

class WorkerPool {
 public:
  WorkerPool() = default;
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;
  ~WorkerPool() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    wake_.notify_all();
    for (std::thread& worker : workers_) worker.join();
  }

  template <typename Work>
  void run(int count, int threads, const Work& work) {
    const int helpers = std::min(threads, count) - 1;
    std::unique_lock<std::mutex> busy(submit_, std::try_to_lock);
    if (helpers <= 0 || !busy.owns_lock()) {
      for (int i = 0; i < count; ++i) invoke<Work>(&work, i, 0);
      return;
    }
    std::atomic<int> next{0};
    Job job{&invoke<Work>, &work, &next, count, helpers};
    bool sleeping;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      // A new worker starts from the generation before this job's, so it takes this job too.
      while (int(workers_.size()) < helpers)
        workers_.emplace_back(
            [this, index = int(workers_.size()), seen = generation_] { serve(index, seen); });
      job_ = job;
      remaining_.store(helpers, std::memory_order_relaxed);
      posted_.store(++generation_, std::memory_order_release);
      sleeping = sleepers_ > 0;
    }
    if (sleeping) wake_.notify_all();
    job.execute(0);
    if (spin_until([&] { return remaining_.load(std::memory_order_acquire) == 0; })) return;
    std::unique_lock<std::mutex> lock(mutex_);
    caller_waiting_ = true;
    finished_.wait(lock, [&] { return remaining_.load(std::memory_order_acquire) == 0; });
    caller_waiting_ = false;
  }

 private:
  struct Job {
    void (*call)(const void* work, int index, int worker) = nullptr;
    const void* work = nullptr;
    std::atomic<int>* next = nullptr;
    int count = 0;
    int helpers = 0;  // workers 0..helpers-1 take part
    void execute(int worker) const {
      for (int i = (*next)++; i < count; i = (*next)++) call(work, i, worker);
    }
  };

  template <typename Work>
  static void invoke(const void* work, int index, int worker) {
    if constexpr (std::is_invocable_v<const Work&, int, int>)
      (*static_cast<const Work*>(work))(index, worker);
    else
      (*static_cast<const Work*>(work))(index);
  }

  // How long a thread with nothing to do polls before it blocks.
  static constexpr std::chrono::microseconds kSpin{200};

  // Polls `done` for up to kSpin; whether it became true.
  template <typename Done>
  static bool spin_until(const Done& done) {
    const auto deadline = std::chrono::steady_clock::now() + kSpin;
    for (;;) {
      for (int i = 0; i < 16; ++i) {
        if (done()) return true;
#if defined(__x86_64__) || defined(_M_X64) || defined(__i386__)
        _mm_pause();
#endif
      }
      if (std::chrono::steady_clock::now() > deadline) return false;
    }
  }

  void serve(int index, uint64_t seen) {
    set_denormals_are_zero();  // the frame's mode (core/float_mode.h): these threads only render
    for (;;) {
      spin_until([&] { return posted_.load(std::memory_order_acquire) != seen; });
      std::unique_lock<std::mutex> lock(mutex_);
      ++sleepers_;
      wake_.wait(lock, [&] { return stop_ || generation_ != seen; });
      --sleepers_;
      if (stop_) return;
      seen = generation_;
      if (index >= job_.helpers) continue;  // not asked this time
      const Job job = job_;
      lock.unlock();
      job.execute(index + 1);
      if (remaining_.fetch_sub(1, std::memory_order_acq_rel) == 1) {
        std::lock_guard<std::mutex> finish(mutex_);
        if (caller_waiting_) finished_.notify_one();
      }
    }
  }

  std::mutex submit_;  // held by the job in flight
  std::mutex mutex_;   // guards everything below but the atomics
  std::condition_variable wake_, finished_;
  std::vector<std::thread> workers_;
  Job job_;
  uint64_t generation_ = 0;
  std::atomic<uint64_t> posted_{0};  // generation_, for the workers' polling
  std::atomic<int> remaining_{0};    // helpers still executing the job in flight
  int sleepers_ = 0;                 // workers blocked on wake_
  bool caller_waiting_ = false;      // the job's caller is blocked on finished_
  bool stop_ = false;
};

inline WorkerPool& worker_pool() {
  static WorkerPool pool;
  return pool;
}

template <typename Work>
void parallel_for(int count, int threads, const Work& work) {
  worker_pool().run(count, threads, work);
}

}  // namespace facet
