"""A small dataset: 100 views of a model, each with its colour, its object mask and its depth,
and every camera's K and pose in cameras.json (README, section Python).

    python examples/dataset.py [MODEL] [OUT_DIR]
"""
import json
import sys
from pathlib import Path

import numpy as np

import facet

model = sys.argv[1] if len(sys.argv) > 1 else Path(__file__).parent / "models/spot/spot_triangulated.obj"
out = Path(sys.argv[2] if len(sys.argv) > 2 else "dataset")
out.mkdir(parents=True, exist_ok=True)

scene = facet.Scene.load(str(model))
low, high = np.array(scene.info["bounds_min"]), np.array(scene.info["bounds_max"])
centre, radius = (low + high) / 2, np.linalg.norm(high - low) / 2
renderer = facet.Renderer()
cameras = []
for view in range(100):
    azimuth, elevation = np.radians(3.6 * view), np.radians(20 + 15 * np.sin(view / 8))
    direction = [np.sin(azimuth) * np.cos(elevation), np.sin(elevation), np.cos(azimuth) * np.cos(elevation)]
    camera = facet.Camera.look_at(centre + 2.5 * radius * np.array(direction), centre, fov_y=45, width=512, height=512)
    images = renderer.render(scene, camera, aovs=("color", "object_id", "depth"))
    facet.write_png(out / f"{view:03d}_color.png", images["color"])
    facet.write_png(out / f"{view:03d}_mask.png", images["object_id"])  # 16-bit: id + 1, 0 = none
    np.save(out / f"{view:03d}_depth.npy", images["depth"])  # metres along the axis, inf = none
    cameras.append({"view": view, "K": camera.K.tolist(), "pose": camera.pose.tolist()})
(out / "cameras.json").write_text(json.dumps({"width": 512, "height": 512, "views": cameras}, indent=1))
print(f"{out}: {len(cameras)} views")
