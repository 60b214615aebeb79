#!/usr/bin/env bash
# Builds the libFuzzer targets (clang, ASan + UBSan; FACET_FUZZ=ON) and runs each one for
# SECONDS (default 20) from its seed corpus, one target at a time. New inputs go to the build
# folder, never into the checked-in corpus; a crash, leak, UB report or timeout stops with exit 1
# and leaves the input under $FACET_FUZZ_BUILD/artifacts/. Quiet on success: one line per target.
#   fuzz/run.sh [SECONDS] [TARGET...]      e.g. fuzz/run.sh 600 obj mtl
# FACET_FUZZ_RUNS=N stops each target after N executions if that comes first (a campaign:
# FACET_FUZZ_RUNS=10000000 fuzz/run.sh 3600 obj).
# FACET_FUZZ_BUILD picks the build folder (default build/fuzz).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-20}
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(obj ply stl mtl tga png stb scene sandbox pipeline)
build=${FACET_FUZZ_BUILD:-build/fuzz}

scripts/install-deps.sh clang libclang-rt-14-dev
log=$(mktemp)
trap 'rm -f "$log"' EXIT
if ! { [ -f "$build/build.ninja" ] ||
       CC=clang CXX=clang++ cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
         -DFACET_FUZZ=ON -DBUILD_TESTING=OFF -DFACET_REFERENCE=OFF; } >"$log" 2>&1 ||
   ! cmake --build "$build" --target fuzzers >>"$log" 2>&1; then
  cat "$log"
  echo "fuzz build failed" >&2
  exit 1
fi

declare -A dictionary=([obj]=fuzz/obj.dict [mtl]=fuzz/obj.dict [ply]=fuzz/ply.dict
                       [stl]=fuzz/stl.dict [scene]=fuzz/scene.dict
                       [sandbox]=fuzz/sandbox.dict)
for target in "${targets[@]}"; do
  found="$build/corpus/$target"
  artifacts="$build/artifacts/$target/"
  mkdir -p "$found" "$artifacts"
  flags=(-max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1
         -artifact_prefix="$artifacts")
  [ -n "${dictionary[$target]:-}" ] && flags+=(-dict="${dictionary[$target]}")
  [ -n "${FACET_FUZZ_RUNS:-}" ] && flags+=(-runs="$FACET_FUZZ_RUNS")
  start=$(date +%s)
  if "$build/fuzz/fuzz_$target" "${flags[@]}" "$found" "fuzz/corpus/$target" >"$log" 2>&1; then
    runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log")
    # A target that exits 0 having run nothing (a missing corpus, a flag it refused) has
    # fuzzed nothing: that is a failure too.
    if ! [ "${runs:-0}" -gt 0 ] 2>/dev/null; then
      tail -n 60 "$log"
      echo "fuzz_$target: ran no inputs (stat::number_of_executed_units: '${runs}')" >&2
      exit 1
    fi
    elapsed=$(( $(date +%s) - start ))
    echo "fuzz_$target: $runs runs in ${elapsed} s ($(( runs / (elapsed > 0 ? elapsed : 1) )) per s), no crash"
  else
    tail -n 60 "$log"
    echo "fuzz_$target: FAILED; the input is in $artifacts (keep it in fuzz/regressions/$target/)" >&2
    exit 1
  fi
done
