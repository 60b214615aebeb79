// Fork-join over an index range: work(i) for every i in [0, count), taken one at a time from a
// shared atomic counter by `threads` threads (the caller is one of them). work(i, worker) is
// also told which of the threads runs it (0..threads-1; the caller is 0), for scratch memory
// of its own. Each index is one independent unit (a tile, a row band), so results never depend
// on which thread ran it.
//
// The threads are a fixed pool (SPEC §6), started on first use and grown to the largest count
// asked for, so a frame's many stages start no threads and allocate nothing. A job takes the
// pool's mutex only to post itself and to learn that its helpers finished; items are claimed
// with one atomic increment each. A parallel_for issued while another is running (from a second
// render thread, or from inside a work item) runs on its caller alone: the same results, no
// deadlock.
#pragma once

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <mutex>
#include <thread>
#include <type_traits>
#include <vector>

#include "core/float_mode.h"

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
    {
      std::lock_guard<std::mutex> lock(mutex_);
      // A new worker starts from the generation before this job's, so it takes this job too.
      while (int(workers_.size()) < helpers)
        workers_.emplace_back(
            [this, index = int(workers_.size()), seen = generation_] { serve(index, seen); });
      job_ = job;
      remaining_ = helpers;
      ++generation_;
    }
    wake_.notify_all();
    job.execute(0);
    std::unique_lock<std::mutex> lock(mutex_);
    finished_.wait(lock, [&] { return remaining_ == 0; });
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

  void serve(int index, uint64_t seen) {
    set_denormals_are_zero();  // the frame's mode (core/float_mode.h): these threads only render
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
      wake_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation_;
      if (index >= job_.helpers) continue;  // not asked this time
      const Job job = job_;
      lock.unlock();
      job.execute(index + 1);
      lock.lock();
      if (--remaining_ == 0) finished_.notify_one();
    }
  }

  std::mutex submit_;  // held by the job in flight
  std::mutex mutex_;   // guards everything below
  std::condition_variable wake_, finished_;
  std::vector<std::thread> workers_;
  Job job_;
  uint64_t generation_ = 0;
  int remaining_ = 0;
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
