"""The Python module against answers the tests compute themselves (issue 18, SPEC §10).

FACET_CLI names the `facet` executable for the comparisons with the command line; without it
those tests skip (scripts/test-python.sh always sets it).
"""

import os
import subprocess
import sys
import threading
import time
import zlib
from pathlib import Path

import numpy as np
import pytest

import facet

HERE = Path(__file__).resolve().parent
CLI = os.environ.get("FACET_CLI")


def read_png(path):
    """A PNG as facet writes it by default (every row SUB-filtered), without PIL: 8-bit RGBA as
    uint8 (H, W, 4), 16-bit grey as uint16 (H, W)."""
    data = Path(path).read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    pos, chunks = 8, []
    while pos < len(data):
        length = int.from_bytes(data[pos : pos + 4], "big")
        kind, body = data[pos + 4 : pos + 8], data[pos + 8 : pos + 8 + length]
        if kind == b"IHDR":
            width, height = int.from_bytes(body[:4], "big"), int.from_bytes(body[4:8], "big")
            depth, colour = body[8], body[9]
            assert (depth, colour) in ((8, 6), (16, 0)), "8-bit RGBA or 16-bit grey"
        elif kind == b"IDAT":
            chunks.append(body)
        pos += 12 + length
    rows = np.frombuffer(zlib.decompress(b"".join(chunks)), np.uint8).reshape(height, -1)
    assert set(np.unique(rows[:, 0])) <= {0, 1}, "filters NONE and SUB only"
    pixels = rows[:, 1:].reshape(height, width, -1).astype(np.int64)  # bytes per pixel: 4 or 2
    sub = rows[:, 0] == 1
    pixels[sub] = np.cumsum(pixels[sub], axis=1)  # SUB: each byte adds the one a pixel before
    pixels %= 256
    if depth == 8:
        return pixels.astype(np.uint8)
    return (pixels[..., 0] * 256 + pixels[..., 1]).astype(np.uint16)


def cube_arrays():
    positions = np.array(
        [[-1, -1, -1], [1, -1, -1], [1, 1, -1], [-1, 1, -1],
         [-1, -1, 1], [1, -1, 1], [1, 1, 1], [-1, 1, 1]], np.float32)
    indices = np.array(
        [[0, 2, 1], [0, 3, 2], [4, 5, 6], [4, 6, 7], [0, 1, 5], [0, 5, 4],
         [3, 6, 2], [3, 7, 6], [0, 4, 7], [0, 7, 3], [1, 2, 6], [1, 6, 5]], np.uint32)
    return positions, indices


def write_cube_obj(path):
    positions, indices = cube_arrays()
    lines = [f"v {x:g} {y:g} {z:g}" for x, y, z in positions]
    lines += [f"f {a + 1} {b + 1} {c + 1}" for a, b, c in indices]
    path.write_text("\n".join(lines) + "\n")


def test_version_and_target():
    assert facet.__version__.count(".") == 2
    assert facet.simd_target()


@pytest.mark.skipif(not CLI, reason="FACET_CLI is not set")
def test_python_and_cli_render_the_same_bytes(tmp_path):
    write_cube_obj(tmp_path / "cube.obj")
    subprocess.run([CLI, "render", str(tmp_path / "cube.obj"), "-o", str(tmp_path / "cli.png"),
                    "--msaa", "4"], check=True)
    scene = facet.Scene.load(str(tmp_path / "cube.obj"))
    out = facet.Renderer().render(scene, msaa=4)
    cli = read_png(tmp_path / "cli.png")
    assert cli.shape == out["color"].shape == (720, 1280, 4)
    assert np.array_equal(cli, out["color"])


