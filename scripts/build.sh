#!/usr/bin/env bash
# Installs what is missing and builds facet with the release preset (build/release).
# Quiet on success; on failure prints the build log.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
log=$(mktemp)
trap 'rm -f "$log"' EXIT
if ! { [ -f build/release/build.ninja ] || cmake --preset release; } >"$log" 2>&1 ||
   ! cmake --build --preset release >>"$log" 2>&1; then
  cat "$log"
  echo "build failed" >&2
  exit 1
fi
grep -E "warning:" "$log" || true
