#!/usr/bin/env bash
# Re-measures every golden test (tests/golden/golden_scenes.json) against the llvmpipe reference
# at the size CI renders it, which is the size its thresholds apply to, and prints each test's
# measured PSNR and bad-pixel share with the thresholds they give (run_golden.py --derive: 6 dB
# under the PSNR, twice the share). After a deliberate change that moves the images, copy those
# into golden_scenes.json with the date and machine, then run tests/golden/mutations.py.
# reference.png, facet.png and diff.png per test stay in OUT (default out/golden).
#   tools/reference/refresh.sh [OUT] [BUILD_DIR] [--full-size]   (BUILD_DIR default build/release)
# --full-size renders each scene at its own size instead (the images to look at; the figures
# then do not apply to the thresholds).
set -euo pipefail
cd "$(dirname "$0")/../.."
out=${1:-out/golden}
build=${2:-build/release}
shift $(($# < 2 ? $# : 2))
exec python3 tests/golden/run_golden.py --all --derive --out "$out" "$@" \
  --facet "$build/facet" --reference "$build/tools/reference/facet_reference"
