#!/usr/bin/env python3
"""The scaling sweep of issue 5 (SPEC §9): how `facet bench` time grows with threads, triangles and
pixels, printed and drawn as three plots in one PNG.

  bench/scaling.py [--frames N] [--warmup W] [--build DIR] [--png docs/scaling.png]
                   [--out scaling.json] [--quick]

  threads    showcase.json at 1920x1080 (its own settings: MSAA 4x, trilinear, shadow maps rebuilt
             every frame) with --threads 1..nproc
  triangles  the fields bench/scenes/field_{10k,100k,1m,4m}.json at 1920x1080 (their own settings,
             the same as showcase's), all cores; the same ground and camera, so the pixels stay put
  pixels     the demo (MSAA 4x, trilinear, shadow maps) from 640x360 (0.23 MP) to 3840x2160 (8.3 MP),
             all cores

SPEC §9: time grows no faster than linearly in triangles and in pixels, and 2 threads give ≥ 1.8×
one thread. The sweep prints, for each step, the growth exponent log(t2/t1) / log(n2/n1) (1 is
linear, below 1 is better than linear) and the thread speed-ups t(1)/t(K). --quick: 3 frames and no
field_4m. Without matplotlib (pip install matplotlib) the plot is written as an SVG by hand instead.
"""
import argparse
import json
import math
import os
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import peer  # noqa: E402

SHOWCASE = "../shared/scenes/showcase.json"
FIELDS = [("field_10k", "bench/scenes/field_10k.json"), ("field_100k", "bench/scenes/field_100k.json"),
          ("field_1m", "bench/scenes/field_1m.json"), ("field_4m", "bench/scenes/field_4m.json")]
SIZES = ["640x360", "960x540", "1280x720", "1920x1080", "2560x1440", "3840x2160"]


def exponent(a, b, x="n", y="ms"):
    return math.log(b[y] / a[y]) / math.log(b[x] / a[x])


def log(message):
    print(message, file=sys.stderr, flush=True)


def sweep(args):
    bench = lambda scene, threads, extra=(): peer.facet_bench(
        args.build, scene, args.frames, args.warmup, threads, extra)
    nproc = os.cpu_count()
    result = {"threads": [], "triangles": [], "pixels": []}
    threads_scene = SHOWCASE if os.path.exists(os.path.join(peer.ROOT, SHOWCASE)) else "demo"
    result["threads_scene"] = os.path.basename(threads_scene)
    for k in range(1, nproc + 1):
        r = bench(threads_scene, k, ["--size", "1920x1080"])
        result["threads"].append({"threads": k, "ms": r["median_ms"], "min_ms": r["min_ms"]})
        log(f"threads {k}: {r['median_ms']:.1f} ms")
    if not all(os.path.exists(os.path.join(peer.ROOT, p)) for _, p in FIELDS):
        subprocess.run([sys.executable, os.path.join(peer.ROOT, "bench", "make_fields.py")],
                       check=True)
    for name, path in FIELDS:
        if args.quick and name == "field_4m":
            continue
        r = bench(path, nproc, ["--size", "1920x1080"])
        result["triangles"].append({"scene": name, "n": r["triangles"], "ms": r["median_ms"],
                                    "min_ms": r["min_ms"], "stages": r["stages_median_ms"]})
        log(f"{name} ({r['triangles']:,} triangles): {r['median_ms']:.1f} ms")
    for size in SIZES:
        r = bench("demo", nproc, ["--size", size])
        mp = r["width"] * r["height"] / 1e6
        result["pixels"].append({"size": size, "n": mp, "ms": r["median_ms"], "min_ms": r["min_ms"],
                                 "stages": r["stages_median_ms"]})
        log(f"demo {size} ({mp:.2f} MP): {r['median_ms']:.1f} ms")
    return result


