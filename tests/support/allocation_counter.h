// A test binary that links allocation_counter.cpp has its global operator new replaced by one
// that counts, while a Counting scope is open, the allocations made and the bytes asked for (by
// every thread). Tests bound a piece of work by the memory it takes, which is the same on any
// machine and in any build, instead of by how long it runs.
#pragma once

#include <cstdint>

namespace facet::test {

struct AllocationCount {
  long allocations = 0;
  uint64_t bytes = 0;
};

// Counts from construction to count(); scopes do not nest.
class Counting {
 public:
  Counting();
  ~Counting();
  Counting(const Counting&) = delete;
  Counting& operator=(const Counting&) = delete;
  // What was allocated since construction; counting stops here.
  AllocationCount count();
};

}  // namespace facet::test
