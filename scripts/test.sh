#!/usr/bin/env bash
# README command 2: build everything and run the whole test suite (CTest); non-zero on failure.
# FACET_REQUIRE_ASSETS=1 makes tests that need ../shared/assets fail instead of skipping.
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