def report(result):
    lines = []
    t = result["threads"]
    base = t[0]["ms"]
    lines.append(f"threads ({result['threads_scene']} at 1920x1080):")
    for row in t:
        row["speedup"] = base / row["ms"]
        lines.append(f"  {row['threads']:>2} threads  {row['ms']:>9.1f} ms  speed-up "
                     f"{row['speedup']:.2f}x  (efficiency {row['speedup'] / row['threads']:.0%})")
    if len(t) >= 2:
        lines.append(f"  2 threads / 1 thread: {t[1]['speedup']:.2f}x "
                     f"(SPEC §9: >= 1.8x: {'yes' if t[1]['speedup'] >= 1.8 else 'NO'})")
    for key, label, unit in (("triangles", "triangles (fields at 1920x1080)", "triangles"),
                             ("pixels", "pixels (demo)", "MP")):
        rows = result[key]
        lines.append(f"{label}:")
        for i, row in enumerate(rows):
            n = f"{row['n']:>10,}" if key == "triangles" else f"{row['n']:>6.2f} MP"
            step = ""
            if i:
                e = exponent(rows[i - 1], row)
                step = (f"  x{row['n'] / rows[i - 1]['n']:.1f} {unit} -> x"
                        f"{row['ms'] / rows[i - 1]['ms']:.2f} time, exponent {e:.2f}")
            lines.append(f"  {n}  {row['ms']:>9.1f} ms{step}")
        if len(rows) >= 2:
            e = exponent(rows[0], rows[-1])
            worst = max(exponent(rows[i - 1], rows[i]) for i in range(1, len(rows)))
            result[key + "_exponent"] = e
            result[key + "_worst_step_exponent"] = worst
            lines.append(f"  overall: x{rows[-1]['n'] / rows[0]['n']:.0f} {unit} -> "
                         f"x{rows[-1]['ms'] / rows[0]['ms']:.1f} time, exponent {e:.2f}; worst step "
                         f"{worst:.2f} (SPEC §9: at most linear, <= 1: "
                         f"{'yes' if worst <= 1.0 else 'NO'})")
    return "\n".join(lines)


def plot_matplotlib(result, path, title):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import matplotlib.ticker
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.6))
    t = result["threads"]
    ax = axes[0]
    ks = [r["threads"] for r in t]
    ax.plot(ks, [r["speedup"] for r in t], "o-", label="facet")
    ax.plot(ks, ks, "--", color="grey", label="ideal")
    ax.set_xticks(ks)
    ax.set_xlabel("threads")
    ax.set_ylabel("speed-up over 1 thread")
    two = f"; 2 threads: {t[1]['speedup']:.2f}x" if len(t) >= 2 else ""
    ax.set_title(f"threads: {result['threads_scene']}, 1920x1080{two}")
    for r in t:
        ax.annotate(f"{r['ms']:.0f} ms", (r["threads"], r["speedup"]), textcoords="offset points",
                    xytext=(5, -12), fontsize=8)
    ax.legend()
    for ax, key, xlabel, name in ((axes[1], "triangles", "triangles", "fields, 1920x1080"),
                                  (axes[2], "pixels", "megapixels", "demo")):
        rows = result[key]
        xs, ys = [r["n"] for r in rows], [r["ms"] for r in rows]
        ax.loglog(xs, ys, "o-", label="facet median")
        ax.loglog(xs, [ys[0] * x / xs[0] for x in xs], "--", color="grey",
                  label="linear from the first point")
        ax.set_xticks(xs, [f"{x:,}" if key == "triangles" else f"{x:.2g}" for x in xs],
                      rotation=30 if key == "triangles" else 0)
        ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
        ax.yaxis.set_major_formatter(matplotlib.ticker.ScalarFormatter())
        ax.yaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
        ax.set_xlabel(xlabel + " (log)")
        ax.set_ylabel("frame ms (log)")
        growth = f"; exponent {result[key + '_exponent']:.2f}" if key + "_exponent" in result else ""
        ax.set_title(f"{key}: {name}{growth}")
        for x, y in zip(xs, ys):
            ax.annotate(f"{y:.0f}", (x, y), textcoords="offset points", xytext=(4, 6), fontsize=8)
        ax.legend()
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(path + ".tmp.png", dpi=110)
    os.replace(path + ".tmp.png", path)
    plt.close(fig)


