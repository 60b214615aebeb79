#!/usr/bin/env bash
# The sanitizer jobs of CI (issue 7): the whole test suite built with ASan + UBSan (preset asan,
# any report fails the test), then the parallel pipeline's tests (test_pipeline: tiles, setup
# chunks, shadow passes on std::thread) built with ThreadSanitizer (preset tsan). Quiet on
# success: a summary line each; on failure the log.
#   scripts/test-sanitizers.sh [asan] [tsan]      (both when none is named)
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=("$@")
[ ${#jobs[@]} -gt 0 ] || jobs=(asan tsan)
log=$(mktemp)
trap 'rm -f "$log"' EXIT
fail() {
  cat "$log"
  echo "$1" >&2
  exit 1
}
build() {  # preset
  { [ -f "build/$1/build.ninja" ] || cmake --preset "$1"; } >"$log" 2>&1 &&
    cmake --build --preset "$1" >>"$log" 2>&1 || fail "$1 build failed"
}
for job in "${jobs[@]}"; do
  start=$SECONDS
  case $job in
    asan)
      build asan
      # Left out: the mutation check of the golden thresholds (it tests the thresholds, not
      # facet's memory; the release suite runs it), the two window tests that drive the viewer
      # (a sanitized viewer draws under 1 frame/s, and their waits are hang guards sized for a
      # release build) and golden_wine (it compares two builds' arithmetic, facet.exe against
      # Linux; a sanitized build would only be slower). The golden tests run without leak
      # checking: their reference renderer is Mesa's llvmpipe, which leaks a little at exit
      # (facet's own leaks are checked by every other test).
      ctest --preset asan -j"$(nproc)" --timeout 1200 -LE 'golden|mutation' \
        -E '^(viewer_(keys|matches_render)|golden_wine)$' >"$log" 2>&1 || fail "asan tests failed"
      summary=$(grep -E 'tests passed' "$log")
      skips=$(scripts/check-skips.sh "$log") || fail "asan: $skips"
      ASAN_OPTIONS=detect_leaks=0 ctest --preset asan -j"$(nproc)" --timeout 1200 -L golden \
        >"$log" 2>&1 || fail "asan golden tests failed"
      echo "asan: $summary; golden: $(grep -E 'tests passed' "$log") in $((SECONDS - start)) s"
      echo "$skips"
      scripts/check-skips.sh "$log" || fail "asan golden: unexpected skips"
      ;;
    tsan)
      build tsan
      # tests/tsan.supp: Embree's and TBB's own threads, which TSan cannot see into.
      TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1 suppressions=$PWD/tests/tsan.supp" \
        build/tsan/tests/test_pipeline \
        --gtest_brief=1 >"$log" 2>&1 || fail "tsan tests failed"
      echo "tsan: test_pipeline $(grep -E 'PASSED' "$log") in $((SECONDS - start)) s"
      ;;
    *) echo "unknown job $job (asan or tsan)" >&2; exit 2 ;;
  esac
done
