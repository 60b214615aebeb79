// Building and editing a Scene in code (SPEC §10): meshes, textures, materials and lights from
// arrays, checked as strictly as the loaders check files, then moved, hidden and relit between
// frames. A mesh from arrays goes through build_mesh as a model file's does, so a cube built
// here renders exactly as the same cube read from an OBJ.
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>
#include <string>

#include "core/srgb.h"
#include "facet/facet.h"
#include "io/mesh_file.h"
#include "scene/mesh_builder.h"
#include "scene/scene.h"
#include "scene/scene_loader.h"

namespace facet {
namespace {

std::string number(size_t n) {
  return std::to_string(n);
}

// Every value finite, else InputError naming the array and the row.
void check_finite(const float* values, size_t rows, int columns, const char* what) {
  for (size_t i = 0; i < rows * size_t(columns); ++i)
    if (!std::isfinite(values[i]))
      throw InputError(std::string(what) + ": row " + number(i / size_t(columns)) +
                       " is not finite");
}

glm::mat4 model_matrix(const Mat4d& m, const char* what) {
  glm::mat4 model;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) {
      if (!std::isfinite(m[r * 4 + c])) throw InputError(std::string(what) + " must be finite");
      model[c][r] = float(m[r * 4 + c]);  // glm is column-major
    }
  if (m[12] != 0 || m[13] != 0 || m[14] != 0 || m[15] != 1)
    throw InputError(std::string(what) + ": the last row must be 0 0 0 1 (an affine transform)");
  if (glm::determinant(glm::mat3(model)) == 0.0f)
    throw InputError(std::string(what) + " is singular: it flattens the mesh");
  return model;
}

glm::vec3 finite_vec3(const Vec3& v, const char* what) {
  for (float x : v)
    if (!std::isfinite(x)) throw InputError(std::string(what) + " must be finite");
  return {v[0], v[1], v[2]};
}

}  // namespace

Scene::Scene(const Limits& limits) : data_(std::make_unique<SceneData>()) {
  data_->limits = limits;
}

int Scene::add_texture(const TextureArrays& t) {
  if ((t.pixels8 == nullptr) == (t.pixels_float == nullptr))
    throw InputError("texture: give exactly one of 8-bit and float pixels");
  if (t.channels < 1 || t.channels > 4)
    throw InputError("texture: channels must be 1, 2, 3 or 4, not " + std::to_string(t.channels));
  const Limits& limits = data_->limits;
  if (t.width < 1 || t.height < 1 || t.width > limits.max_texture_dimension ||
      t.height > limits.max_texture_dimension)
    throw LimitError("texture: " + std::to_string(t.width) + "×" + std::to_string(t.height) +
                     " is outside 1.." + std::to_string(limits.max_texture_dimension));
  uint64_t stored = 0;  // float RGBA, and a third more for the mips
  for (const Texture& texture : data_->textures)
    for (const TextureLevel& level : texture.levels) stored += level.texels.size() * 16;
  const uint64_t bytes = uint64_t(t.width) * uint64_t(t.height) * 16 * 4 / 3;
  if (stored + bytes > limits.max_texture_bytes_total)
    throw LimitError("texture: decoded textures would exceed the limit of " +
                     std::to_string(limits.max_texture_bytes_total) + " bytes");
  const size_t values = size_t(t.width) * t.height * t.channels;
  if (t.pixels_float) check_finite(t.pixels_float, values, 1, "texture");

  Texture texture;
  texture.path = "texture " + std::to_string(data_->textures.size());
  texture.has_alpha = t.channels == 2 || t.channels == 4;
  TextureLevel base;
  base.width = t.width;
  base.height = t.height;
  base.texels.resize(size_t(t.width) * t.height);
  auto value = [&](size_t i, bool colour) {
    const double v = t.pixels8 ? t.pixels8[i] / 255.0 : double(t.pixels_float[i]);
    // The 8-bit codes decode through the same table as image files.
    if (colour && t.srgb)
      return t.pixels8 ? srgb_code_to_linear(t.pixels8[i]) : float(srgb_to_linear(v));
    return float(v);
  };
  for (int y = 0; y < t.height; ++y)
    for (int x = 0; x < t.width; ++x) {
      // Rows come top first; a texture's rows are bottom first (SPEC §4: UV (0,0) bottom left).
      const size_t i = (size_t(t.height - 1 - y) * t.width + x) * t.channels;
      glm::vec4& texel = base.texels[size_t(y) * t.width + x];
      if (t.channels <= 2) {
        texel = glm::vec4(glm::vec3(value(i, true)), t.channels == 2 ? value(i + 1, false) : 1.0f);
      } else {
        texel = glm::vec4(value(i, true), value(i + 1, true), value(i + 2, true),
                          t.channels == 4 ? value(i + 3, false) : 1.0f);
      }
    }
  texture.levels.push_back(std::move(base));
  build_mip_chain(texture);
  data_->textures.push_back(std::move(texture));
  return int(data_->textures.size()) - 1;
}