def test_cube_from_arrays_renders_as_the_cube_from_obj(tmp_path):
    write_cube_obj(tmp_path / "cube.obj")
    loaded = facet.Scene.load(str(tmp_path / "cube.obj"))
    camera = facet.Camera.look_at((3, 2.5, 4), (0, 0, 0), width=128, height=96)
    built = facet.Scene()
    built.add_mesh(*cube_arrays())
    renderer = facet.Renderer()
    # What a bare model gets (SPEC §2), given to the built scene too.
    options = dict(light_rig="studio", cull="none", background=(0.05, 0.05, 0.06))
    a = renderer.render(loaded, camera, **options)["color"]
    b = renderer.render(built, camera, **options)["color"]
    assert (a[..., 3] > 0).all() and (a[..., :3] > 0).any()
    assert np.array_equal(a, b)


def centred_camera(width, height, fov_y, near=0.1, far=100.0):
    return facet.Camera.look_at((0, 0, 0), (0, 0, -1), fov_y=fov_y, width=width, height=height,
                                near=near, far=far)


def test_metric_depth_of_planes_from_the_ray():
    width, height, fov = 120, 90, 60.0
    f = 0.5 * height / np.tan(np.radians(fov / 2))
    for distance in (1.0, 10.0, 90.0):
        scene = facet.Scene()
        h = 2 * distance
        scene.add_mesh(np.array([[-h, -h, -distance], [h, -h, -distance], [h, h, -distance],
                                 [-h, h, -distance]], np.float32), np.array([[0, 1, 2], [0, 2, 3]]))
        scene.add_light("directional", direction=(0, 0, -1))
        out = facet.Renderer().render(scene, centred_camera(width, height, fov),
                                      aovs=("depth", "window_depth"))
        depth = out["depth"].astype(np.float64)
        assert np.all(np.abs(depth - distance) / distance < 1e-5), distance
        # Window depth is OpenGL's for the same distance.
        n, far = 0.1, 100.0
        z_ndc = (far + n) / (far - n) - 2 * far * n / ((far - n) * distance)
        assert np.allclose(out["window_depth"], 0.5 * z_ndc + 0.5, atol=1e-6)
    assert f > 0


def test_opencv_camera_projects_a_disc_centre_where_K_Rt_says():
    width, height = 160, 120
    K = np.array([[150.0, 0, 70.25], [0, 140.0, 64.5], [0, 0, 1]])
    a, b = np.radians(25), np.radians(-15)
    R = np.array([[np.cos(a), 0, np.sin(a)], [0, 1, 0], [-np.sin(a), 0, np.cos(a)]]) @ np.array(
        [[1, 0, 0], [0, np.cos(b), -np.sin(b)], [0, np.sin(b), np.cos(b)]])
    t = np.array([0.3, -0.1, 2.0])
    camera = facet.Camera.from_opencv(K, R, t, width, height, near=0.1, far=50)
    assert np.allclose(camera.K, K, atol=0, rtol=0)
    R2, t2 = camera.opencv_pose
    assert np.abs(R2 - R).max() < 1e-9 and np.abs(t2.ravel() - t).max() < 1e-9
    for offset in [(0, 0, 0), (0.6, 0.3, 0), (-0.7, -0.45, 0.5), (0.8, -0.5, -0.8)]:
        centre_cam = np.array([offset[0], offset[1], 4 + offset[2]])
        centre = R.T @ (centre_cam - t)
        phi = np.linspace(0, 2 * np.pi, 128, endpoint=False)
        ring = np.stack([0.3 * np.cos(phi), 0.3 * np.sin(phi), np.zeros_like(phi)], 1) @ R
        positions = np.vstack([centre, centre + ring]).astype(np.float32)
        s = np.arange(128)
        indices = np.stack([np.zeros(128, int), 1 + s, 1 + (s + 1) % 128], 1)
        scene = facet.Scene()
        scene.add_mesh(positions, indices)
        scene.add_light("directional", direction=(0, 0, -1))
        alpha = facet.Renderer().render(scene, camera, ssaa=4, cull="none",
                                        background="transparent")["color"][..., 3] / 255.0
        ys, xs = np.mgrid[0:height, 0:width]
        u, v = (alpha * xs).sum() / alpha.sum(), (alpha * ys).sum() / alpha.sum()
        p = K @ (R @ centre + t)
        assert abs(u - p[0] / p[2]) < 0.05 and abs(v - p[1] / p[2]) < 0.05, (offset, u, v, p)


