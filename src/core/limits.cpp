// Limits::for_this_process (facet/facet.h): SPEC §2's default limits, lowered to the memory the
// process may really use.
#include "core/limits.h"

#include <algorithm>
#include <cstdint>
#include <fstream>
#include <string>

#ifndef _WIN32
#include <sys/resource.h>
#include <unistd.h>
#endif

namespace facet {
namespace {

// The least of the address-space limit, the cgroup (v2) memory limit and physical memory, or
// UINT64_MAX where none is known.
uint64_t usable_memory() {
  uint64_t usable = UINT64_MAX;
#ifndef _WIN32
  rlimit address_space{};
  if (getrlimit(RLIMIT_AS, &address_space) == 0 && address_space.rlim_cur != RLIM_INFINITY)
    usable = std::min<uint64_t>(usable, address_space.rlim_cur);
  std::ifstream cgroup("/sys/fs/cgroup/memory.max");
  std::string value;
  if (cgroup >> value && value != "max") {
    try {
      usable = std::min<uint64_t>(usable, std::stoull(value));
    } catch (const std::exception&) {
      // Not a number: no limit known from there.
    }
  }
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGESIZE);
  if (pages > 0 && page > 0) usable = std::min<uint64_t>(usable, uint64_t(pages) * uint64_t(page));
#endif
  return usable;
}

}  // namespace

Limits Limits::for_this_process() {
  Limits limits;
  const uint64_t usable = usable_memory();
  if (usable == UINT64_MAX) return limits;
  const uint64_t share = usable / 4;
  limits.max_texture_bytes_total = std::min(limits.max_texture_bytes_total, share);
  limits.max_triangles = std::min(limits.max_triangles, share / kBytesPerTriangle);
  limits.max_materials = std::min(limits.max_materials, share / kBytesPerMaterial);
  limits.max_frame_bytes = std::min(limits.max_frame_bytes, usable / 2);  // the largest one
  return limits;
}

}  // namespace facet
