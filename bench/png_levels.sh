#!/usr/bin/env bash
# Whole-process time and file size of `facet render` at each --png-level (issue 20): the median
# wall time of 7 runs per level, on the bunny at 800×600, seed.json and showcase.json.
#   bench/png_levels.sh [FACET] [SHARED]
set -euo pipefail
cd "$(dirname "$0")/.."
facet=${1:-build/release/facet}
shared=${2:-../shared}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
echo "CPU: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'); $("$facet" --version | grep SIMD)"
echo "| input | level | process ms (median of 7) | PNG KB |"
echo "|---|---:|---:|---:|"
for input in "$shared/assets/stanford_bunny/stanford-bunny.obj --size 800x600" \
             "$shared/scenes/seed.json" "$shared/scenes/showcase.json"; do
  for level in 0 1 3 6 9; do
    times=()
    for run in 1 2 3 4 5 6 7; do
      start=$(date +%s%N)
      # shellcheck disable=SC2086
      "$facet" render $input -o "$out/x.png" --png-level "$level" 2>/dev/null
      times+=($(( ($(date +%s%N) - start) / 1000000 )))
    done
    median=$(printf '%s\n' "${times[@]}" | sort -n | sed -n 4p)
    echo "| $(basename "${input%% *}") | $level | $median | $(( $(stat -c %s "$out/x.png") / 1024 )) |"
  done
done