def plot_svg(result, path, title):
    """The same three plots, drawn by hand, for machines without matplotlib."""
    W, H, pw, ph, m = 1200, 420, 360, 300, 50
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H}" '
           f'font-family="sans-serif" font-size="11"><rect width="{W}" height="{H}" fill="white"/>',
           f'<text x="{W / 2}" y="18" text-anchor="middle">{title}</text>']

    def panel(i, name, xs, ys, ref, logscale, xlabel, ylabel):
        ox, oy = m + i * (pw + 2 * m), 40
        f = (lambda v: math.log10(v)) if logscale else (lambda v: v)
        allx, ally = [f(x) for x in xs], [f(y) for y in ys + ref]
        x0, x1 = min(allx), max(allx)
        y0, y1 = min(ally), max(ally)
        x1, y1 = (x1 if x1 > x0 else x0 + 1), (y1 if y1 > y0 else y0 + 1)
        px = lambda v: ox + (f(v) - x0) / (x1 - x0) * pw
        py = lambda v: oy + ph - (f(v) - y0) / (y1 - y0) * ph
        out.append(f'<rect x="{ox}" y="{oy}" width="{pw}" height="{ph}" fill="none" stroke="black"/>')
        out.append(f'<text x="{ox + pw / 2}" y="{oy - 6}" text-anchor="middle">{name}</text>')
        out.append(f'<text x="{ox + pw / 2}" y="{oy + ph + 30}" text-anchor="middle">{xlabel}</text>')
        out.append(f'<text x="{ox - 36}" y="{oy + ph / 2}" transform="rotate(-90 {ox - 36} '
                   f'{oy + ph / 2})" text-anchor="middle">{ylabel}</text>')
        for series, style in ((ref, 'stroke="grey" stroke-dasharray="5,4"'), (ys, 'stroke="blue"')):
            pts = " ".join(f"{px(x):.1f},{py(y):.1f}" for x, y in zip(xs, series))
            out.append(f'<polyline points="{pts}" fill="none" {style} stroke-width="2"/>')
        for x, y in zip(xs, ys):
            out.append(f'<circle cx="{px(x):.1f}" cy="{py(y):.1f}" r="3" fill="blue"/>')
            out.append(f'<text x="{px(x) + 4:.1f}" y="{py(y) - 6:.1f}">{y:.3g}</text>')
            out.append(f'<text x="{px(x):.1f}" y="{oy + ph + 14}" text-anchor="middle">{x:.3g}</text>')

    t = result["threads"]
    ks = [r["threads"] for r in t]
    panel(0, f"threads: {result['threads_scene']} 1920x1080 (grey: ideal)", ks,
          [r["speedup"] for r in t], ks, False, "threads", "speed-up")
    for i, key in ((1, "triangles"), (2, "pixels")):
        rows = result[key]
        xs, ys = [r["n"] for r in rows], [r["ms"] for r in rows]
        panel(i, f"{key} (log-log; grey: linear)", xs, ys, [ys[0] * x / xs[0] for x in xs], True,
              "triangles" if key == "triangles" else "megapixels", "frame ms")
    out.append("</svg>")
    with open(path + ".tmp", "w") as f:
        f.write("\n".join(out) + "\n")
    os.replace(path + ".tmp", path)


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--frames", type=int, help="timed frames per point (default 5, quick 3)")
    parser.add_argument("--warmup", type=int, default=1)
    parser.add_argument("--build", default="build/release", help="build folder")
    parser.add_argument("--png", default="docs/scaling.png", help="the plot (default docs/scaling.png)")
    parser.add_argument("--out", help="also write the numbers as JSON here")
    parser.add_argument("--quick", action="store_true", help="3 frames, no field_4m")
    parser.add_argument("--from-json", metavar="FILE",
                        help="plot and print a sweep saved with --out instead of running one")
    args = parser.parse_args()
    args.frames = args.frames or (3 if args.quick else 5)

    if args.from_json:
        with open(args.from_json) as f:
            result = json.load(f)
    else:
        before = peer.machine()
        start = time.monotonic()
        log(f"bench/scaling.py: {args.frames} frames after {args.warmup} warm-up per point; "
            f"{peer.describe_machine(before)}")
        try:
            result = sweep(args)
        except peer.BenchError as e:
            sys.exit(f"error: {e}")
        after = peer.machine()
        result.update(frames=args.frames, warmup=args.warmup, machine=before,
                      load_before=before["load"], load_after=after["load"],
                      minutes=round((time.monotonic() - start) / 60, 2))
    text = report(result)
    m = result["machine"]
    header = (f"facet bench scaling: {m['nproc']} cores, {m['cpu']}; median of {result['frames']} "
              f"frames after {result['warmup']} warm-up; load average before "
              f"{result['load_before'][0]:.2f}, after {result['load_after'][0]:.2f}")
    print(header)
    print(text)
    png = os.path.join(peer.ROOT, args.png) if not os.path.isabs(args.png) else args.png
    os.makedirs(os.path.dirname(png), exist_ok=True)
    try:
        plot_matplotlib(result, png, header)
        print(f"plot: {args.png}")
    except ImportError:
        svg = os.path.splitext(png)[0] + ".svg"
        plot_svg(result, svg, header)
        print(f"plot: {os.path.relpath(svg, peer.ROOT)} (no matplotlib: pip install matplotlib "
              "for the PNG)")
    if args.out:
        with open(args.out + ".tmp", "w") as f:
            json.dump(result, f, indent=1)
        os.replace(args.out + ".tmp", args.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
