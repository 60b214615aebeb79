#!/usr/bin/env python3
"""Renders every shared model (../shared/assets/**/*.obj, .ply, .stl) as a bare model with two
facet builds and says, model by model, whether the pictures are byte-identical: how a change that
must not move existing pictures (issue 16: convex faces keep the fan from their first corner) is
checked on real files.

  bench/models_md5.py FACET_BEFORE FACET_AFTER [--size WxH]

A model either build refuses is listed with its exit code. Exit 0 always: the table is the result.
"""
import argparse
import hashlib
import os
import pathlib
import subprocess
import tempfile

ASSETS = pathlib.Path(__file__).resolve().parent.parent.parent / "shared" / "assets"


def picture(facet, model, size, out):
    r = subprocess.run([facet, "render", str(model), "-o", out, "--size", size],
                       capture_output=True, text=True)
    if r.returncode != 0:
        return f"exit {r.returncode}"
    return hashlib.md5(pathlib.Path(out).read_bytes()).hexdigest()


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("before")
    parser.add_argument("after")
    parser.add_argument("--size", default="320x240")
    args = parser.parse_args()
    models = sorted(p for p in ASSETS.rglob("*") if p.suffix.lower() in (".obj", ".ply", ".stl"))
    same = differ = 0
    with tempfile.TemporaryDirectory() as folder:
        for model in models:
            a = picture(os.path.abspath(args.before), model, args.size, f"{folder}/a.png")
            b = picture(os.path.abspath(args.after), model, args.size, f"{folder}/b.png")
            verdict = "identical" if a == b else "DIFFERENT"
            same += a == b
            differ += a != b
            print(f"{verdict:9}  {model.relative_to(ASSETS)}  {a[:12]}  {b[:12]}")
    print(f"{same} identical, {differ} different, of {len(models)} models")


if __name__ == "__main__":
    main()
