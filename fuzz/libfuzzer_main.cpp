// The libFuzzer entry of one fuzz target: CMake compiles this file once per target with
// FACET_FUZZ_ENTRY set to that target's function in fuzz_targets.h.
#include "fuzz_targets.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return facet::fuzz::FACET_FUZZ_ENTRY(data, size);
}
