#!/usr/bin/env bash
# Renders each benchmark scene with `facet bench` and prints one table row per scene:
#   scene  size  triangles  threads  median_ms  min_ms
# Usage: bench/scenes.sh [FRAMES] [extra facet bench options...]; run after scripts/build.sh.
set -euo pipefail
cd "$(dirname "$0")/.."
frames=${1:-10}
shift || true
facet=build/release/facet
shared=../shared/scenes
printf "%-14s %-10s %9s %7s %10s %10s\n" scene size triangles threads median_ms min_ms
for input in demo "$shared/seed.json" "$shared/showcase.json"; do
  [ "$input" = demo ] || [ -f "$input" ] || continue
  json=$("$facet" bench "$input" --frames "$frames" --warmup 2 "$@" 2>/dev/null)
  python3 - "$input" "$json" <<'PY'
import json, os, sys
name = os.path.basename(sys.argv[1]); r = json.loads(sys.argv[2])
print(f"{name:<14} {str(r['width'])+'x'+str(r['height']):<10} {r['triangles']:>9} {r['threads']:>7} "
      f"{r['median_ms']:>10.1f} {r['min_ms']:>10.1f}")
PY
done
