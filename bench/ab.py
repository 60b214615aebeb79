#!/usr/bin/env python3
"""Two builds of facet against each other through bench/run_all --quick, interleaved scene by
scene in one sitting (issue 15, acceptance 5: a refactoring must leave the speed within 3%):
for each scene, run_all with build A, then with build B, then the next scene; llvmpipe is timed
in both runs. Prints each build's table summary (median ratio facet/llvmpipe) and, per row, facet
B / facet A, with their median.

  bench/ab.py BUILD_A BUILD_B [--out ab.json] [--scenes S ...]
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
QUICK_SCENES = ["demo", "seed", "showcase", "field_10k", "field_100k", "field_1m"]


def run(build, scene, out):
    subprocess.run([sys.executable, os.path.join(HERE, "run_all"), "--quick", "--build", build,
                    "--scenes", scene, "--out", out], check=True, stdout=subprocess.DEVNULL)
    with open(out) as f:
        return json.load(f)


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("build_a")
    parser.add_argument("build_b")
    parser.add_argument("--out", help="also write both builds' rows as JSON here")
    parser.add_argument("--scenes", nargs="+", default=QUICK_SCENES)
    args = parser.parse_args()
    rows = {"a": [], "b": []}
    machine = None
    with tempfile.TemporaryDirectory() as tmp:
        for scene in args.scenes:
            for side, build in (("a", args.build_a), ("b", args.build_b)):
                result = run(build, scene, os.path.join(tmp, f"{side}.json"))
                machine = result["machine"]
                rows[side] += result["rows"]
                print(f"{scene} {side}: " + ", ".join(
                    f"{r['size'] or 'own'} {r['set']} {r.get('facet_ms', float('nan')):.1f}"
                    for r in result["rows"]), file=sys.stderr, flush=True)
    print(f"machine: {machine['nproc']} cores, {machine['cpu']}")
    for side, build in (("a", args.build_a), ("b", args.build_b)):
        ratios = [r["ratio"] for r in rows[side] if "ratio" in r]
        print(f"{side} ({build}): {len(ratios)} rows, median ratio facet/llvmpipe "
              f"{statistics.median(ratios):.3f}")
    key = lambda r: (r["scene"], r["size"], r["set"])
    a = {key(r): r for r in rows["a"] if "facet_ms" in r}
    per_row = []
    for r in rows["b"]:
        if "facet_ms" in r and key(r) in a:
            per_row.append((key(r), r["facet_ms"] / a[key(r)]["facet_ms"]))
    for (scene, size, name), ratio in per_row:
        print(f"  {scene:10} {size or '(own)':10} {name:8} facet b/a {ratio:.3f}")
    print(f"median of facet b/a over {len(per_row)} rows: "
          f"{statistics.median(r for _, r in per_row):.3f}")
    if args.out:
        with open(args.out, "w") as f:
            json.dump({"machine": machine, "builds": [args.build_a, args.build_b], "rows": rows},
                      f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
