#!/usr/bin/env python3
"""Golden-image tests (issue 3; issue 4's MSAA and trilinear checks): renders a scene with facet
AND with the llvmpipe reference (tools/reference, rendered live: llvmpipe is deterministic, so
no stored copy can go stale, and facet's own output is never the expected answer), then compares
them with the tolerances that golden_scenes.json states for that scene.

  run_golden.py --facet FACET --reference REF --out DIR [--shared DIR] [--full-size]
                (--name NAME | --all) [--list golden_scenes.json]

Kinds of test (the "kind" key):
- "image": PSNR over RGB >= min_psnr and at most max_fraction_over of the pixels with a channel
  off by more than 5/255 (tools/reference/compare.py).
- "coverage": flat unlit triangles (scenes/coverage.*, see make_coverage_scene.py). Every pixel
  that differs at all is a coverage difference; there may be at most max_fraction_differ of
  them, and each must have a sample point (the pixel centre, or its MSAA sample positions)
  within edge_px pixels of a triangle edge, measured in double precision before snapping.

CI renders at each scene's "ci_size"; --full-size (or FACET_GOLDEN_FULL=1) renders at the scene's
own size. The images and the diff go to DIR/NAME/; on failure their paths are printed.
Exit codes: 0 pass, 1 fail, 77 skipped (the scene needs ../shared/assets, which is missing, and
FACET_REQUIRE_ASSETS is not 1).
"""
import argparse
import contextlib
import json
import math
import os
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.dont_write_bytecode = True  # leave no __pycache__ in the source tree
sys.path.insert(0, os.path.join(HERE, "..", "..", "tools", "reference"))
import compare  # noqa: E402  (tools/reference/compare.py)

SKIP = 77
# SPEC §4 MSAA sample positions, 1/16 pixel from the pixel centre, image space (y down).
SAMPLES = {1: [(0, 0)], 4: [(-2, -6), (6, -2), (-6, 2), (2, 6)]}


def run(command, log_path, env=None):
    with open(log_path, "w") as log:
        log.write(" ".join(command) + "\n")
        log.flush()
        started = time.monotonic()
        result = subprocess.run(command, stdout=log, stderr=subprocess.STDOUT, env=env,
                                timeout=600)
        log.write(f"exit {result.returncode} after {time.monotonic() - started:.2f} s\n")
    if result.returncode != 0:
        with open(log_path) as log:
            sys.stdout.write(log.read())
    return result.returncode


def input_path(entry, shared):
    text = entry["input"]
    if text == "demo":
        return "demo"
    text = text.replace("{shared}", shared)
    return text if os.path.isabs(text) else os.path.join(HERE, text)


def render_flags(entry, full_size=False):
    """The flags both renderers get for a test: its own args, then its CI size unless full."""
    flags = list(entry.get("args", []))
    if not full_size and "ci_size" in entry:
        flags += ["--size", entry["ci_size"]]
    return flags


def option(args, flag, default):
    return args[args.index(flag) + 1] if flag in args else default


# ---- coverage: where may two conforming rasterizers differ? -----------------------------------

def look_at(eye, target, up):
    def sub(a, b):
        return [a[i] - b[i] for i in range(3)]

    def norm(a):
        n = math.sqrt(sum(x * x for x in a))
        return [x / n for x in a]

    def cross(a, b):
        return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]

    f = norm(sub(target, eye))
    s = norm(cross(f, up))
    u = cross(s, f)
    return s, u, f


