// A model file's data as it is, whatever its format (OBJ+MTL, PLY, STL): positions, uvs, normals
// and colours, and triangles of index triples into them, for scene/mesh_builder.cpp to turn into
// render meshes. Each loader fills what its format has and leaves the rest empty.
#pragma once

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <string>
#include <vector>

namespace facet {

// An MTL material (OBJ's); PLY and STL have none.
struct ObjMaterial {
  std::string name;
  glm::vec3 kd{0.8f}, ks{0.0f}, ke{0.0f};  // SPEC §3 defaults for keys the MTL leaves out
  float ns = 1.0f;
  float d = 1.0f;
  // Image paths, already resolved against the MTL's folder ("" when absent).
  std::string map_kd, map_ks, map_ke, map_d, map_bump;
  float bump_multiplier = 1.0f;  // -bm
};

// One triangle corner: 0-based indices into MeshFile's arrays; -1 where the face gives none
// (or gave one out of range, which was warned about).
struct MeshCorner {
  int position = -1;
  int uv = -1;
  int normal = -1;
};

struct MeshFile {
  std::vector<glm::vec3> positions;
  // Linear RGB per position (PLY vertex colours, 8-bit ones decoded from sRGB); empty when the
  // file has none. They multiply the material's diffuse colour.
  std::vector<glm::vec3> colors;
  std::vector<glm::vec2> uvs;  // a third vt component is ignored
  std::vector<glm::vec3> normals;
  std::vector<MeshCorner> corners;     // 3 per triangle, counter-clockwise = front
  std::vector<int> triangle_material;  // per triangle: index into materials, -1 = default
  std::vector<ObjMaterial> materials;
  std::vector<std::string> material_libraries;  // OBJ: the MTL files read, in order
  int object_count = 0;  // OBJ `o` statements (at least 1 when there are faces)
  int group_count = 0;   // OBJ `g` statements
};

}  // namespace facet