def test_pose_and_opencv_round_trip():
    rng = np.random.default_rng(5)
    for _ in range(50):
        q = rng.normal(size=4)
        q /= np.linalg.norm(q)
        w, x, y, z = q
        R = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                      [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                      [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])
        t = rng.uniform(-10, 10, 3)
        K = np.array([[rng.uniform(200, 900), 0, rng.uniform(100, 500)],
                      [0, rng.uniform(200, 900), rng.uniform(100, 400)], [0, 0, 1]])
        cv = facet.Camera.from_opencv(K, R, t, 640, 480)
        gl = facet.Camera.from_pose(cv.pose, width=640, height=480)
        R2, t2 = gl.opencv_pose
        assert np.abs(R2 - R).max() < 1e-9 and np.abs(t2.ravel() - t).max() < 1e-9
        assert np.abs(cv.K - K).max() < 1e-9
        # The pose in OpenGL's axes looks down its -z: R's third row, negated.
        assert np.abs(cv.pose[:3, 2] + R[2]).max() < 1e-9


def test_bad_arguments_raise_named_errors_without_crashing():
    result = subprocess.run([sys.executable, "-X", "faulthandler", str(HERE / "bad_arguments.py")],
                            capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stdout + result.stderr
    assert "bad calls: " in result.stdout
    count = int(result.stdout.split("bad calls: ")[1].split()[0])
    assert count >= 30


def rss_kb():
    for line in Path("/proc/self/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1])
    raise RuntimeError("no VmRSS")


def test_a_thousand_renders_with_every_output_do_not_grow_the_process():
    scene = facet.Scene.demo()
    renderer = facet.Renderer()
    camera = facet.Camera.look_at((0, 1.5, 4), (0, 0.5, 0), width=512, height=512, near=0.1,
                                  far=100)
    everything = ("color", "linear", "depth", "window_depth", "normal", "object_id",
                  "material_id", "triangle_id", "uv")
    # Warm (the renderer's working memory, the allocator's arenas), and measured as the loop
    # runs: one frame's outputs alive while the next renders.
    for _ in range(20):
        out = renderer.render(scene, camera, aovs=everything)
    before = rss_kb()
    for _ in range(1000):
        out = renderer.render(scene, camera, aovs=everything)
    grown_mb = (rss_kb() - before) / 1024
    assert out["uv"].shape == (512, 512, 2)
    assert grown_mb < 5, f"grew {grown_mb:.1f} MB"


def test_a_4k_colour_output_is_facets_own_buffer():
    scene = facet.Scene.demo()
    renderer = facet.Renderer()
    camera = facet.Camera.look_at((0, 1.5, 4), (0, 0.5, 0), width=3840, height=2160)
    color = renderer.render(scene, camera)["color"]
    assert color.shape == (2160, 3840, 4) and color.dtype == np.uint8
    # The array's memory is where facet rendered the frame: numpy made no copy, and does not own
    # it (the base is the capsule that frees facet's buffer with the array).
    assert color.ctypes.data == renderer._last_color_address
    assert not color.flags.owndata
    assert not isinstance(color.base, np.ndarray)


def test_the_gil_is_released_while_rendering():
    scene = facet.Scene.demo()
    renderer = facet.Renderer(threads=1)
    camera = facet.Camera.look_at((0, 1.5, 4), (0, 0.5, 0), width=1920, height=1080)
    start = time.perf_counter()
    renderer.render(scene, camera, ssaa=2)
    one = time.perf_counter() - start
    ssaa = 2 if one > 0.5 else 4  # about a second of rendering
    ticks = []
    stop = threading.Event()

    def count():
        while not stop.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.001)

    thread = threading.Thread(target=count)
    thread.start()
    time.sleep(0.05)
    start = time.perf_counter()
    renderer.render(scene, camera, ssaa=ssaa)
    end = time.perf_counter()
    stop.set()
    thread.join()
    during = [t for t in ticks if start <= t <= end]
    assert end - start > 0.3
    # The other thread ran all along: ticks at least every 50 ms through the render.
    assert len(during) > (end - start) / 0.05
    gaps = np.diff([start] + during + [end])
    assert gaps.max() < 0.1, gaps.max()


def test_render_many_renders_each_camera():
    scene = facet.Scene.demo()
    cameras = [facet.Camera.look_at((4 * np.sin(a), 1.5, 4 * np.cos(a)), (0, 0.5, 0),
                                    width=64, height=48) for a in np.linspace(0, 6, 5)]
    renderer = facet.Renderer()
    many = renderer.render_many(scene, cameras, aovs=("color", "object_id"))
    assert len(many) == 5
    for camera, out in zip(cameras, many):
        single = renderer.render(scene, camera, aovs=("color", "object_id"))
        assert np.array_equal(single["color"], out["color"])
        assert np.array_equal(single["object_id"], out["object_id"])


def test_moving_and_hiding_objects_between_frames():
    scene = facet.Scene()
    positions, indices = cube_arrays()
    a = scene.add_mesh(positions * 0.5, indices)
    b = scene.add_mesh(positions * 0.5, indices, transform=np.array(
        [[1, 0, 0, 2], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]], np.float64))
    scene.add_light("point", position=(2, 4, 4), power=400)
    camera = facet.Camera.look_at((1, 1, 6), (1, 0, 0), width=96, height=64, near=0.1, far=50)
    renderer = facet.Renderer()
    ids = renderer.render(scene, camera, aovs=("object_id",))["object_id"]
    assert set(np.unique(ids)) == {-1, a, b}
    scene.set_visible(a, False)
    ids = renderer.render(scene, camera, aovs=("object_id",))["object_id"]
    assert set(np.unique(ids)) == {-1, b}
    scene.set_visible(a, True)
    scene.set_transform(a, np.array([[1, 0, 0, -9], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1.0]]))
    ids = renderer.render(scene, camera, aovs=("object_id",))["object_id"]
    assert set(np.unique(ids)) == {-1, b}
    assert scene.transform(a)[0, 3] == -9