def project_scene_edges(scene_path, width, height):
    """The screen-space edges (x, y in pixels, y down) of every triangle of the scene's one
    untransformed mesh, projected in double precision as SPEC §4 describes."""
    with open(scene_path) as f:
        scene = json.load(f)
    camera = scene.get("camera", {})
    eye = camera.get("position", [0, 0, 5])
    s, u, f = look_at(eye, camera.get("look_at", [0, 0, 0]), camera.get("up", [0, 1, 0]))
    t = math.tan(math.radians(camera.get("fov_y", 60)) / 2)
    aspect = width / height
    (obj_name,) = [o["mesh"] for o in scene["objects"]]
    vertices, edges = [], []
    with open(os.path.join(os.path.dirname(scene_path), obj_name)) as obj:
        for line in obj:
            parts = line.split()
            if not parts:
                continue
            if parts[0] == "v":
                p = [float(v) - eye[i] for i, v in enumerate(parts[1:4])]
                x_eye = sum(p[i] * s[i] for i in range(3))
                y_eye = sum(p[i] * u[i] for i in range(3))
                depth = sum(p[i] * f[i] for i in range(3))  # distance along the view axis
                ndc_x = x_eye / (depth * t * aspect)
                ndc_y = y_eye / (depth * t)
                vertices.append(((ndc_x * 0.5 + 0.5) * width, (0.5 - ndc_y * 0.5) * height))
            elif parts[0] == "f":
                corners = [vertices[int(p.split("/")[0]) - 1] for p in parts[1:4]]
                edges += [(corners[k], corners[(k + 1) % 3]) for k in range(3)]
    return edges


def distance_to_segment(px, py, a, b):
    dx, dy = b[0] - a[0], b[1] - a[1]
    length2 = dx * dx + dy * dy
    k = 0.0 if length2 == 0 else max(0.0, min(1.0, ((px - a[0]) * dx + (py - a[1]) * dy) / length2))
    return math.hypot(px - (a[0] + k * dx), py - (a[1] + k * dy))


def check_coverage(entry, scene_path, width, height, samples, expected, actual):
    (_, _, rows_a), (_, _, rows_b) = expected, actual
    differing = [(x, y) for y in range(height) for x in range(width)
                 if rows_a[y][x * 4:x * 4 + 3] != rows_b[y][x * 4:x * 4 + 3]]
    edges = project_scene_edges(scene_path, width, height)
    worst = 0.0
    far = []
    for x, y in differing:
        # The nearest edge to any of the pixel's sample points.
        near = min(distance_to_segment(x + 0.5 + sx / 16, y + 0.5 + sy / 16, a, b)
                   for sx, sy in SAMPLES[samples] for a, b in edges)
        worst = max(worst, near)
        if near > entry["edge_px"]:
            far.append((x, y, near))
    fraction = len(differing) / (width * height)
    result = {"pixels_differ": len(differing), "fraction_differ": fraction,
              "farthest_edge_px": round(worst, 6), "pixels_away_from_edges": len(far)}
    ok = fraction <= entry["max_fraction_differ"] and not far
    for x, y, near in far[:10]:
        print(f"  pixel ({x}, {y}) differs {near:.5f} px from the nearest edge")
    return ok, result


# ---- kind image ---------------------------------------------------------------------------------

def within_image_tolerance(entry, result):
    """Whether compare.compare's result meets the scene's own thresholds, and those in words."""
    psnr = math.inf if result["psnr_db"] == "inf" else result["psnr_db"]
    ok = psnr >= entry["min_psnr"] and result["fraction_over"] <= entry["max_fraction_over"]
    return ok, (f"PSNR >= {entry['min_psnr']} dB, <= {entry['max_fraction_over']:.3%} "
                "pixels off by > 5/255")


# ---- thresholds from measurement ----------------------------------------------------------------

# Each scene's thresholds sit a stated margin from what facet measures against llvmpipe on the
# CI machine (recorded beside them as "measured"): 6 dB under its PSNR and twice its share of
# pixels off by > 5/255 (or, for coverage, of pixels that differ at all), never looser than the
# old global 38 dB / 0.5% / 0.05%, and never tighter than 0.01% of the pixels, so that a scene
# measured bit-identical still admits a pixel or two of float rounding. A bit-identical image
# (PSNR inf) is taken as 76 dB, which puts its threshold at 70 dB: a few pixels off by a few
# levels, never a moved shadow or a wrong exposure.
MARGIN_DB, SHARE_FACTOR, SHARE_FLOOR, IDENTICAL_DB = 6.0, 2.0, 1e-4, 76.0
LOOSEST = {"min_psnr": 38.0, "max_fraction_over": 0.005, "max_fraction_differ": 0.0005}


