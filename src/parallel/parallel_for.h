// Fork-join over an index range: work(i) for every i in [0, count), taken one at a time from a
// shared atomic counter by `threads` threads (the caller is one of them). Each index is one
// independent unit (a tile, a row band), so results never depend on which thread ran it.
#pragma once

#include <algorithm>
#include <atomic>
#include <thread>
#include <vector>

namespace facet {

template <typename Work>
void parallel_for(int count, int threads, const Work& work) {
  std::atomic<int> next{0};
  auto worker = [&] {
    for (int i = next++; i < count; i = next++) work(i);
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < std::min(threads, count); ++t) pool.emplace_back(worker);
  worker();
  for (std::thread& thread : pool) thread.join();
}

}  // namespace facet
