#!/usr/bin/env bash
# Issue 5, acceptance 5: facet against the seed renderer's method on seed.json, in one run. The
# seed method (`facet bench --seed-method`) tests every pixel against every triangle of the frame
# at its centre — no bounding boxes, no tile bins — and is otherwise facet's own pipeline, so the
# raster stage is where the two differ; the frame is timed whole as well.
#   bench/seed_method.sh [SCENE] [--threads N]        (FACET: the facet binary to time)
set -euo pipefail
cd "$(dirname "$0")/.."
facet=${FACET:-build/release/facet}
scene=${1:-../shared/scenes/seed.json}
shift || true
seed=$("$facet" bench "$scene" --seed-method --frames 3 --warmup 1 "$@")
ours=$("$facet" bench "$scene" --frames 30 --warmup 3 "$@")
python3 - "$seed" "$ours" <<'PY'
import json, sys
s, o = json.loads(sys.argv[1]), json.loads(sys.argv[2])
sr, orr = s["stages_median_ms"]["raster"], o["stages_median_ms"]["raster"]
print(f"threads {o['threads']}, {o['width']}x{o['height']}, {o['triangles']} triangles")
print(f"seed method: frame {s['median_ms']:.1f} ms, raster {sr:.1f} ms")
print(f"facet:       frame {o['median_ms']:.2f} ms, raster {orr:.2f} ms")
print(f"speed-up:    frame {s['median_ms'] / o['median_ms']:.0f}x, raster {sr / orr:.0f}x")
print(f"the seed renderer's own 1.5-2 s per frame / facet's frame: "
      f"{1500 / o['median_ms']:.0f}-{2000 / o['median_ms']:.0f}x")
PY