def derived_thresholds(entry, result):
    if entry.get("kind", "image") == "coverage":
        share = max(SHARE_FACTOR * result["fraction_differ"], SHARE_FLOOR)
        return {"max_fraction_differ": round(min(share, LOOSEST["max_fraction_differ"]), 6)}
    psnr = IDENTICAL_DB if result["psnr_db"] == "inf" else result["psnr_db"]
    share = max(SHARE_FACTOR * result["fraction_over"], SHARE_FLOOR)
    return {"min_psnr": max(math.floor((psnr - MARGIN_DB) * 10) / 10, LOOSEST["min_psnr"]),
            "max_fraction_over": round(min(share, LOOSEST["max_fraction_over"]), 6)}


def print_derived(entries, out):
    """--derive: each test's measured figures and the thresholds they give, as the lines of
    golden_scenes.json would hold them."""
    for entry in entries:
        path = os.path.join(out, entry["name"], "result.json")
        if not os.path.exists(path):
            print(f"{entry['name']}: no result (skipped or failed before comparing)")
            continue
        with open(path) as f:
            result = json.load(f)
        measured = {k: result[k] for k in ("psnr_db", "fraction_over", "fraction_differ")
                    if k in result}
        print(json.dumps({"name": entry["name"], "size": result["size"], "measured": measured,
                          "thresholds": derived_thresholds(entry, result)}))


# ---- one test ---------------------------------------------------------------------------------

# --cuda (issue 8): the CUDA backend against facet's own CPU backend, on a machine with a GPU.
# Both rasterize with the same snapped fixed-point coverage, so only float rounding in shading
# may differ. --wine (issue 21): the Windows build's CLI under Wine against the Linux build, both
# kept to the SSE4 kernels (FACET_SIMD; the Windows build has no AVX2, PITFALLS.md): the same
# code from two compilers and C libraries, so again only rounding may differ.
PEER_MIN_PSNR = 50.0


def cuda_usable(facet):
    version = subprocess.run([facet, "--version"], capture_output=True, text=True).stdout
    return "CUDA backend: compiled in; GPU" in version


def compare_renders(name, out, scene, flags, first, second):
    """Renders `scene` twice, with first and second = (label, the command before "render", its
    own flags, its environment, how it spells a path), and checks that the second picture
    matches the first at PSNR >= PEER_MIN_PSNR."""
    pngs = []
    for label, command, own_flags, env, spelt in (first, second):
        png = os.path.join(out, label + ".png")
        if os.path.exists(png):
            os.remove(png)
        if run(command + ["render", spelt(scene), "-o", spelt(png)] + flags + own_flags,
               os.path.join(out, label + ".log"), env) or not os.path.exists(png):
            print(f"{name}: FAIL: {label} failed")
            return 1
        pngs.append(png)
    expected, actual = compare.read_png(pngs[0]), compare.read_png(pngs[1])
    result, diff_rows = compare.compare(expected, actual, 5)
    diff_png = os.path.join(out, second[0] + "_diff.png")
    compare.write_png(diff_png, expected[0], expected[1], diff_rows)
    psnr = math.inf if result["psnr_db"] == "inf" else result["psnr_db"]
    result.update({"name": name, "pass": psnr >= PEER_MIN_PSNR})
    print(json.dumps(result))
    if psnr < PEER_MIN_PSNR:
        print(f"{name}: FAIL (PSNR >= {PEER_MIN_PSNR} dB against {first[0]})\n"
              f"  {first[0]}: {pngs[0]}\n  {second[0]}: {pngs[1]}\n  diff: {diff_png}")
        return 1
    print(f"{name}: pass (PSNR >= {PEER_MIN_PSNR} dB against {first[0]})")
    return 0


def run_cuda_test(entry, args, scene, flags, out):
    return compare_renders("cuda." + entry["name"], out, scene, flags,
                           ("cpu", [args.facet], ["--backend", "cpu"], None, str),
                           ("cuda", [args.facet], ["--backend", "cuda"], None, str))


