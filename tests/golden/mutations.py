#!/usr/bin/env python3
"""The golden thresholds' own test: renders deliberately wrong variants of golden scenes with
facet (exposure 5% off, the shadow map halved, another shadow mode, another texture filter, the
field of view 0.5 degrees wider, a light dropped) and compares each with the scene's llvmpipe
reference under that scene's thresholds in golden_scenes.json. Every variant must be rejected:
a threshold that lets one through would also let that mistake into facet.

  mutations.py --facet FACET --reference REF --out DIR [--shared DIR] [--list golden_scenes.json]

Prints one line per variant with the PSNR and bad-pixel share it got; exit 1 if any variant
passes, 77 if the scenes need ../shared/assets, it is missing and FACET_REQUIRE_ASSETS is not 1.
"""
import argparse
import json
import os
import sys

sys.dont_write_bytecode = True
import run_golden  # noqa: E402  (beside this file)
from run_golden import compare  # noqa: E402

def wider_fov(scene):
    scene.setdefault("camera", {})
    scene["camera"]["fov_y"] = scene["camera"].get("fov_y", 60) + 0.5


def drop_first_light(scene):
    scene["lights"] = scene["lights"][1:]


# (golden test, what is wrong, how): a list of facet flags, or a function that edits the scene.
# Every entry changes the picture: ray shadows in shadow_point (one square over a plane) give
# the same image as its 1024 map, so that scene's shadow mistakes are a halved map and none.
MUTATIONS = [
    ("seed", "exposure +5%", ["--exposure", "1.05"]),
    ("seed", "exposure -5%", ["--exposure", "0.95"]),
    ("seed", "shadow map 512 instead of 1024", ["--shadow-map-size", "512"]),
    ("seed", "ray shadows instead of the map", ["--shadows", "ray"]),
    ("seed", "trilinear filter instead of bilinear", ["--filter", "trilinear"]),
    ("seed", "fov +0.5 degrees", wider_fov),
    ("seed", "its one light dropped", drop_first_light),
    ("demo", "exposure +5%", ["--exposure", "1.05"]),
    ("demo", "ray shadows instead of the map", ["--shadows", "ray"]),
    ("demo", "nearest filter instead of trilinear", ["--filter", "nearest"]),
    ("demo", "shadow map 1024 instead of 2048", ["--shadow-map-size", "1024"]),
    ("demo", "fov +0.5 degrees", ["--fov", "50.5"]),
    ("shadow_spot", "shadow map 512 instead of 1024", ["--shadow-map-size", "512"]),
    ("shadow_point", "shadow map 512 instead of 1024", ["--shadow-map-size", "512"]),
    ("shadow_point", "no shadows instead of the map", ["--shadows", "off"]),
    ("checker_horizon_trilinear", "bilinear filter instead of trilinear", ["--filter", "bilinear"]),
    ("checker_horizon_trilinear", "fov +0.5 degrees", wider_fov),
    ("model_spot", "exposure -5%", ["--exposure", "0.95"]),
    ("model_spot", "its point light dropped", drop_first_light),
    ("model_diablo3_pose", "fov +0.5 degrees", wider_fov),
]


def absolute_paths(value, folder):
    """The scene with every string that names a file beside it made absolute, so that an edited
    copy written elsewhere still finds its meshes and textures."""
    if isinstance(value, dict):
        return {k: absolute_paths(v, folder) for k, v in value.items()}
    if isinstance(value, list):
        return [absolute_paths(v, folder) for v in value]
    if isinstance(value, str) and os.path.exists(os.path.join(folder, value)):
        return os.path.abspath(os.path.join(folder, value))
    return value


def edited_scene(scene_path, edit, out):
    with open(scene_path) as f:
        scene = absolute_paths(json.load(f), os.path.dirname(scene_path))
    edit(scene)
    path = os.path.join(out, "scene.json")
    with open(path, "w") as f:
        json.dump(scene, f)
    return path


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--facet", required=True)
    parser.add_argument("--reference", required=True)
    parser.add_argument("--out", required=True)
    parser.add_argument("--shared", default=os.path.normpath(
        os.path.join(run_golden.HERE, "../../../shared")))
    parser.add_argument("--list", default=os.path.join(run_golden.HERE, "golden_scenes.json"))
    args = parser.parse_args()
    with open(args.list) as f:
        entries = {entry["name"]: entry for entry in json.load(f)["tests"]}
    if not os.path.isdir(os.path.join(args.shared, "assets")):
        if os.environ.get("FACET_REQUIRE_ASSETS") == "1":
            print(f"FAIL: {args.shared}/assets is missing (FACET_REQUIRE_ASSETS=1)")
            return 1
        print(f"skipped: {args.shared}/assets is missing (set FACET_REQUIRE_ASSETS=1 to fail)")
        return run_golden.SKIP

    references, passed = {}, []
    for index, (name, wrong, how) in enumerate(MUTATIONS):
        entry = entries[name]
        scene = run_golden.input_path(entry, args.shared)
        flags = run_golden.render_flags(entry)
        out = os.path.join(args.out, name)
        os.makedirs(out, exist_ok=True)
        if name not in references:  # one reference render per scene
            references[name] = os.path.join(out, "reference.png")
            if run_golden.run([args.reference, "render", scene, "-o", references[name]] + flags,
                              os.path.join(out, "reference.log")):
                print(f"FAIL: the reference renderer failed on {name}")
                return 1
        variant = os.path.join(args.out, name, f"mutation{index}")
        os.makedirs(variant, exist_ok=True)
        if callable(how):
            command = [edited_scene(scene, how, variant)] + flags
        else:
            command = [scene] + flags + how
        facet_png = os.path.join(variant, "facet.png")
        if run_golden.run([args.facet, "render"] + command + ["-o", facet_png],
                          os.path.join(variant, "facet.log")):
            print(f"FAIL: facet failed on {name} with {wrong}")
            return 1
        expected, actual = compare.read_png(references[name]), compare.read_png(facet_png)
        result, diff_rows = compare.compare(expected, actual, 5)
        compare.write_png(os.path.join(variant, "diff.png"), expected[0], expected[1], diff_rows)
        accepted, tolerance = run_golden.within_image_tolerance(entry, result)
        verdict = "PASSED THE GOLDEN TEST" if accepted else "rejected"
        print(f"{name} with {wrong}: {result['psnr_db']} dB, {result['fraction_over']:.3%} "
              f"off by > 5/255: {verdict} ({tolerance})")
        if accepted:
            passed.append(f"{name} with {wrong} ({variant})")
    if passed:
        print("FAIL: the golden thresholds accept these wrong renders:\n  " + "\n  ".join(passed))
        return 1
    print(f"all {len(MUTATIONS)} wrong variants rejected")
    return 0


if __name__ == "__main__":
    sys.exit(main())
