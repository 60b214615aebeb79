"""Bad arguments from Python, each of which must raise TypeError, ValueError or facet.InputError
whose message names the argument, and none of which may crash the interpreter. Run under
`python -X faulthandler` by test_facet.py; prints "bad calls: N" at the end."""

import numpy as np

import facet

scene = facet.Scene()
scene.add_light("directional", direction=(0, -1, 0))
positions = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0]], np.float32)
indices = np.array([[0, 1, 2]], np.int32)
renderer = facet.Renderer()
camera = facet.Camera.look_at((0, 0, 3), (0, 0, 0), width=32, height=24)
pose = camera.pose
K = np.array([[30.0, 0, 15.5], [0, 30.0, 11.5], [0, 0, 1]])
R, t = np.eye(3), np.array([0.0, 0, 3])
readonly = positions.copy()
readonly.flags.writeable = False
nan_positions = positions.copy()
nan_positions[1, 2] = np.nan

calls = [
    # (what, the call, the exception types allowed, a word the message must hold)
    ("int positions", lambda: scene.add_mesh(positions.astype(np.int32), indices), TypeError, "positions"),
    ("positions (N, 2)", lambda: scene.add_mesh(positions[:, :2].copy(), indices), ValueError, "positions"),
    ("positions 1-D", lambda: scene.add_mesh(positions.ravel(), indices), ValueError, "positions"),
    ("positions a list", lambda: scene.add_mesh([[0, 0, 0]] * 3, indices), TypeError, "positions"),
    ("positions None", lambda: scene.add_mesh(None, indices), TypeError, "positions"),
    ("positions not contiguous", lambda: scene.add_mesh(np.asfortranarray(np.tile(positions, (2, 1))), indices), ValueError, "positions"),
    ("positions strided", lambda: scene.add_mesh(np.zeros((6, 3), np.float32)[::2], indices), ValueError, "positions"),
    ("NaN positions", lambda: scene.add_mesh(nan_positions, indices), facet.InputError, "positions"),
    ("infinite positions", lambda: scene.add_mesh(np.full((3, 3), np.inf, np.float32), indices), facet.InputError, "positions"),
    ("complex positions", lambda: scene.add_mesh(positions.astype(np.complex64), indices), TypeError, "positions"),
    ("float indices", lambda: scene.add_mesh(positions, indices.astype(np.float32)), TypeError, "indices"),
    ("indices (M, 2)", lambda: scene.add_mesh(positions, np.array([[0, 1]])), ValueError, "indices"),
    ("indices out of range", lambda: scene.add_mesh(positions, np.array([[0, 1, 3]])), facet.InputError, "indices"),
    ("negative indices", lambda: scene.add_mesh(positions, np.array([[0, -1, 2]])), ValueError, "indices"),
    ("indices not contiguous", lambda: scene.add_mesh(positions, np.array([[0, 9, 1, 9, 2, 9]])[:, ::2]), ValueError, "indices"),
    ("no triangles", lambda: scene.add_mesh(positions, np.zeros((0, 3), np.int32)), facet.InputError, "indices"),
    ("normals rows", lambda: scene.add_mesh(positions, indices, normals=np.zeros((2, 3), np.float32)), ValueError, "normals"),
    ("uvs shape", lambda: scene.add_mesh(positions, indices, uvs=np.zeros((3, 3), np.float32)), ValueError, "uvs"),
    ("colors dtype", lambda: scene.add_mesh(positions, indices, colors=np.zeros((3, 3), np.uint8)), TypeError, "colors"),
    ("material a string", lambda: scene.add_mesh(positions, indices, material="red"), TypeError, "material"),
    ("material out of range", lambda: scene.add_mesh(positions, indices, material=99), facet.InputError, "material"),
    ("transform shape", lambda: scene.add_mesh(positions, indices, transform=np.eye(3)), ValueError, "transform"),
    ("transform singular", lambda: scene.add_mesh(positions, indices, transform=np.diag([1.0, 0, 1, 1])), facet.InputError, "transform"),
    ("set_transform unknown object", lambda: scene.set_transform(42, np.eye(4)), facet.InputError, "object"),
    ("set_visible unknown object", lambda: scene.set_visible(-1, False), facet.InputError, "object"),
    ("texture dtype", lambda: scene.add_texture(np.zeros((4, 4, 3), np.int16)), TypeError, "image"),
    ("texture channels", lambda: scene.add_texture(np.zeros((4, 4, 5), np.uint8)), ValueError, "image"),
    ("material map_kd", lambda: scene.add_material(map_kd=7), facet.InputError, "map_kd"),
    ("material kd length", lambda: scene.add_material(kd=(1, 0)), TypeError, "kd"),
    ("light type", lambda: scene.add_light("area"), ValueError, "type"),
    ("light direction zero", lambda: scene.add_light("directional", direction=(0, 0, 0)), facet.InputError, "direction"),
    ("unknown AOV", lambda: renderer.render(scene, camera, aovs=("colour",)), ValueError, "colour"),
    ("aovs a string", lambda: renderer.render(scene, camera, aovs="color"), TypeError, "aovs"),
    ("unknown option", lambda: renderer.render(scene, camera, msa=4), TypeError, "msa"),
    ("msaa a string", lambda: renderer.render(scene, camera, msaa="4"), TypeError, "msaa"),
    ("msaa 3", lambda: renderer.render(scene, camera, msaa=3), facet.InputError, "msaa"),
    ("filter", lambda: renderer.render(scene, camera, filter="cubic"), facet.InputError, "filter"),
    ("camera not a camera", lambda: renderer.render(scene, "front"), TypeError, "camera"),
    ("cameras with None", lambda: renderer.render_many(scene, [camera, None]), TypeError, "camera"),
    ("look_at same point", lambda: facet.Camera.look_at((1, 1, 1), (1, 1, 1)), facet.InputError, "same point"),
    ("look_at up parallel", lambda: facet.Camera.look_at((0, 0, 0), (0, 5, 0)), facet.InputError, "up"),
    ("look_at position length", lambda: facet.Camera.look_at((0, 0), (0, 0, 1)), TypeError, "position"),
    ("look_at NaN target", lambda: facet.Camera.look_at((0, 0, 0), (0, float("nan"), 1)), ValueError, "target"),
    ("size 0", lambda: facet.Camera.look_at((0, 0, 3), (0, 0, 0), width=0), ValueError, "width"),
    ("near without far", lambda: facet.Camera.look_at((0, 0, 3), (0, 0, 0), near=0.1), ValueError, "near"),
    ("pose not a rotation", lambda: facet.Camera.from_pose(np.diag([2.0, 1, 1, 1])), facet.InputError, "pose"),
    ("pose shape", lambda: facet.Camera.from_pose(np.eye(3)), ValueError, "pose"),
    ("K skewed", lambda: facet.Camera.from_opencv(np.array([[30.0, 1, 15], [0, 30, 11], [0, 0, 1]]), R, t, 32, 24), facet.InputError, "K"),
    ("K negative focal", lambda: facet.Camera.from_opencv(np.diag([-30.0, 30, 1]), R, t, 32, 24), facet.InputError, "fx"),
    ("R not a rotation", lambda: facet.Camera.from_opencv(K, np.ones((3, 3)), t, 32, 24), facet.InputError, "R"),
    ("t length", lambda: facet.Camera.from_opencv(K, R, np.zeros(2), 32, 24), ValueError, "t"),
    ("load a folder", lambda: facet.Scene.load("/"), facet.InputError, "/"),
    ("load a number", lambda: facet.Scene.load(42), TypeError, "path"),
    ("write_png a float image", lambda: facet.write_png("x.png", np.zeros((4, 4), np.float32)), TypeError, "image"),
    ("load unknown limit", lambda: facet.Scene.load("x.obj", max_tris=4), TypeError, "max_tris"),
    ("load up_axis", lambda: facet.Scene.load("x.obj", up_axis="up"), facet.InputError, "up_axis"),
    ("renderer threads", lambda: facet.Renderer(threads=-2), ValueError, "threads"),
]

failures = []
for what, call, allowed, word in calls:
    try:
        call()
    except allowed as error:
        if word not in str(error):
            failures.append(f"{what}: {type(error).__name__} does not name {word!r}: {error}")
    except Exception as error:  # noqa: BLE001 - any other type is the failure being tested for
        failures.append(f"{what}: {type(error).__name__} instead of {allowed}: {error}")
    else:
        failures.append(f"{what}: no error")

# Read-only input arrays are fine: facet only reads (and copies) what it is given.
scene.add_mesh(readonly, indices)
print("\n".join(failures))
print(f"bad calls: {len(calls)} ({len(failures)} wrong)")
raise SystemExit(1 if failures else 0)
