// The generated primitives of SPEC §3, all in object space with outward normals, counter-clockwise
// front faces and one material slot (0): plane (XZ, +Y up), cube, sphere, torus. And the
// generated "checker" texture.
#pragma once

#include "scene/scene.h"

namespace facet {

MeshGeometry make_plane(glm::vec2 size, glm::vec2 uv_scale);
MeshGeometry make_cube(glm::vec3 size);
MeshGeometry make_sphere(float radius, int segments, int rings);
MeshGeometry make_torus(float radius, float tube, int segments, int rings);

// An 8×8 checkerboard of 32×32-texel squares, linear values 1.0 and kCheckerDark; the square
// at the UV origin (bottom left) is bright.
constexpr int kCheckerSquares = 8;
constexpr int kCheckerSquareTexels = 32;
constexpr float kCheckerDark = 0.2f;
Texture make_checker_texture();

}  // namespace facet
