// Replays every input in fuzz/corpus/<target>/ and fuzz/regressions/<target>/ (the inputs that
// once crashed a fuzzer, kept after the fix) through the same entry points the fuzzers run
// (fuzz/fuzz_targets.h), in the normal build: each must return, which it does only when facet
// neither crashes nor throws anything but an InputError. Under the asan preset this is the
// fuzzers' sanitizer check too.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "fuzz_targets.h"

namespace fs = std::filesystem;

namespace {

std::vector<uint8_t> read_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

class FuzzReplay : public ::testing::TestWithParam<facet::fuzz::Target> {};

TEST_P(FuzzReplay, EveryKeptInputRuns) {
  const facet::fuzz::Target target = GetParam();
  int replayed = 0;
  for (const char* kind : {"corpus", "regressions"}) {
    const fs::path dir = fs::path(FACET_FUZZ_DIR) / kind / target.name;
    if (!fs::is_directory(dir)) continue;
    for (const auto& entry : fs::directory_iterator(dir)) {
      if (!entry.is_regular_file()) continue;
      SCOPED_TRACE(entry.path().string());
      const std::vector<uint8_t> bytes = read_bytes(entry.path());
      EXPECT_NO_THROW(target.run(bytes.data(), bytes.size()));
      ++replayed;
    }
  }
  EXPECT_GT(replayed, 0) << "no corpus for fuzz target " << target.name;
}

INSTANTIATE_TEST_SUITE_P(Targets, FuzzReplay, ::testing::ValuesIn(facet::fuzz::kTargets),
                         [](const auto& info) { return std::string(info.param.name); });

}  // namespace
