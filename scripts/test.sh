#!/usr/bin/env bash
# README command 2: build everything and run the whole test suite (CTest, then the Python
# module's pytest); non-zero on failure.
# FACET_REQUIRE_ASSETS=1 makes tests that need ../shared/assets fail instead of skipping. The
# skipped tests are always listed; FACET_REQUIRE_NO_SKIPS=1 (CI) fails on any skip that
# tests/allowed_skips.txt does not list with its reason.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh
log=$(mktemp)
trap 'rm -f "$log"' EXIT
if ctest --preset release -j"$(nproc)" --timeout 600 >"$log" 2>&1; then
  grep -E "tests passed|Total Test time" "$log"
else
  grep -vE "^ +[0-9]+/[0-9]+ Test +#[0-9]+: .* Passed" "$log"
  exit 1
fi
scripts/check-skips.sh "$log"
# The Python module (issue 18): pip install . into fresh venvs, pytest with numpy 2.x and 1.24.
scripts/test-python.sh
