#!/usr/bin/env python3
"""md5 of the decoded pixels of every picture a refactoring must not change (issue 15):
the demo, ../shared/scenes/seed.json, ../shared/scenes/showcase.json and every golden scene
(tests/golden/golden_scenes.json, with the flags the golden test gives it), each at --threads 1 and 2,
of the PNG's decoded RGBA and of the --linear output's float32 bytes.

  bench/picture_md5.py [--facet build/release/facet] [--out md5.json]

Prints one line per picture, "name threads png-md5 linear-md5", and the SIMD target the binary
reports (the CLI dispatches to the best target this CPU runs; compare runs on one machine).
Two runs are compared with `diff`.
"""
import argparse
import hashlib
import json
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "tools", "reference"))
sys.path.insert(0, os.path.join(ROOT, "tests", "golden"))
import compare  # noqa: E402  (tools/reference/compare.py: read_png)
import run_golden  # noqa: E402  (tests/golden/run_golden.py: input_path, render_flags)

SHARED = os.path.join(ROOT, "..", "shared")


def pictures():
    """(name, input, extra args) for every picture, inputs relative to ROOT."""
    yield "demo", "demo", []
    for scene in ("seed", "showcase"):
        yield scene, os.path.join(SHARED, "scenes", scene + ".json"), []
    with open(os.path.join(ROOT, "tests", "golden", "golden_scenes.json")) as f:
        tests = json.load(f)["tests"]
    for test in tests:
        yield test["name"], run_golden.input_path(test, SHARED), run_golden.render_flags(test)


def npy_payload(path):
    """The bytes after a .npy header (format 1.0: magic, version, 2-byte header length)."""
    with open(path, "rb") as f:
        data = f.read()
    return data[10 + int.from_bytes(data[8:10], "little"):]


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--facet", default=os.path.join(ROOT, "build", "release", "facet"))
    parser.add_argument("--out", help="also write the table as JSON here")
    args = parser.parse_args()
    version = subprocess.run([args.facet, "--version"], capture_output=True, text=True,
                             check=True).stdout
    simd = next((line for line in version.splitlines() if line.startswith("SIMD")), "?")
    print(simd)
    table = {"simd": simd, "pictures": []}
    with tempfile.TemporaryDirectory() as tmp:
        png, linear = os.path.join(tmp, "p.png"), os.path.join(tmp, "p.npy")
        for name, path, extra in pictures():
            if path != "demo" and not os.path.exists(path):
                print(f"{name}: skipped ({path} not found)", file=sys.stderr)
                continue
            for threads in (1, 2):
                subprocess.run([args.facet, "render", path, "-o", png, "--linear", linear,
                                "--threads", str(threads)] + extra, check=True,
                               stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
                width, height, rows = compare.read_png(png)
                pixels = hashlib.md5(b"".join(bytes(r) for r in rows)).hexdigest()
                floats = hashlib.md5(npy_payload(linear)).hexdigest()
                print(f"{name} {threads} {pixels} {floats}", flush=True)
                table["pictures"].append({"name": name, "threads": threads, "png": pixels,
                                          "linear": floats, "size": f"{width}x{height}"})
    if args.out:
        with open(args.out, "w") as f:
            json.dump(table, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