def test_input_errors_carry_file_and_line(tmp_path):
    bad = tmp_path / "bad.obj"
    bad.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n")
    with pytest.raises(facet.InputError) as info:
        facet.Scene.load(str(bad), strict=True)
    assert info.value.file == str(bad) and info.value.line == 4
    with pytest.raises(facet.LimitError):
        facet.Scene.load(bad, max_file_bytes=4)  # a pathlib.Path as well as a str


def test_the_dataset_example_writes_100_views(tmp_path):
    example = HERE.parent.parent / "examples" / "dataset.py"
    subprocess.run([sys.executable, str(example), str(example.parent / "models/spot/spot_triangulated.obj"),
                    str(tmp_path)], check=True, timeout=300)
    cameras = __import__("json").loads((tmp_path / "cameras.json").read_text())
    assert len(cameras["views"]) == 100
    for view in (0, 37, 99):
        color = read_png(tmp_path / f"{view:03d}_color.png")
        mask = read_png(tmp_path / f"{view:03d}_mask.png")
        depth = np.load(tmp_path / f"{view:03d}_depth.npy")
        assert color.shape == (512, 512, 4) and mask.shape == depth.shape == (512, 512)
        # One object, id 0, stored as 1; the mask is exactly where depth is finite.
        assert set(np.unique(mask)) == {0, 1}
        assert np.array_equal(mask == 1, np.isfinite(depth))
        K = np.array(cameras["views"][view]["K"])
        assert K[0, 2] == 255.5 and K[1, 2] == 255.5