def windows_path(path):
    """The path as a Windows program under Wine names it: Wine maps drive Z: to /, and a path
    that starts with '/' would be read as a Windows-style option. A built-in scene ("demo")
    is no path."""
    if not os.path.isabs(path) and not os.path.exists(path) and os.sep not in path:
        return path
    return "Z:" + os.path.abspath(path).replace("/", "\\")


def run_wine_test(entry, args, scene, flags, out):
    linux = dict(os.environ, FACET_SIMD="SSE4")
    windows = dict(args.wine_env, FACET_SIMD="SSE4")
    return compare_renders("wine." + entry["name"], out, scene, flags,
                           ("linux", [args.facet], [], linux, str),
                           ("windows", ["wine", args.wine], [], windows, windows_path))


def run_test(entry, args):
    name = entry["name"]
    if args.cuda and not cuda_usable(args.facet):
        print(f"cuda.{name}: skipped: no usable GPU here (facet --version)")
        return SKIP
    if entry.get("assets") and not os.path.isdir(os.path.join(args.shared, "assets")):
        if os.environ.get("FACET_REQUIRE_ASSETS") == "1":
            print(f"{name}: FAIL: {args.shared}/assets is missing (FACET_REQUIRE_ASSETS=1)")
            return 1
        print(f"{name}: skipped: {args.shared}/assets is missing "
              "(set FACET_REQUIRE_ASSETS=1 to fail instead)")
        return SKIP
    out = os.path.join(args.out, name)
    os.makedirs(out, exist_ok=True)
    scene = input_path(entry, args.shared)
    flags = render_flags(entry, args.full_size or os.environ.get("FACET_GOLDEN_FULL") == "1")
    if args.cuda:
        return run_cuda_test(entry, args, scene, flags, out)
    if args.wine:
        return run_wine_test(entry, args, scene, flags, out)
    reference_png = os.path.join(out, "reference.png")
    facet_png = os.path.join(out, "facet.png")
    diff_png = os.path.join(out, "diff.png")
    for stale in (reference_png, facet_png, diff_png):
        if os.path.exists(stale):
            os.remove(stale)

    started = time.monotonic()
    if run([args.reference, "render", scene, "-o", reference_png] + flags,
           os.path.join(out, "reference.log")):
        print(f"{name}: FAIL: the reference renderer failed")
        return 1
    with open(os.path.join(out, "reference.log")) as log:
        if "GL_RENDERER: llvmpipe" not in log.read():
            print(f"{name}: FAIL: the reference did not run on llvmpipe")
            return 1
    reference_s = time.monotonic() - started
    started = time.monotonic()
    if run([args.facet, "render", scene, "-o", facet_png] + flags, os.path.join(out, "facet.log")):
        print(f"{name}: FAIL: facet failed")
        return 1
    facet_s = time.monotonic() - started

    expected, actual = compare.read_png(reference_png), compare.read_png(facet_png)
    result, diff_rows = compare.compare(expected, actual, 5)
    width, height = expected[0], expected[1]
    kind = entry.get("kind", "image")
    if kind == "coverage":
        samples = int(option(flags, "--msaa", "1"))
        ok, extra = check_coverage(entry, scene, width, height, samples, expected, actual)
        result.update(extra)
        tolerance = (f"<= {entry['max_fraction_differ']:.3%} pixels differing, each within "
                     f"{entry['edge_px']:.5f} px of an edge")
    else:
        ok, tolerance = within_image_tolerance(entry, result)
    compare.write_png(diff_png, width, height, diff_rows)
    result.update({"name": name, "size": f"{width}x{height}", "pass": ok,
                   "reference_s": round(reference_s, 2), "facet_s": round(facet_s, 2)})
    with open(os.path.join(out, "result.json"), "w") as f:
        json.dump(result, f)
    print(json.dumps(result))
    if not ok:
        print(f"{name}: FAIL ({tolerance})\n  reference: {reference_png}\n  facet:     {facet_png}"
              f"\n  diff:      {diff_png} (|a-b| x8; red: off by more than 5/255)")
        return 1
    print(f"{name}: pass ({tolerance})")
    return 0


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--facet", required=True, help="facet executable")
    parser.add_argument("--reference", required=True, help="facet_reference executable")
    parser.add_argument("--out", required=True, help="folder for the images, one per test")
    parser.add_argument("--shared", default=os.path.normpath(os.path.join(HERE, "../../../shared")))
    parser.add_argument("--list", default=os.path.join(HERE, "golden_scenes.json"))
    parser.add_argument("--full-size", action="store_true", help="each scene's own image size")
    parser.add_argument("--derive", action="store_true",
                        help="with --all: print each test's measured figures and the thresholds "
                             "they give")
    parser.add_argument("--cuda", action="store_true",
                        help="compare --backend cuda with --backend cpu instead (needs a GPU)")
    parser.add_argument("--wine", metavar="FACET_EXE",
                        help="compare the Windows build's facet.exe under Wine with --facet "
                             "instead (both on SSE4)")
    which = parser.add_mutually_exclusive_group(required=True)
    which.add_argument("--name", help="the test to run")
    which.add_argument("--all", action="store_true", help="every test, one after another")
    args = parser.parse_args()
    with open(args.list) as f:
        entries = json.load(f)["tests"]
    if args.wine:
        if not os.path.exists(args.wine):
            print(f"missing: {args.wine} (scripts/build-windows.sh builds it)")
            return 1 if os.environ.get("FACET_REQUIRE_WINDOW_TESTS") == "1" else SKIP
        with wine_prefix(args.out) as env:
            args.wine_env = env
            for command, side_env in (([args.facet], os.environ), (["wine", args.wine], env)):
                version = subprocess.run(command + ["--version"], capture_output=True, text=True,
                                         env=dict(side_env, FACET_SIMD="SSE4"), timeout=120)
                if "SIMD: SSE4 in use" not in version.stdout:
                    print(f"FAIL: {' '.join(command)} with FACET_SIMD=SSE4 does not run SSE4:\n"
                          f"{version.stdout}{version.stderr}")
                    return 1
            return run_chosen(entries, args)
    return run_chosen(entries, args)


