#!/usr/bin/env python3
"""One side of bench/python_dataset.sh: 100 views at 512x512 of the 100k-triangle dragon,
colour + depth + object mask per view, on one orbit shared by every side.

Usage: python_dataset.py facet|pyrender MODEL.obj COUNTS.txt [MSAA, facet only; default 1]
       python_dataset.py orbit MODEL.obj      (prints "azimuth elevation distance" per view, for the shell loop)

facet runs in build/venv-numpy2 (the installed module), pyrender in build/bench-pyrender.
Each view is summarised and dropped before the next one, so peak memory measures the renderer,
not a list of 100 frames; COUNTS.txt gets one line per view (mask pixels, mean depth over the mask)
so that the driver can check the sides drew the same picture.
"""
import math
import os
import sys

import numpy as np

VIEWS, SIZE, FOV_Y, ELEVATION = 100, 512, 60.0, 20.0


def orbit(bmin, bmax):
    """Same cameras for all sides: the bounding box's sphere, framed with 10% margin."""
    bmin, bmax = np.asarray(bmin, float), np.asarray(bmax, float)
    centre = (bmin + bmax) / 2
    radius = np.linalg.norm(bmax - bmin) / 2
    distance = radius / math.sin(math.radians(FOV_Y) / 2) * 1.1
    views = []
    for i in range(VIEWS):
        az, el = math.radians(i * 360.0 / VIEWS), math.radians(ELEVATION)
        # facet's CLI convention: azimuth 0 sits on +Z looking down -Z, positive azimuth turns about +Y.
        direction = np.array([math.cos(el) * math.sin(az), math.sin(el), math.cos(el) * math.cos(az)])
        views.append((i * 360.0 / VIEWS, centre + distance * direction))
    return centre, radius, distance, views


def summary(mask, depth):
    # pyrender's depth comes from its 4x MSAA pass, its mask from the 1-sample SEG pass: edge pixels
    # can differ, so the mean depth skips mask pixels without a depth.
    valid = mask & np.isfinite(depth) & (depth > 0)
    return int(mask.sum()), float(depth[valid].mean()) if valid.any() else 0.0


def run_facet(model, out, msaa=1):
    import facet
    scene = facet.Scene.load(model)
    centre, _, _, views = orbit(scene.info["bounds_min"], scene.info["bounds_max"])
    renderer = facet.Renderer(threads=0)
    for _, pos in views:
        camera = facet.Camera.look_at(tuple(pos), tuple(centre), up=(0, 1, 0), fov_y=FOV_Y,
                                      width=SIZE, height=SIZE)
        frame = renderer.render(scene, camera, aovs=("color", "depth", "object_id"), msaa=msaa)
        mask = frame["object_id"] >= 0
        out.append(summary(mask, frame["depth"]) + (int(frame["color"][..., :3].sum()),))


def run_pyrender(model, out):
    os.environ["PYOPENGL_PLATFORM"] = "egl"
    import pyrender
    import trimesh
    tm = trimesh.load(model, force="mesh", process=False)
    centre, radius, distance, views = orbit(*tm.bounds)
    scene = pyrender.Scene(ambient_light=(0.1, 0.1, 0.1), bg_color=(0, 0, 0, 0))
    # smooth=False: flat per-face normals, like facet's for an OBJ without normals.
    node = scene.add(pyrender.Mesh.from_trimesh(tm, smooth=False))
    camera = scene.add(pyrender.PerspectiveCamera(yfov=math.radians(FOV_Y), aspectRatio=1.0,
                                                  znear=max(distance - radius, 1e-3) * 0.5,
                                                  zfar=(distance + radius) * 2))
    light = scene.add(pyrender.DirectionalLight(intensity=3.0))  # a headlight
    renderer = pyrender.OffscreenRenderer(SIZE, SIZE)
    from OpenGL import GL
    gl = GL.glGetString(GL.GL_RENDERER).decode()
    assert "llvmpipe" in gl, gl  # timings are meant for Mesa's CPU rasterizer
    print("pyrender GL_RENDERER:", gl, file=sys.stderr)
    seg_map = {node: (255, 255, 255)}
    for _, pos in views:
        # pyrender poses are camera-to-world with OpenGL axes: the camera looks down its local -Z.
        z = (pos - centre) / np.linalg.norm(pos - centre)
        x = np.cross((0.0, 1.0, 0.0), z)
        x /= np.linalg.norm(x)
        pose = np.eye(4)
        pose[:3, 0], pose[:3, 1], pose[:3, 2], pose[:3, 3] = x, np.cross(z, x), z, pos
        scene.set_pose(camera, pose)
        scene.set_pose(light, pose)
        color, depth = renderer.render(scene)
        # Instance masks the way pyrender documents them: a second pass with RenderFlags.SEG.
        seg, _ = renderer.render(scene, flags=pyrender.RenderFlags.SEG, seg_node_map=seg_map)
        mask = seg[..., 0] > 0
        out.append(summary(mask, depth) + (int(color.sum()),))
    renderer.delete()


def main():
    side, model = sys.argv[1], sys.argv[2]
    if side == "orbit":
        import trimesh  # only for the bounds; same numbers as facet's scene.info
        _, _, distance, views = orbit(*trimesh.load(model, force="mesh", process=False).bounds)
        for az, _ in views:
            print(f"{az:.1f} {ELEVATION:.1f} {distance:.6f}")
        return
    out = []
    if side == "facet":
        run_facet(model, out, int(sys.argv[4]) if len(sys.argv) > 4 else 1)
    else:
        run_pyrender(model, out)
    with open(sys.argv[3], "w") as f:
        for n, d, _ in out:
            f.write(f"{n} {d:.6f}\n")
    print(f"{side}: {len(out)} views, {sum(o[0] for o in out)} mask pixels, colour sum {sum(o[2] for o in out)}")


if __name__ == "__main__":
    main()
