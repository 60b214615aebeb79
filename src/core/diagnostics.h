// Errors and warnings about input, in the one format SPEC §2 fixes:
//   error: FILE[:LINE]: what is wrong        (exit code 2)
//   warning: FILE[:LINE]: what is wrong      (exit code 0, or 2 with --strict)
#pragma once

#include <string>
#include <vector>

#include "facet/facet.h"

namespace facet {

// Formats "FILE[:LINE]: message" ("message" alone when no file is at fault).
std::string locate(const std::string& file, int line, const std::string& message);

// InputError (bad or over-limit input, exit 2) is part of the public API: facet/facet.h.

// Collects the warnings of one load. With strict set, the first warning is thrown as an
// InputError instead, which is how --strict turns every warning into an error. A hostile file
// can raise a warning per line (an unknown name on each of millions of usemtl lines), so only
// the first kMaxKept are kept, followed by one line that counts the rest: what the warnings
// cost is bounded (about a kilobyte each) whatever the input.
class Diagnostics {
 public:
  static constexpr size_t kMaxKept = 1000;

  explicit Diagnostics(bool strict = false) : strict_(strict) {}
  void warn(const std::string& file, int line, const std::string& message);
  const std::vector<std::string>& warnings() const { return warnings_; }
  bool strict() const { return strict_; }

 private:
  bool strict_;
  size_t not_kept_ = 0;
  std::vector<std::string> warnings_;  // each already "FILE[:LINE]: message"
};

}  // namespace facet