int Scene::add_material(const MaterialParams& p) {
  Material m;
  m.kd = finite_vec3(p.kd, "material kd");
  m.ks = finite_vec3(p.ks, "material ks");
  m.ke = finite_vec3(p.ke, "material ke");
  if (!(p.ns >= 0 && std::isfinite(p.ns))) throw InputError("material ns must be finite and >= 0");
  if (!(p.d >= 0 && p.d <= 1)) throw InputError("material d must be in [0, 1]");
  m.ns = p.ns;
  m.d = p.d;
  const int textures = int(data_->textures.size());
  for (auto [id, field, name] : {std::tuple{p.map_kd, &m.map_kd, "map_kd"},
                                 {p.map_ks, &m.map_ks, "map_ks"},
                                 {p.map_ke, &m.map_ke, "map_ke"},
                                 {p.map_d, &m.map_d, "map_d"},
                                 {p.map_normal, &m.map_normal, "map_normal"}}) {
    if (id < -1 || id >= textures)
      throw InputError(std::string("material ") + name + ": no texture " + std::to_string(id) +
                       " (the scene has " + std::to_string(textures) + ")");
    *field = id;
  }
  m.alpha_test = p.alpha_test;
  data_->materials.push_back(m);
  return int(data_->materials.size()) - 1;
}

int Scene::add_mesh(const MeshArrays& a, int material, const Mat4d& transform) {
  if (!a.positions || a.vertex_count == 0) throw InputError("positions: the mesh has no vertices");
  if (!a.indices || a.triangle_count == 0) throw InputError("indices: the mesh has no triangles");
  if (a.vertex_count > 0xFFFFFFFFu) throw LimitError("positions: more than 2^32 - 1 vertices");
  check_triangle_limit(data_->triangle_count() + a.triangle_count, "", data_->limits);
  if (material < -1 || material >= int(data_->materials.size()))
    throw InputError("material: no material " + std::to_string(material) + " (the scene has " +
                     std::to_string(data_->materials.size()) + ")");
  check_finite(a.positions, a.vertex_count, 3, "positions");
  if (a.normals) check_finite(a.normals, a.vertex_count, 3, "normals");
  if (a.uvs) check_finite(a.uvs, a.vertex_count, 2, "uvs");
  if (a.colors) check_finite(a.colors, a.vertex_count, 3, "colors");
  const glm::mat4 model = model_matrix(transform, "transform");

  // The arrays as a model file's data: one position, normal, uv and colour per vertex, each
  // corner naming its vertex for all of them.
  MeshFile file;
  const size_t n = a.vertex_count;
  file.positions.resize(n);
  for (size_t v = 0; v < n; ++v)
    file.positions[v] = {a.positions[v * 3], a.positions[v * 3 + 1], a.positions[v * 3 + 2]};
  if (a.normals) {
    file.normals.resize(n);
    for (size_t v = 0; v < n; ++v)
      file.normals[v] = {a.normals[v * 3], a.normals[v * 3 + 1], a.normals[v * 3 + 2]};
  }
  if (a.uvs) {
    file.uvs.resize(n);
    for (size_t v = 0; v < n; ++v) file.uvs[v] = {a.uvs[v * 2], a.uvs[v * 2 + 1]};
  }
  if (a.colors) {
    file.colors.resize(n);
    for (size_t v = 0; v < n; ++v)
      file.colors[v] = {a.colors[v * 3], a.colors[v * 3 + 1], a.colors[v * 3 + 2]};
  }
  file.corners.resize(a.triangle_count * 3);
  for (size_t i = 0; i < a.triangle_count * 3; ++i) {
    const uint32_t v = a.indices[i];
    if (v >= n)
      throw InputError("indices: triangle " + number(i / 3) + " uses vertex " + number(v) +
                       ", but there are " + number(n) + " vertices");
    file.corners[i] = {int(v), a.uvs ? int(v) : -1, a.normals ? int(v) : -1};
  }
  file.object_count = 1;

  Object object;
  object.geometry = std::make_shared<const MeshGeometry>(build_mesh(file, NormalsMode::kFile));
  object.model = model;
  if (material < 0) {
    // Meshes given no material share one with SPEC §3's defaults, made when first needed.
    if (data_->default_material < 0) {
      data_->materials.push_back(Material{});
      data_->default_material = int(data_->materials.size()) - 1;
    }
    material = data_->default_material;
  }
  object.materials = {material};
  data_->objects.push_back(std::move(object));
  return int(data_->objects.size()) - 1;
}

