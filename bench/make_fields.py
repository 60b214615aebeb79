#!/usr/bin/env python3
"""Writes the generated benchmark scenes of issue 5: "fields" of 10k, 100k, 1M and 4M triangles.

  bench/make_fields.py [--out DIR]      (default: bench/scenes)

Each field is a k×k grid of spheres and tori (alternating like a chessboard) standing on a
checker-textured plane, lit by a point light and a directional light, seen by the same camera.
Every field covers the same ground with the same camera, so the pixels drawn stay about the same
and only the triangle count changes: k and the primitives' segments × rings are chosen so that
k² · 2 · segments · rings (+ 2 for the floor) is the field's nominal count. Only facet scene
primitives are used (SPEC §3), so the files are small and need no assets.
"""
import argparse
import json
import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# name: (k, segments, rings); each primitive has 2 · segments · rings triangles.
FIELDS = {
    "field_10k": (5, 20, 10),      # 25 objects × 400 = 10,000
    "field_100k": (10, 25, 20),    # 100 objects × 1,000 = 100,000
    "field_1m": (20, 50, 25),      # 400 objects × 2,500 = 1,000,000
    "field_4m": (40, 50, 25),      # 1,600 objects × 2,500 = 4,000,000
}
EXTENT = 20.0  # metres: the field is EXTENT × EXTENT, centred on the origin


def palette(i, j, k):
    """A smooth colour ramp over the grid, so that neighbouring objects differ."""
    u, v = i / max(1, k - 1), j / max(1, k - 1)
    return [round(0.25 + 0.65 * u, 3), round(0.3 + 0.5 * (1 - abs(u - v)), 3),
            round(0.25 + 0.65 * v, 3)]


def field(k, segments, rings):
    spacing = EXTENT / k
    objects = [{"primitive": "plane", "size": [EXTENT + 4, EXTENT + 4], "uv_scale": [12, 12],
                "material": {"kd": [0.8, 0.8, 0.8], "ks": [0.04, 0.04, 0.04], "ns": 8,
                             "map_kd": "checker"}}]
    for i in range(k):
        for j in range(k):
            x = -EXTENT / 2 + spacing * (i + 0.5)
            z = -EXTENT / 2 + spacing * (j + 0.5)
            material = {"kd": palette(i, j, k), "ks": [0.25, 0.25, 0.25], "ns": 48}
            if (i + j) % 2 == 0:
                r = 0.38 * spacing
                objects.append({"primitive": "sphere", "radius": round(r, 4), "segments": segments,
                                "rings": rings, "translate": [round(x, 4), round(r, 4), round(z, 4)],
                                "material": material})
            else:
                radius, tube = 0.28 * spacing, 0.12 * spacing
                # Stood on edge (rotated about X) and turned about Y, so every torus shows its hole.
                objects.append({"primitive": "torus", "radius": round(radius, 4),
                                "tube": round(tube, 4), "segments": segments, "rings": rings,
                                "translate": [round(x, 4), round(radius + tube, 4), round(z, 4)],
                                "rotate": [90, (37 * (i * k + j)) % 180, 0],
                                "material": material})
    return {
        "camera": {"position": [0, 0.55 * EXTENT, 0.85 * EXTENT], "look_at": [0, 0, -0.05 * EXTENT],
                   "up": [0, 1, 0], "fov_y": 50, "near": 0.1, "far": 4 * EXTENT},
        "image": {"width": 1920, "height": 1080, "background": [0.35, 0.45, 0.6]},
        "render": {"msaa": 4, "filter": "trilinear", "shadows": "map", "shadow_map_size": 2048},
        "ambient": [0.06, 0.06, 0.08],
        "lights": [
            {"type": "point", "position": [0.2 * EXTENT, 0.6 * EXTENT, 0.3 * EXTENT],
             "color": [1, 0.95, 0.85], "power": 20 * EXTENT * EXTENT},
            {"type": "directional", "direction": [-0.4, -1, -0.3], "color": [0.6, 0.7, 0.9],
             "irradiance": 0.9},
        ],
        "objects": objects,
    }


def to_text(scene):
    """JSON with one object per line: readable, and small enough to commit."""
    compact = lambda value: json.dumps(value, separators=(", ", ": "))
    head = ",\n".join(f' "{key}": {compact(value)}' for key, value in scene.items()
                       if key != "objects")
    body = ",\n".join("  " + compact(o) for o in scene["objects"])
    return "{\n" + head + ',\n "objects": [\n' + body + "\n ]\n}\n"


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", default=os.path.join(ROOT, "bench", "scenes"),
                        help="folder for field_*.json (default: bench/scenes)")
    args = parser.parse_args()
    os.makedirs(args.out, exist_ok=True)
    for name, (k, segments, rings) in FIELDS.items():
        path = os.path.join(args.out, name + ".json")
        scene = field(k, segments, rings)
        text = to_text(scene)
        if not os.path.exists(path) or open(path).read() != text:
            with open(path + ".tmp", "w") as f:
                f.write(text)
            os.replace(path + ".tmp", path)
        triangles = 2 + k * k * 2 * segments * rings
        print(f"{path}: {k}x{k} objects, {segments}x{rings} each, {triangles:,} triangles",
              file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
