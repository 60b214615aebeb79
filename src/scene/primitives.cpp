#include "scene/primitives.h"

#include <cmath>
#include <functional>
#include <glm/geometric.hpp>
#include <numbers>

#include "scene/mesh_builder.h"

namespace facet {
namespace {

struct SurfacePoint {
  glm::vec3 position, normal;
  glm::vec2 uv;
};

// A (rows+1)×(cols+1) vertex grid over a parametric surface, two triangles per cell, each
// wound so that its face normal agrees with the surface normal (counter-clockwise = front).
// Cells collapsed at a pole give zero-area triangles, which cover nothing.
MeshGeometry grid_surface(int rows, int cols, const std::function<SurfacePoint(int, int)>& at) {
  MeshGeometry mesh;
  for (int i = 0; i <= rows; ++i) {
    for (int j = 0; j <= cols; ++j) {
      SurfacePoint p = at(i, j);
      mesh.positions.push_back(p.position);
      mesh.normals.push_back(p.normal);
      mesh.uvs.push_back(p.uv);
    }
  }
  auto emit = [&](uint32_t a, uint32_t b, uint32_t c) {
    glm::vec3 face =
        glm::cross(mesh.positions[b] - mesh.positions[a], mesh.positions[c] - mesh.positions[a]);
    glm::vec3 normal = mesh.normals[a] + mesh.normals[b] + mesh.normals[c];
    if (glm::dot(face, normal) < 0.0f) std::swap(b, c);
    mesh.indices.insert(mesh.indices.end(), {a, b, c});
    mesh.triangle_material.push_back(0);
  };
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < cols; ++j) {
      uint32_t v00 = i * (cols + 1) + j, v01 = v00 + 1, v10 = v00 + cols + 1, v11 = v10 + 1;
      emit(v00, v10, v11);
      emit(v00, v11, v01);
    }
  }
  finish_mesh(mesh);
  return mesh;
}

constexpr float kPi = std::numbers::pi_v<float>;

}  // namespace

MeshGeometry make_plane(glm::vec2 size, glm::vec2 uv_scale) {
  // u runs along +X, v along -Z, so the texture reads upright seen from +Z looking down -Z.
  return grid_surface(1, 1, [&](int i, int j) {
    float s = float(j), t = float(i);
    return SurfacePoint{{(s - 0.5f) * size.x, 0.0f, (0.5f - t) * size.y},
                        {0.0f, 1.0f, 0.0f},
                        {s * uv_scale.x, t * uv_scale.y}};
  });
}

MeshGeometry make_cube(glm::vec3 size) {
  MeshGeometry cube;
  // Each face: its normal and two in-plane axes (u, v) with cross(u, v) = normal.
  const glm::vec3 faces[6][3] = {
      {{1, 0, 0}, {0, 0, -1}, {0, 1, 0}}, {{-1, 0, 0}, {0, 0, 1}, {0, 1, 0}},
      {{0, 1, 0}, {1, 0, 0}, {0, 0, -1}}, {{0, -1, 0}, {1, 0, 0}, {0, 0, 1}},
      {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}},  {{0, 0, -1}, {-1, 0, 0}, {0, 1, 0}},
  };
  for (const auto& face : faces) {
    MeshGeometry quad = grid_surface(1, 1, [&](int i, int j) {
      glm::vec3 p = 0.5f * (face[0] + (2.0f * j - 1.0f) * face[1] + (2.0f * i - 1.0f) * face[2]);
      return SurfacePoint{p * size, face[0], {float(j), float(i)}};
    });
    uint32_t base = uint32_t(cube.positions.size());
    cube.positions.insert(cube.positions.end(), quad.positions.begin(), quad.positions.end());
    cube.normals.insert(cube.normals.end(), quad.normals.begin(), quad.normals.end());
    cube.uvs.insert(cube.uvs.end(), quad.uvs.begin(), quad.uvs.end());
    for (uint32_t index : quad.indices) cube.indices.push_back(base + index);
    cube.triangle_material.insert(cube.triangle_material.end(), quad.triangle_material.begin(),
                                  quad.triangle_material.end());
  }
  finish_mesh(cube);
  return cube;
}

MeshGeometry make_sphere(float radius, int segments, int rings) {
  return grid_surface(rings, segments, [&](int i, int j) {
    float theta = kPi * float(i) / float(rings);  // 0 at the north pole
    float phi = 2.0f * kPi * float(j) / float(segments);
    glm::vec3 n{std::sin(theta) * std::cos(phi), std::cos(theta), -std::sin(theta) * std::sin(phi)};
    return SurfacePoint{
        radius * n, n, {float(j) / float(segments), 1.0f - float(i) / float(rings)}};
  });
}

MeshGeometry make_torus(float radius, float tube, int segments, int rings) {
  return grid_surface(rings, segments, [&](int i, int j) {
    float u = 2.0f * kPi * float(j) / float(segments);  // around the main ring
    float v = 2.0f * kPi * float(i) / float(rings);     // around the tube
    glm::vec3 n{std::cos(v) * std::cos(u), std::sin(v), -std::cos(v) * std::sin(u)};
    glm::vec3 centre{radius * std::cos(u), 0.0f, -radius * std::sin(u)};
    return SurfacePoint{
        centre + tube * n, n, {float(j) / float(segments), float(i) / float(rings)}};
  });
}

Texture make_checker_texture() {
  Texture texture;
  texture.path = "checker";
  TextureLevel base;
  base.width = base.height = kCheckerSquares * kCheckerSquareTexels;
  base.texels.resize(size_t(base.width) * base.height);
  for (int j = 0; j < base.height; ++j) {
    for (int i = 0; i < base.width; ++i) {
      bool bright = ((i / kCheckerSquareTexels) + (j / kCheckerSquareTexels)) % 2 == 0;
      float value = bright ? 1.0f : kCheckerDark;
      base.texels[size_t(j) * base.width + i] = glm::vec4(value, value, value, 1.0f);
    }
  }
  texture.levels.push_back(std::move(base));
  build_mip_chain(texture);
  return texture;
}

}  // namespace facet
