#!/usr/bin/env bash
# Cross-builds build/windows/facet.exe with MinGW-w64 (preset "windows", cmake/mingw-w64.cmake):
# the GDI viewer, header-only libraries, no Embree. Quiet on success; on failure prints the log.
set -euo pipefail
cd "$(dirname "$0")/.."
log=$(mktemp)
trap 'rm -f "$log"' EXIT
if ! { [ -f build/windows/build.ninja ] || cmake --preset windows; } >"$log" 2>&1 ||
   ! cmake --build --preset windows >>"$log" 2>&1; then
  cat "$log"
  echo "windows build failed" >&2
  exit 1
fi
grep -E "warning:" "$log" || true
