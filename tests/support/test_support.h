// Helpers shared by every test binary: where the shared assets are, and skipping cleanly
// (or failing, under FACET_REQUIRE_ASSETS=1) when they are absent.
#pragma once

#include <gtest/gtest.h>

#include <string>

namespace facet::test {

// Absolute path of a file under ../shared (e.g. "assets/spot/spot_texture.png").
std::string shared_path(const std::string& relative);

// True when ../shared/assets exists. Tests call FACET_REQUIRE_ASSETS_OR_SKIP() first.
bool assets_available();
bool assets_required();

// True in a build with a sanitizer, which reserves terabytes of address space (so an RLIMIT_AS
// cannot apply) and runs many times slower: absolute time bounds are for release builds.
constexpr bool kSanitizerBuild =
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
    true;
#else
    false;
#endif

// A fresh empty folder for one test's outputs, under the build tree.
std::string scratch_dir(const std::string& test_name);

}  // namespace facet::test

#define FACET_REQUIRE_ASSETS_OR_SKIP()                                                    \
  do {                                                                                    \
    if (!::facet::test::assets_available()) {                                             \
      if (::facet::test::assets_required()) FAIL() << "../shared/assets is missing";      \
      GTEST_SKIP() << "../shared/assets is missing: skipped (set FACET_REQUIRE_ASSETS=1 " \
                      "to fail instead)";                                                 \
    }                                                                                     \
  } while (0)
