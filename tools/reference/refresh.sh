#!/usr/bin/env bash
# Renders every golden test (tests/golden/golden_scenes.json) at its scene's full size with the
# llvmpipe reference and with facet, compares them with the stated tolerances, and leaves
# reference.png, facet.png and diff.png per test in OUT (default out/golden-full). CI renders the
# same scenes at reduced size (ctest -L golden); this is the full-size run.
#   tools/reference/refresh.sh [OUT] [BUILD_DIR]     (BUILD_DIR default build/release)
set -euo pipefail
cd "$(dirname "$0")/../.."
out=${1:-out/golden-full}
build=${2:-build/release}
exec python3 tests/golden/run_golden.py --all --full-size --out "$out" \
  --facet "$build/facet" --reference "$build/tools/reference/facet_reference"
