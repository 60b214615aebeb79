#!/usr/bin/env bash
# Issue 5, acceptance 5: facet against the seed renderer's method on seed.json, in one run
# (bench/seed_method.cpp, built as facet_seed_bench beside the microbenchmarks).
#   bench/seed_method.sh [SCENE] [--threads N]        (BUILD: the build folder, build/release)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${BUILD:-build/release}
exec "$build/bench/facet_seed_bench" "$@"
