"""facet: a software rasterizer, from Python.

Load a model or a scene file, or build one from numpy arrays; make cameras from a look-at, an
OpenGL pose or OpenCV's K and [R|t]; render colour, depth, normals and ids as numpy arrays —
no OpenGL context, no display, no GPU. SPEC §10 of the facet project is the contract.

    import facet
    scene = facet.Scene.load("bunny.obj")
    camera = facet.Camera.look_at((0, 0.1, 0.4), (0, 0.1, 0), width=512, height=512)
    out = facet.Renderer().render(scene, camera, aovs=("color", "depth", "object_id"))
    out["color"]  # (512, 512, 4) uint8
"""

from ._facet import (
    Camera,
    InputError,
    LimitError,
    Renderer,
    Scene,
    __version__,
    simd_target,
    write_png,
)

__all__ = [
    "Camera",
    "InputError",
    "LimitError",
    "Renderer",
    "Scene",
    "__version__",
    "simd_target",
    "write_png",
]
