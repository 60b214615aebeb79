// The scene as every stage reads it: geometry in object space with its model matrix, materials,
// textures decoded to linear float, lights, camera and options. Built by scene_loader.cpp (from
// JSON or a bare model), primitives.cpp and demo.cpp; never changed while a frame renders.
#pragma once

#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>
#include <memory>
#include <string>
#include <vector>

#include "core/hd.h"
#include "facet/facet.h"

namespace facet {

// One mip level in linear float RGBA, rows bottom first, so texel (i, j) has its centre at
// ((i+0.5)/width, (j+0.5)/height) in UV space (SPEC §4: UV (0,0) is the image's bottom left).
struct TextureLevel {
  int width = 0;
  int height = 0;
  std::vector<glm::vec4> texels;
};

// A texture with its full mip chain (levels[0] is the image). Colour maps (map_Kd/Ks/Ke) were
// sRGB-decoded on load; data maps (map_d, normals) were not.
struct Texture {
  std::string path;  // "checker" for the generated one
  std::vector<TextureLevel> levels;
  bool has_alpha = false;  // the image had an alpha channel
  int width() const { return levels[0].width; }
  int height() const { return levels[0].height; }
};

// Builds levels 1.. from levels[0]: each level halves (floor, at least 1) with a 2×2 box in
// linear space; at an odd size the last row/column joins the box next to it (SPEC §4).
void build_mip_chain(Texture& texture);

// Material parameters of SPEC §5; texture fields index SceneData::textures, -1 for none.
struct Material {
  glm::vec3 kd{0.8f}, ks{0.0f}, ke{0.0f};
  float ns = 1.0f;
  float d = 1.0f;
  int map_kd = -1, map_ks = -1, map_ke = -1, map_d = -1, map_normal = -1;
  bool alpha_test = false;
  float bump_multiplier = 1.0f;  // MTL -bm: scales the normal map's tangent-plane components

  // SPEC §4: a material with map_d, d < 1 or alpha_test is cut where its alpha < 0.5.
  FACET_HD bool alpha_tested() const { return map_d >= 0 || d < 1.0f || alpha_test; }
};

// Triangle geometry in object space. Vertices are unique (position, normal, uv) corners;
// every vertex has a normal and a uv (0,0 when the file has none).
struct MeshGeometry {
  std::vector<glm::vec3> positions;
  std::vector<glm::vec3> normals;
  std::vector<glm::vec2> uvs;
  // Linear RGB per vertex, multiplying the material's diffuse colour (PLY vertex colours);
  // empty when the file has none.
  std::vector<glm::vec3> colors;
  // Per-vertex tangent (direction of increasing u) and, in w, the handedness ±1 of the
  // bitangent B = w · cross(N, T) (direction of increasing v): the frame of normal maps.
  std::vector<glm::vec4> tangents;
  std::vector<uint32_t> indices;            // 3 per triangle, counter-clockwise = front
  std::vector<uint32_t> triangle_material;  // per triangle: slot in Object::materials
  glm::vec3 bounds_min{0.0f}, bounds_max{0.0f};
};

struct Object {
  std::shared_ptr<const MeshGeometry> geometry;  // shared by objects instancing one file
  glm::mat4 model{1.0f};                         // T · Rz · Ry · Rx · S (SPEC §3)
  std::vector<int> materials;                    // slot -> SceneData::materials
  // Hidden objects (Scene::set_visible) are left out of every pass, shadows included, and out
  // of the bounds; they keep their index, which is their object id (Aov::kObjectId).
  bool visible = true;
};

enum class LightType { kPoint, kSpot, kDirectional };
template <>
struct EnumNames<LightType> {
  static constexpr std::array<std::string_view, 3> kNames = {"point", "spot", "directional"};
};

struct Light {
  LightType type = LightType::kPoint;
  glm::vec3 position{0.0f};
  glm::vec3 direction{0.0f, -1.0f, 0.0f};  // normalised; the way the light travels
  glm::vec3 color{1.0f};
  float power = 0.0f;                        // point and spot: flux of the (uncut) point light
  float irradiance = 0.0f;                   // directional
  float cos_inner = 1.0f, cos_outer = 1.0f;  // spot: cosines of the half-angles
};

class SceneData {
 public:
  Camera camera;
  RenderOptions options;
  glm::vec3 ambient{0.0f};
  std::vector<Light> lights;
  std::vector<Object> objects;
  std::vector<Material> materials;
  std::vector<Texture> textures;
  Limits limits;                         // the limits it was loaded under; frames obey them too
  std::vector<std::string> warnings;     // everything the loaders warned about
  std::string source;                    // the scene file or model it came from, for messages
  std::vector<std::string> input_files;  // every file the load read: scene, models, MTL, images
  int mesh_files = 0;                    // distinct model files loaded
  int default_material = -1;  // Scene::add_mesh's for meshes given none, made on first use

  uint64_t triangle_count() const;
  bool has_vertex_colors() const;  // some object's mesh has them
  bool has_normal_maps() const;    // some material has one
  // World-space bounding box of every object.
  void world_bounds(glm::vec3& lo, glm::vec3& hi) const;
};

}  // namespace facet
