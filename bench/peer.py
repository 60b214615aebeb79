"""The benchmark peer's shared code (issues 3 and 5, SPEC §9), used by bench/compare, bench/run_all
and bench/scaling.py: runs `facet bench` and the llvmpipe reference (`facet_reference bench`) with
the same frames, warm-up and thread count (LP_NUM_THREADS = facet's --threads) and reads their
JSON; describes the machine. Not a command of its own.
"""
import json
import os
import platform
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


class BenchError(RuntimeError):
    pass


def run_json(command, env=None):
    """Runs a bench command in the repository root; its last stdout line as JSON."""
    result = subprocess.run(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            env=env, cwd=ROOT)
    if result.returncode != 0:
        raise BenchError(f"{' '.join(command)} exited {result.returncode}:\n{result.stderr}")
    return json.loads(result.stdout.strip().splitlines()[-1])


def check_threads(threads):
    if threads < 1:
        # LP_NUM_THREADS=0 makes llvmpipe synchronous (one core); facet's 0 means all cores.
        sys.exit("error: --threads must be at least 1 (the same count on both sides)")


def binaries(build):
    return (os.path.join(build, "facet"),
            os.path.join(build, "tools", "reference", "facet_reference"))


def timing_args(frames, warmup):
    return ["--frames", str(frames), "--warmup", str(warmup)]


def facet_bench(build, scene, frames, warmup, threads, extra=()):
    facet, _ = binaries(build)
    return run_json([facet, "bench", scene, "--threads", str(threads)] +
                    timing_args(frames, warmup) + list(extra))


def reference_bench(build, scene, frames, warmup, threads, extra=()):
    _, reference = binaries(build)
    env = dict(os.environ, LP_NUM_THREADS=str(threads))
    return run_json([reference, "bench", scene] + timing_args(frames, warmup) + list(extra),
                    env=env)


def features(reference):
    """What the reference drew (from its JSON), e.g. "msaa 4, trilinear, shadow maps 7x2048²"."""
    parts = []
    if reference["msaa"] > 1:
        parts.append(f"msaa {reference['msaa']}")
    if reference["ssaa"] > 1:
        parts.append(f"ssaa {reference['ssaa']}")
    parts.append(reference["filter"])
    if reference["shadow_map_faces"]:
        parts.append(f"shadow maps {reference['shadow_map_faces']}x{reference['shadow_map_size']}²")
    return ", ".join(parts)


# A row whose facet frame takes under SHORT_MS is timed again, on both sides, over at least
# SHORT_FRAMES frames after SHORT_WARMUP: a median of a few frames of a few milliseconds is mostly
# the machine's noise (seed.json: 2.8 to 3.4 ms over 3 to 10 frames, in runs minutes apart).
SHORT_MS, SHORT_FRAMES, SHORT_WARMUP = 10.0, 50, 5


def compare(build, scene, frames, warmup, threads, extra=()):
    """One row: facet and llvmpipe on the same scene and options, back to back.

    Returns (row, reference JSON); row has scene, size, triangles, features, facet_ms, llvmpipe_ms,
    ratio (facet/llvmpipe, below 1: facet is faster), facet's stage medians and the frames and
    warm-up both sides had."""
    f = facet_bench(build, scene, frames, warmup, threads, extra)
    if f["median_ms"] < SHORT_MS and frames < SHORT_FRAMES:
        frames, warmup = SHORT_FRAMES, max(warmup, SHORT_WARMUP)
        f = facet_bench(build, scene, frames, warmup, threads, extra)
    r = reference_bench(build, scene, frames, warmup, threads, extra)
    if (f["width"], f["height"]) != (r["width"], r["height"]):
        raise BenchError(f"{scene}: facet drew {f['width']}x{f['height']}, the reference "
                         f"{r['width']}x{r['height']}")
    row = {"scene": os.path.basename(scene), "size": f"{f['width']}x{f['height']}",
           "triangles": f["triangles"], "features": features(r), "facet_ms": f["median_ms"],
           "llvmpipe_ms": r["median_ms"], "ratio": f["median_ms"] / r["median_ms"],
           "facet_min_ms": f["min_ms"], "llvmpipe_min_ms": r["min_ms"],
           "facet_stages_ms": f.get("stages_median_ms", {}), "frames": frames,
           "warmup": warmup}
    return row, r


def cpu_model():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def load_average():
    try:
        return os.getloadavg()
    except OSError:
        return None


def machine():
    """nproc, the CPU model and the load average now."""
    load = load_average()
    return {"nproc": os.cpu_count(), "cpu": cpu_model(),
            "load": [round(x, 2) for x in load] if load else None}


def describe_machine(m):
    load = f"; load average {m['load'][0]:.2f} {m['load'][1]:.2f} {m['load'][2]:.2f}" \
        if m.get("load") else ""
    return f"{m['nproc']} cores, {m['cpu']}{load}"
