#include "scene/scene_loader.h"

#include <fmt/core.h>

#include <cmath>
#include <filesystem>
#include <glm/gtc/matrix_transform.hpp>
#include <set>

#include "core/vec3_conversion.h"
#include "io/image_io.h"
#include "scene/framing.h"
#include "scene/json_reader.h"
#include "scene/option_ranges.h"
#include "scene/primitives.h"

namespace facet {
namespace {

using Kind = JsonNode::Kind;

// A key as messages name it. (Not "\"" + std::string(key) + ...: GCC 12 warns of an overlapping
// memcpy in the insert that operator+ makes of it, a false -Wrestrict.)
std::string quoted_key(std::string_view key) {
  return fmt::format("\"{}\"", key);
}

// Reads typed values out of one scene file's JSON tree; every complaint names the file and the
// line of the offending key.
class SceneFileReader {
 public:
  explicit SceneFileReader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const JsonNode& node, const std::string& message) const {
    throw InputError(file_, node.line, message);
  }

  void expect_kind(const JsonNode& node, Kind kind, const std::string& what) const {
    if (node.kind != kind)
      fail(node, what + " must be " + json_kind_name(kind) + ", not " + json_kind_name(node.kind));
  }

  // Checks that `object` is an object with no keys outside `allowed` (SPEC §3: unknown keys
  // are an error, never ignored).
  void expect_keys(const JsonNode& object, const std::string& what,
                   std::initializer_list<const char*> allowed) const {
    expect_kind(object, Kind::kObject, what);
    for (const auto& [key, value] : object.members) {
      bool known = false;
      for (const char* name : allowed) known = known || key == name;
      if (!known) fail(value, "unknown key \"" + key + "\" in " + what);
    }
  }

  static const JsonNode* find(const JsonNode& object, const char* key) {
    for (const auto& [name, value] : object.members)
      if (name == key) return &value;
    return nullptr;
  }

  double number(const JsonNode& node, const std::string& what) const {
    expect_kind(node, Kind::kNumber, quoted_key(what));
    if (!kFinite.contains(node.number)) fail(node, NamedRange{what.c_str(), kFinite}.complaint());
    return node.number;
  }

  // The number at key `value.name` as a T (float or int) in value.range, or `fallback` where
  // there is none. Checked again as stored: a double just inside an open bound may round onto it.
  template <typename T>
  T ranged(const JsonNode& object, const NamedRange& value, T fallback) const {
    const JsonNode* node = find(object, value.name);
    if (!node) return fallback;
    expect_kind(*node, Kind::kNumber, quoted_key(value.name));
    const double number = node->number;
    if (!value.range.contains(number) || !value.range.contains(T(number)))
      fail(*node, value.complaint());
    return T(number);
  }

  glm::vec3 vec3(const JsonNode& node, const char* key) const {
    expect_kind(node, Kind::kArray, quoted_key(key));
    if (node.items.size() != 3) fail(node, quoted_key(key) + " must have 3 numbers");
    return {float(number(node.items[0], key)), float(number(node.items[1], key)),
            float(number(node.items[2], key))};
  }
  glm::vec3 vec3(const JsonNode& object, const char* key, glm::vec3 fallback) const {
    const JsonNode* node = find(object, key);
    return node ? vec3(*node, key) : fallback;
  }
  glm::vec2 vec2(const JsonNode& object, const char* key, glm::vec2 fallback) const {
    const JsonNode* node = find(object, key);
    if (!node) return fallback;
    expect_kind(*node, Kind::kArray, quoted_key(key));
    if (node->items.size() != 2) fail(*node, quoted_key(key) + " must have 2 numbers");
    return {float(number(node->items[0], key)), float(number(node->items[1], key))};
  }
  // A number (uniform) or [x, y, z].
  glm::vec3 scale3(const JsonNode& object, const char* key, glm::vec3 fallback) const {
    const JsonNode* node = find(object, key);
    if (!node) return fallback;
    if (node->kind == Kind::kNumber) return glm::vec3(float(number(*node, key)));
    if (node->kind != Kind::kArray)
      fail(*node, quoted_key(key) + " must be a number or an array of 3 numbers");
    return vec3(*node, key);
  }

  std::string string(const JsonNode& object, const char* key, const std::string& fallback) const {
    const JsonNode* node = find(object, key);
    if (!node) return fallback;
    expect_kind(*node, Kind::kString, quoted_key(key));
    return node->string;
  }

  template <typename Enum>
  Enum choice(const JsonNode& object, const char* key, Enum fallback) const {
    const JsonNode* node = find(object, key);
    if (!node) return fallback;
    expect_kind(*node, Kind::kString, quoted_key(key));
    return parse_enum<Enum>(node->string, quoted_key(key), file_, node->line);
  }

