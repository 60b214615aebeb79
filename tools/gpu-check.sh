#!/usr/bin/env bash
# Issue 8's checks on a machine with an NVIDIA GPU, from the folder tools/pack-gpu.sh made here
# (run it as gpu-pack/tools/gpu-check.sh). In under 8 minutes:
#   1. facet --version must report a usable GPU;
#   2. every golden scene through --backend cuda against --backend cpu, PSNR >= 50 dB
#      (tests/golden/run_golden.py --cuda, the test CTest runs as cuda.<scene>);
#   3. showcase.json at 3840x2160 (MSAA 4x, shadow maps rebuilt every frame): median frame ms of
#      facet-cuda, facet-cpu on all cores, and the GPU's own OpenGL driver (facet_reference with
#      FACET_REFERENCE_GPU=1), and the cuda/cpu speed-up (goal: >= 20x).
# Prints one summary table; exit 0 only when 1 and 2 pass. $OUT (if set) receives the logs.
set -uo pipefail
pack=$(cd "$(dirname "$0")/.." && pwd)
out=${OUT:-$pack/out}
mkdir -p "$out"
[ -d "$pack/lib" ] || tar -C "$pack" -xJf "$pack/payload.tar.xz"
export LD_LIBRARY_PATH="$pack/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
facet=$pack/bin/facet
status=0

"$facet" --version | tee "$out/version.txt"
if ! grep -q "CUDA backend: compiled in; GPU" "$out/version.txt"; then
  echo "gpu-check: no usable GPU" >&2
  exit 1
fi
nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv,noheader >"$out/gpu.txt" 2>&1

# 2. Golden scenes, CUDA against CPU.
golden_table=$out/golden.txt
: >"$golden_table"
for name in $(python3 -c "import json,sys; print(' '.join(t['name'] for t in json.load(open(sys.argv[1]))['tests']))" \
                "$pack/src/tests/golden/golden_scenes.json"); do
  if timeout 120 python3 "$pack/src/tests/golden/run_golden.py" --cuda --facet "$facet" \
       --reference "$pack/bin/facet_reference" --shared "$pack/shared" --out "$out/golden" \
       --name "$name" >"$out/golden.$name.log" 2>&1; then
    verdict=pass
  else
    verdict=FAIL
    status=1
  fi
  psnr=$(python3 -c "import json,sys; print(json.loads([l for l in open(sys.argv[1]) if l.startswith('{')][-1])['psnr_db'])" \
           "$out/golden.$name.log" 2>/dev/null || echo "?")
  printf '%-32s %10s dB  %s\n' "$name" "$psnr" "$verdict" >>"$golden_table"
done

# 3. The headline at 4K.
scene=$pack/shared/scenes/showcase.json
median() { python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['median_ms'])" "$1" 2>/dev/null || echo "?"; }
timeout 180 "$facet" bench "$scene" --size 3840x2160 --backend cuda --frames 20 --warmup 3 \
  >"$out/bench_cuda.json" 2>"$out/bench_cuda.err"
timeout 240 "$facet" bench "$scene" --size 3840x2160 --backend cpu --threads 0 --frames 5 \
  --warmup 1 >"$out/bench_cpu.json" 2>"$out/bench_cpu.err"
gl_ms="unavailable"
if [ -d "$pack/debs" ]; then
  mkdir -p "$out/gl"
  for deb in "$pack"/debs/*.deb; do dpkg -x "$deb" "$out/gl"; done
  if LD_LIBRARY_PATH="$out/gl/usr/lib/x86_64-linux-gnu:$LD_LIBRARY_PATH" FACET_REFERENCE_GPU=1 \
       timeout 120 "$pack/bin/facet_reference" bench "$scene" --size 3840x2160 --frames 20 \
       --warmup 3 >"$out/bench_gl.json" 2>"$out/bench_gl.err"; then
    gl_ms=$(median "$out/bench_gl.json")
  fi
fi
cuda_ms=$(median "$out/bench_cuda.json")
cpu_ms=$(median "$out/bench_cpu.json")
speedup=$(python3 -c "print(f'{float(\"$cpu_ms\")/float(\"$cuda_ms\"):.1f}x')" 2>/dev/null || echo "?")

{
  echo "== facet gpu-check: $(cat "$out/gpu.txt" 2>/dev/null)"
  echo "-- golden scenes, --backend cuda vs --backend cpu (PSNR >= 50 dB)"
  cat "$golden_table"
  echo "-- showcase.json 3840x2160, MSAA 4x, shadow maps rebuilt every frame (median ms)"
  printf '%-24s %s\n' "facet --backend cuda" "$cuda_ms" "facet --backend cpu" "$cpu_ms (all cores)" \
    "GPU OpenGL driver" "$gl_ms" "cuda speed-up over cpu" "$speedup (goal >= 20x)"
} | tee "$out/summary.txt"
exit $status