@contextlib.contextmanager
def wine_prefix(out):
    """Wine's environment, in a prefix of this run's own under OUT, booted once (its first start
    tries to install Mono and Gecko and can hang offline: PITFALLS.md), and an X server of its
    own, since facet.exe links the GDI viewer and Wine loads its display driver with it."""
    sys.path.insert(0, os.path.join(HERE, "..", "viewer"))
    import window_test as wt  # noqa: E402  (tests/viewer/window_test.py: Xvfb)
    wt.need("Xvfb", "wine")
    prefix = os.path.join(out, "wineprefix")
    os.makedirs(out, exist_ok=True)
    with wt.Xvfb() as xvfb:
        env = dict(xvfb.env, WINEPREFIX=prefix, WINEDLLOVERRIDES="mscoree,mshtml=",
                   WINEDEBUG="-all")
        if not os.path.exists(os.path.join(prefix, "system.reg")):
            boot = subprocess.run(["wineboot", "-i"], env=env, capture_output=True, timeout=300)
            if boot.returncode != 0:
                wt.fail(f"wineboot -i: {boot.stderr.decode(errors='replace')[-2000:]}")
            subprocess.run(["wineserver", "-w"], env=env, timeout=120)
        try:
            yield env
        finally:
            subprocess.run(["wineserver", "-k"], env=env, timeout=60)


def run_chosen(entries, args):
    if args.all:
        codes = [run_test(entry, args) for entry in entries]
        if args.derive:
            print_derived(entries, args.out)
        return 1 if 1 in codes else 0
    chosen = [entry for entry in entries if entry["name"] == args.name]
    if not chosen:
        print(f"error: no golden test named {args.name!r} in {args.list}")
        return 2
    return run_test(chosen[0], args)


if __name__ == "__main__":
    sys.exit(main())