  bool boolean(const JsonNode& object, const char* key, bool fallback) const {
    const JsonNode* node = find(object, key);
    if (!node) return fallback;
    expect_kind(*node, Kind::kBool, quoted_key(key));
    return node->boolean;
  }

  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

// The ranges of the values that are not render options (lights, materials, primitives).
constexpr ValueRange kNonNegative{ValueRange::kClosed, 0, 1e30};
constexpr ValueRange kSpotAngle{ValueRange::kClosed, 0, 90};
constexpr ValueRange kGridSize{ValueRange::kIntegers, 3, 4096};

void read_camera(const SceneFileReader& r, const JsonNode& node, Camera& camera,
                 Diagnostics& diagnostics) {
  r.expect_keys(
      node, "\"camera\"",
      {"position", "look_at", "up", "projection", "fov_y", "ortho_height", "near", "far"});
  camera.position = to_vec3_array(r.vec3(node, "position", to_glm_vec3(camera.position)));
  camera.look_at = to_vec3_array(r.vec3(node, "look_at", to_glm_vec3(camera.look_at)));
  camera.up = to_vec3_array(r.vec3(node, "up", to_glm_vec3(camera.up)));
  camera.projection = r.choice(node, "projection", camera.projection);
  camera.fov_y_degrees = r.ranged(node, kFovY, camera.fov_y_degrees);
  camera.ortho_height = r.ranged(node, kOrthoHeight, camera.ortho_height);
  camera.near_plane = r.ranged(node, kNearPlane, camera.near_plane);
  camera.far_plane = r.ranged(node, kFarPlane, camera.far_plane);
  if (const auto error = camera_error(camera)) r.fail(node, *error);
  if (const auto warning = fix_parallel_up(camera)) diagnostics.warn(r.file(), node.line, *warning);
}

void read_image(const SceneFileReader& r, const JsonNode& node, RenderOptions& options,
                const Limits& limits) {
  r.expect_keys(node, "\"image\"", {"width", "height", "background"});
  options.width = r.ranged(node, image_width_range(limits), options.width);
  options.height = r.ranged(node, image_height_range(limits), options.height);
  const JsonNode* background = SceneFileReader::find(node, "background");
  if (background && background->kind == Kind::kString) {
    if (background->string != "transparent")
      r.fail(*background, "\"background\" must be [r, g, b] or \"transparent\", not \"" +
                              background->string + "\"");
    options.transparent_background = true;
  } else {
    options.background = to_vec3_array(r.vec3(node, "background", glm::vec3(0.0f)));
  }
}

void read_render(const SceneFileReader& r, const JsonNode& node, RenderOptions& options,
                 const Limits& limits) {
  r.expect_keys(node, "\"render\"",
                {"msaa", "ssaa", "filter", "anisotropy", "shadows", "shadow_map_size", "cull",
                 "backend", "threads", "exposure"});
  options.msaa = r.ranged(node, kMsaa, options.msaa);
  options.ssaa = r.ranged(node, ssaa_range(limits), options.ssaa);
  if (const auto error = sample_count_error(options.msaa, options.ssaa, limits))
    r.fail(node, *error);
  options.filter = r.choice(node, "filter", options.filter);
  options.anisotropy = r.ranged(node, kAnisotropy, options.anisotropy);
  options.shadows = r.choice(node, "shadows", options.shadows);
  options.shadow_map_size = r.ranged(node, kShadowMapSize, options.shadow_map_size);
  options.cull = r.choice(node, "cull", options.cull);
  options.backend = r.choice(node, "backend", options.backend);
  if (options.backend == Backend::kCuda)
    r.fail(*SceneFileReader::find(node, "backend"),
           "the CUDA backend is not compiled into this build of facet");
  options.threads = r.ranged(node, kThreads, options.threads);
  options.exposure = r.ranged(node, kExposure, options.exposure);
}

Light read_light(const SceneFileReader& r, const JsonNode& node) {
  r.expect_kind(node, Kind::kObject, "a light");
  Light light;
  light.type = r.choice(node, "type", LightType::kPoint);
  if (!SceneFileReader::find(node, "type")) r.fail(node, "a light needs a \"type\"");
  light.color = r.vec3(node, "color", glm::vec3(1.0f));
  auto direction = [&](const char* key) {
    glm::vec3 d = r.vec3(node, key, glm::vec3(0.0f, -1.0f, 0.0f));
    if (glm::length(d) == 0.0f) r.fail(node, "light \"direction\" must not be zero");
    return glm::normalize(d);
  };
  switch (light.type) {
    case LightType::kPoint:
      r.expect_keys(node, "a point light", {"type", "position", "color", "power"});
      light.position = r.vec3(node, "position", glm::vec3(0.0f));
      light.power = r.ranged(node, {"power", kNonNegative}, 100.0f);
      break;
    case LightType::kSpot: {
      r.expect_keys(
          node, "a spot light",
          {"type", "position", "direction", "color", "power", "inner_angle", "outer_angle"});
      light.position = r.vec3(node, "position", glm::vec3(0.0f));
      light.direction = direction("direction");
      light.power = r.ranged(node, {"power", kNonNegative}, 100.0f);
      float inner = r.ranged(node, {"inner_angle", kSpotAngle}, 20.0f);
      float outer = r.ranged(node, {"outer_angle", kSpotAngle}, 30.0f);
      if (outer < inner) r.fail(node, "spot \"outer_angle\" must not be less than \"inner_angle\"");
      light.cos_inner = std::cos(glm::radians(inner));
      light.cos_outer = std::cos(glm::radians(outer));
      break;
    }
    case LightType::kDirectional:
      r.expect_keys(node, "a directional light", {"type", "direction", "color", "irradiance"});
      light.direction = direction("direction");
      light.irradiance = r.ranged(node, {"irradiance", kNonNegative}, 1.0f);
      break;
  }
  return light;
}

// The scene keys of a "material" block, applied over `material` (SPEC §3: on a mesh, the keys
// given replace those keys in every material of the mesh).
void apply_material_overrides(const SceneFileReader& r, const JsonNode& node,
                              const std::string& folder, SceneBuilder& builder,
                              Material& material) {
  auto path = [&](const char* key) {
    std::string value = r.string(node, key, "");
    if (value == "checker") return value;
    return path_beside(folder, value);
  };
  auto map = [&](const char* key, bool srgb, int& slot) {
    if (SceneFileReader::find(node, key)) slot = builder.texture(path(key), srgb);
  };
  material.kd = r.vec3(node, "kd", material.kd);
  material.ks = r.vec3(node, "ks", material.ks);
  material.ke = r.vec3(node, "ke", material.ke);
  material.ns = r.ranged(node, {"ns", {ValueRange::kClosed, 0, 1e6}}, material.ns);
  map("map_kd", true, material.map_kd);
  map("map_ks", true, material.map_ks);
  map("map_ke", true, material.map_ke);
  map("map_normal", false, material.map_normal);
  map("map_d", false, material.map_d);
  material.alpha_test = r.boolean(node, "alpha_test", material.alpha_test);
}

glm::mat4 model_matrix(glm::vec3 translate, glm::vec3 rotate_degrees, glm::vec3 scale) {
  // M = T · Rz · Ry · Rx · S: scale first, then rotate about X, Y, Z, then translate.
  glm::mat4 m = glm::translate(glm::mat4(1.0f), translate);
  m = glm::rotate(m, glm::radians(rotate_degrees.z), glm::vec3(0, 0, 1));
  m = glm::rotate(m, glm::radians(rotate_degrees.y), glm::vec3(0, 1, 0));
  m = glm::rotate(m, glm::radians(rotate_degrees.x), glm::vec3(1, 0, 0));
  return glm::scale(m, scale);
}

// `scene_triangles`: the triangles of the objects before this one (a running total: summing
// them again per object would make a scene of n objects cost n²).
void read_object(const SceneFileReader& r, const JsonNode& node, const std::string& folder,
                 SceneBuilder& builder, uint64_t scene_triangles, SceneData& scene) {
  r.expect_keys(node, "an object",
                {"mesh", "primitive", "translate", "rotate", "scale", "normals", "material", "size",
                 "uv_scale", "radius", "tube", "segments", "rings"});
  const JsonNode* mesh = SceneFileReader::find(node, "mesh");
  const JsonNode* primitive = SceneFileReader::find(node, "primitive");
  if (bool(mesh) == bool(primitive))
    r.fail(node, "an object needs exactly one of \"mesh\" or \"primitive\"");
  const JsonNode* material_node = SceneFileReader::find(node, "material");
  if (material_node)
    r.expect_keys(*material_node, "\"material\"",
                  {"kd", "ks", "ns", "ke", "map_kd", "map_ks", "map_ke", "map_normal", "map_d",
                   "alpha_test"});

  Object object;
  object.model = model_matrix(r.vec3(node, "translate", glm::vec3(0.0f)),
                              r.vec3(node, "rotate", glm::vec3(0.0f)),
                              r.scale3(node, "scale", glm::vec3(1.0f)));
  auto add_material = [&](Material material) {
    if (material_node) apply_material_overrides(r, *material_node, folder, builder, material);
    scene.materials.push_back(material);
    object.materials.push_back(int(scene.materials.size()) - 1);
  };

  if (mesh) {
    static const std::set<std::string> primitive_keys = {"size", "uv_scale", "radius",
                                                         "tube", "segments", "rings"};
    for (const auto& [key, value] : node.members)
      if (primitive_keys.count(key)) r.fail(value, quoted_key(key) + " applies only to primitives");
    NormalsMode mode = r.choice(node, "normals", NormalsMode::kFile);
    r.expect_kind(*mesh, Kind::kString, "\"mesh\"");
    std::string path = path_beside(folder, mesh->string);
    const SceneBuilder::LoadedModel& model = builder.model(path, mode);
    object.geometry = model.geometry;
    add_material(builder.from_mtl(nullptr));
    for (const ObjMaterial& mtl : model.materials) add_material(builder.from_mtl(&mtl));
  } else {
    if (SceneFileReader::find(node, "normals"))
      r.fail(*SceneFileReader::find(node, "normals"), "\"normals\" applies only to meshes");
    r.expect_kind(*primitive, Kind::kString, "\"primitive\"");
    const std::string& type = primitive->string;
    // A sphere or torus has segments × rings × 2 triangles: refused before it is built.
    auto grid_size = [&](int segments, int rings) {
      const uint64_t triangles = uint64_t(segments) * uint64_t(rings) * 2;
      if (scene_triangles + triangles > scene.limits.max_triangles)
        throw LimitError(r.file(), node.line,
                         "a " + type + " of " + std::to_string(triangles) +
                             " triangles takes the scene over the limit of " +
                             std::to_string(scene.limits.max_triangles));
      return std::pair{segments, rings};
    };
    // The key spells every parameter exactly ({} of a float round-trips).
    if (type == "plane") {
      const glm::vec2 size = r.vec2(node, "size", glm::vec2(1.0f));
      const glm::vec2 uv_scale = r.vec2(node, "uv_scale", glm::vec2(1.0f));
      object.geometry = builder.primitive(
          fmt::format("plane {} {} {} {}", size.x, size.y, uv_scale.x, uv_scale.y),
          [&] { return make_plane(size, uv_scale); });
    } else if (type == "cube") {
      const glm::vec3 size = r.scale3(node, "size", glm::vec3(1.0f));
      object.geometry = builder.primitive(fmt::format("cube {} {} {}", size.x, size.y, size.z),
                                          [&] { return make_cube(size); });
    } else if (type == "sphere") {
      const float radius = r.ranged(node, {"radius", kNonNegative}, 0.5f);
      // (Named ints, not a structured binding, which clang before 16 cannot capture.)
      const std::pair<int, int> grid =
          grid_size(r.ranged(node, {"segments", kGridSize}, 32),
                    r.ranged(node, {"rings", {ValueRange::kIntegers, 2, 4096}}, 16));
      const int segments = grid.first, rings = grid.second;
      object.geometry = builder.primitive(fmt::format("sphere {} {} {}", radius, segments, rings),
                                          [&] { return make_sphere(radius, segments, rings); });
    } else if (type == "torus") {
      const float radius = r.ranged(node, {"radius", kNonNegative}, 1.0f);
      const float tube = r.ranged(node, {"tube", kNonNegative}, 0.25f);
      const std::pair<int, int> grid = grid_size(r.ranged(node, {"segments", kGridSize}, 48),
                                                 r.ranged(node, {"rings", kGridSize}, 24));
      const int segments = grid.first, rings = grid.second;
      object.geometry =
          builder.primitive(fmt::format("torus {} {} {} {}", radius, tube, segments, rings),
                            [&] { return make_torus(radius, tube, segments, rings); });
    } else {
      r.fail(*primitive, "unknown primitive \"" + type + "\" (plane, cube, sphere or torus)");
    }
    add_material(Material{});
  }
  scene.objects.push_back(std::move(object));
}

}  // namespace

void check_triangle_limit(uint64_t triangles, const std::string& file, const Limits& limits) {
  if (triangles > limits.max_triangles)
    throw LimitError(file, 0,
                     "the scene has " + std::to_string(triangles) +
                         " triangles, over the limit of " + std::to_string(limits.max_triangles));
}

std::unique_ptr<SceneData> load_scene_file(const std::string& path, const LoadOptions& options) {
  return load_scene_text(read_text_file(path, options.limits), path, options);
}

std::unique_ptr<SceneData> load_scene_text(const std::string& text, const std::string& path,
                                           const LoadOptions& options) {
  if (options.up_axis != Axis::kPlusY || !options.map_kd.empty() || !options.map_normal.empty())
    throw InputError(path, 0,
                     "--up-axis, --map-kd and --map-normal apply to bare models; a scene file "
                     "rotates its objects and gives their materials' maps itself");
  JsonNode root = parse_json(text, path, options.limits.max_json_values);
  SceneFileReader r(path);
  r.expect_keys(root, "the scene", {"camera", "image", "render", "ambient", "lights", "objects"});

  auto scene = std::make_unique<SceneData>();
  scene->limits = options.limits;
  scene->source = path;
  scene->input_files.push_back(path);
  Diagnostics diagnostics(options.strict);
  SceneBuilder builder(*scene, options, diagnostics);
  std::string folder = std::filesystem::path(path).parent_path().string();

  if (auto* node = SceneFileReader::find(root, "camera"))
    read_camera(r, *node, scene->camera, diagnostics);
  if (auto* node = SceneFileReader::find(root, "image"))
    read_image(r, *node, scene->options, options.limits);
  if (auto* node = SceneFileReader::find(root, "render"))
    read_render(r, *node, scene->options, options.limits);
  scene->ambient = r.vec3(root, "ambient", glm::vec3(0.0f));
  if (auto* node = SceneFileReader::find(root, "lights")) {
    r.expect_kind(*node, Kind::kArray, "\"lights\"");
    for (const JsonNode& light : node->items) scene->lights.push_back(read_light(r, light));
  }
  if (auto* node = SceneFileReader::find(root, "objects")) {
    r.expect_kind(*node, Kind::kArray, "\"objects\"");
    uint64_t triangles = 0;
    for (const JsonNode& object : node->items) {
      read_object(r, object, folder, builder, triangles, *scene);
      triangles += scene->objects.back().geometry->indices.size() / 3;
      check_triangle_limit(triangles, path, options.limits);
    }
  }
  scene->warnings = diagnostics.warnings();
  return scene;
}

std::unique_ptr<SceneData> load_bare_model(const std::string& path, const LoadOptions& options) {
  auto scene = std::make_unique<SceneData>();
  scene->limits = options.limits;
  scene->source = path;
  Diagnostics diagnostics(options.strict);
  SceneBuilder builder(*scene, options, diagnostics);
  const SceneBuilder::LoadedModel& model = builder.model(path, NormalsMode::kFile);
  if (model.geometry->indices.empty())
    throw InputError(path, 0, "the model has no faces: nothing to render");
  Object object;
  object.geometry = model.geometry;
  object.model = up_axis_rotation(options.up_axis);
  scene->materials.push_back(builder.from_mtl(nullptr));
  for (const ObjMaterial& mtl : model.materials) scene->materials.push_back(builder.from_mtl(&mtl));
  // --map-kd and --map-normal: the textures of a model that has no MTL (tinyrenderer's).
  const int map_kd = options.map_kd.empty() ? -1 : builder.texture(options.map_kd, true);
  const int map_normal =
      options.map_normal.empty() ? -1 : builder.texture(options.map_normal, false);
  for (size_t slot = 0; slot < scene->materials.size(); ++slot) {
    Material& material = scene->materials[slot];
    if (map_kd >= 0) material.map_kd = map_kd;
    if (map_normal >= 0) material.map_normal = map_normal;
    object.materials.push_back(int(slot));
  }
  scene->objects.push_back(std::move(object));
  check_triangle_limit(scene->triangle_count(), path, options.limits);

  // SPEC §2: lit from wherever it is seen, both sides of every face drawn (a scan or an open
  // mesh has no inside to hide), framed whatever the camera does.
  scene->options.background = {0.05f, 0.05f, 0.06f};
  scene->options.light_rig = LightRig::kStudio;
  scene->options.cull = CullMode::kNone;
  scene->camera.fit_depth_range = true;
  frame_scene(*scene, Orbit{});
  // Coordinates near float's end (±3e38) put the camera that frames them beyond it: say so here,
  // of the model, rather than blame a camera the user never set.
  for (float c : scene->camera.position)
    if (!std::isfinite(c)) {
      glm::vec3 lo, hi;
      scene->world_bounds(lo, hi);
      throw InputError(path, 0,
                       fmt::format("coordinates reach ({:g}, {:g}, {:g})..({:g}, {:g}, {:g}): too "
                                   "large to frame (a camera to see them would stand beyond "
                                   "float range)",
                                   lo.x, lo.y, lo.z, hi.x, hi.y, hi.z));
    }
  scene->warnings = diagnostics.warnings();
  return scene;
}

}  // namespace facet