namespace {

Light light_from(const LightParams& p) {
  Light light;
  light.color = finite_vec3(p.color, "light color");
  auto direction = [&] {
    const glm::vec3 d = finite_vec3(p.direction, "light direction");
    if (glm::length(d) == 0.0f) throw InputError("light direction must not be zero");
    return glm::normalize(d);
  };
  switch (p.kind) {
    case LightKind::kPoint:
    case LightKind::kSpot:
      light.type = p.kind == LightKind::kPoint ? LightType::kPoint : LightType::kSpot;
      light.position = finite_vec3(p.position, "light position");
      if (!(p.power >= 0 && std::isfinite(p.power)))
        throw InputError("light power must be finite and >= 0");
      light.power = p.power;
      if (p.kind == LightKind::kSpot) {
        light.direction = direction();
        if (!(p.inner_angle >= 0 && p.inner_angle <= p.outer_angle && p.outer_angle <= 90))
          throw InputError("spot angles must satisfy 0 <= inner_angle <= outer_angle <= 90");
        light.cos_inner = std::cos(glm::radians(p.inner_angle));
        light.cos_outer = std::cos(glm::radians(p.outer_angle));
      }
      break;
    case LightKind::kDirectional:
      light.type = LightType::kDirectional;
      light.direction = direction();
      if (!(p.irradiance >= 0 && std::isfinite(p.irradiance)))
        throw InputError("light irradiance must be finite and >= 0");
      light.irradiance = p.irradiance;
      break;
  }
  return light;
}

template <typename List>
void check_index(int index, const List& list, const char* what) {
  if (index < 0 || size_t(index) >= list.size())
    throw InputError(std::string(what) + " " + std::to_string(index) +
                     " does not exist (there are " + std::to_string(list.size()) + ")");
}

}  // namespace

int Scene::add_light(const LightParams& light) {
  data_->lights.push_back(light_from(light));
  return int(data_->lights.size()) - 1;
}

void Scene::set_light(int light, const LightParams& params) {
  check_index(light, data_->lights, "light");
  data_->lights[size_t(light)] = light_from(params);
}

void Scene::set_transform(int object, const Mat4d& transform) {
  check_index(object, data_->objects, "object");
  data_->objects[size_t(object)].model = model_matrix(transform, "transform");
}

Mat4d Scene::transform(int object) const {
  check_index(object, data_->objects, "object");
  const glm::mat4& m = data_->objects[size_t(object)].model;
  Mat4d out;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) out[r * 4 + c] = m[c][r];
  return out;
}

void Scene::set_visible(int object, bool visible) {
  check_index(object, data_->objects, "object");
  data_->objects[size_t(object)].visible = visible;
}

bool Scene::visible(int object) const {
  check_index(object, data_->objects, "object");
  return data_->objects[size_t(object)].visible;
}

int Scene::object_count() const {
  return int(data_->objects.size());
}
int Scene::light_count() const {
  return int(data_->lights.size());
}
int Scene::material_count() const {
  return int(data_->materials.size());
}

}  // namespace facet
