#!/usr/bin/env bash
# Issue 18 benchmark (not a test): a 100-view dataset at 512x512 of the 100k-triangle dragon with
# colour, depth and object masks, made three ways:
#   facet     the Python module (build/venv-numpy2), one Renderer, one view at a time
#   pyrender  pyrender 0.1.45 OffscreenRenderer on EGL / Mesa llvmpipe (venv build/bench-pyrender)
#   loop      the shell loop: one `facet render` process per view, PNG + depth .npy + id PNG files
# plus "facet msaa4" for reference (pyrender's colour pass is always 4x MSAA; facet's default is 1).
# Each run is a fresh process under /usr/bin/time (wall s, max RSS); the sides are interleaved
# round by round so that drift on a shared machine hits all of them; medians are reported.
# Usage: bench/python_dataset.sh [ROUNDS=3]; needs build/release/facet and build/venv-numpy2.
set -euo pipefail
cd "$(dirname "$0")/.."
model=${DRAGON:-../shared/assets/stanford_dragon_100k/dragon.obj}
facet=build/release/facet

if [ "${1:-}" = --loop ]; then  # the shell-loop side, run by the timing below
  i=0
  while read -r az el dist; do
    n=$(printf %03d $i)
    "$facet" render "$model" -o "$3/view_$n.png" --size 512x512 --fov 60 --threads 0 \
      --azimuth "$az" --elevation "$el" --distance "$dist" \
      --aov depth="$3/view_${n}_depth.npy" --aov object_id="$3/view_${n}_id.png" 2>/dev/null
    i=$((i + 1))
  done < "$2"
  exit 0
fi

rounds=${1:-3}
venv=build/bench-pyrender
if [ ! -x $venv/bin/python ]; then
  /usr/bin/python3 -m venv $venv
  # pyrender 0.1.45 pins PyOpenGL==3.1.0, which works on EGL with this Mesa (only OSMesa needs
  # 3.1.7); numpy 2 works with it too. Pinned to the versions this was measured with.
  # pillow: reads the shell loop's id PNGs for the agreement check.
  $venv/bin/pip install -q pyrender==0.1.45 PyOpenGL==3.1.0 trimesh==5.2.5 numpy==2.4.6 pillow==13.0.0
fi
export PYOPENGL_PLATFORM=egl
export LP_NUM_THREADS=$(nproc)  # llvmpipe's threads; 0 would mean synchronous, one core
work=build/bench-python-dataset
rm -rf $work && mkdir -p $work/loop
$venv/bin/python bench/python_dataset.py orbit "$model" > $work/orbit.txt

busy() {  # CPU jiffies spent by the whole machine so far (all but idle and iowait)
  read -r _ u n s _ _ i si st _ < /proc/stat; echo $((u + n + s + i + si + st))
}
run() {  # run SIDE ROUND COMMAND...: appends "wall_s max_rss_kib user_s sys_s machine_busy_jiffies clk_tck"
  local side=$1 round=$2 before; shift 2
  before=$(busy)
  /usr/bin/time -f "%e %M %U %S" -o $work/time.txt "$@" > $work/$side.$round.log 2>&1
  echo "$(cat $work/time.txt) $(( $(busy) - before )) $(getconf CLK_TCK)" >> $work/$side.times
}
for r in $(seq "$rounds"); do
  run facet "$r" build/venv-numpy2/bin/python bench/python_dataset.py facet "$model" $work/facet.counts
  run pyrender "$r" $venv/bin/python bench/python_dataset.py pyrender "$model" $work/pyrender.counts
  rm -f $work/loop/*
  run loop "$r" bash bench/python_dataset.sh --loop $work/orbit.txt $work/loop
  run facet_msaa4 "$r" build/venv-numpy2/bin/python bench/python_dataset.py facet "$model" \
    $work/facet_msaa4.counts 4
done

echo "Machine: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), $(nproc) cores;" \
  "facet $($facet --version | sed -n 2p); $(grep -h GL_RENDERER $work/pyrender.1.log);" \
  "LP_NUM_THREADS=$LP_NUM_THREADS; $rounds rounds, interleaved"
$venv/bin/python - "$work" <<'PY'
import statistics, sys
import numpy as np
from PIL import Image
w = sys.argv[1]
med = {}
foreign = 0.0
for side in ("facet", "pyrender", "loop", "facet_msaa4"):
    runs = [tuple(map(float, l.split())) for l in open(f"{w}/{side}.times")]
    med[side] = (statistics.median(r[0] for r in runs), statistics.median(r[1] for r in runs) / 1024)
    # CPU time other processes took during a run: timings are only worth quoting when it is ~0.
    foreign = max([foreign] + [r[4] / r[5] - r[2] - r[3] for r in runs])
p_t, p_m = med["pyrender"]
print("\n| side | wall s (median) | peak MiB (median) | pyrender / side time | side / pyrender memory |")
print("|---|---:|---:|---:|---:|")
names = {"facet": "facet (Python)", "pyrender": "pyrender 0.1.45 (EGL llvmpipe)",
         "loop": "shell loop (`facet render` ×100)", "facet_msaa4": "facet (Python), msaa=4"}
for side, (t, m) in med.items():
    print(f"| {names[side]} | {t:.2f} | {m:.0f} | {p_t / t:.2f}× | {m / p_m:.2f}× |")

print(f"\nCPU used by other processes during one run: at most {foreign:.1f} s"
      + (" -- the machine was busy, rerun on a quiet one" if foreign > 1 else " (quiet)"))

# Do the sides draw the same picture? Per-view mask pixel counts and mean depth over the mask.
def counts(side):
    return np.loadtxt(f"{w}/{side}.counts").reshape(-1, 2)
loop = []
for i in range(100):
    ids = np.array(Image.open(f"{w}/loop/view_{i:03d}_id.png"))  # id + 1, 0 = background
    depth = np.load(f"{w}/loop/view_{i:03d}_depth.npy")
    loop.append((np.count_nonzero(ids), depth[ids > 0].mean()))
ref = counts("pyrender")
print()
for side, c in (("facet", counts("facet")), ("loop", np.array(loop)), ("facet_msaa4", counts("facet_msaa4"))):
    rel = np.abs(c - ref) / ref
    print(f"{names[side]} vs pyrender, mean relative difference: mask pixels {rel[:, 0].mean():.4%}, "
          f"mean depth {rel[:, 1].mean():.4%} (worst view {rel[:, 0].max():.4%} / {rel[:, 1].max():.4%})")
PY
