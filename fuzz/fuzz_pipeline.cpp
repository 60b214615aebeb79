// Fuzz target for the pipeline itself: a SceneData built in memory from the input bytes (any
// camera, any model matrix, vertices that may be NaN, ±inf, 1e38, denormal, degenerate or huge,
// any lights and materials), rendered by FrameRenderer at a small size with every stage:
// vertex, setup, bin, raster, shade, resolve, and shadow maps or rays.
#include <cfloat>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>

#include "fuzz_targets.h"
#include "pipeline/frame.h"
#include "scene/mesh_builder.h"

namespace facet::fuzz {
namespace {

// Reads the input front to back; past its end every read is 0.
class ByteReader {
 public:
  ByteReader(const uint8_t* data, size_t size) : p_(data), end_(data + size) {}

  uint8_t byte() { return p_ < end_ ? *p_++ : 0; }
  int choice(int n) { return byte() % n; }

  // One selector byte: a special value, a small exact one, or 4 raw bytes (any bit pattern).
  float number() {
    static constexpr float kSpecial[] = {
        0.0f,       -0.0f,     std::numeric_limits<float>::quiet_NaN(),
        INFINITY,   -INFINITY, 1e38f,
        -1e38f,     FLT_MIN,   1e-40f,
        -1e-45f,    FLT_MAX,   -FLT_MAX,
        1e-7f,      1e7f,      65536.5f,
        -4194304.0f};
    const uint8_t selector = byte();
    if (selector < 16) return kSpecial[selector];
    if (selector < 192) return (float(selector) - 104.0f) / 16.0f;  // -5.5 .. 5.44
    uint32_t bits = 0;
    for (int i = 0; i < 4; ++i) bits = bits << 8 | byte();
    float value;
    std::memcpy(&value, &bits, sizeof value);
    return value;
  }
  glm::vec2 vec2() { return {number(), number()}; }
  glm::vec3 vec3() { return {number(), number(), number()}; }
  Vec3 array3() { return {number(), number(), number()}; }

 private:
  const uint8_t* p_;
  const uint8_t* end_;
};

MeshGeometry random_mesh(ByteReader& in, int materials) {
  MeshGeometry mesh;
  const int vertices = 1 + in.choice(24);
  for (int i = 0; i < vertices; ++i) {
    mesh.positions.push_back(in.vec3());
    mesh.normals.push_back(in.vec3());
    mesh.uvs.push_back(in.vec2());
  }
  const int triangles = in.choice(24);
  for (int t = 0; t < triangles; ++t) {
    for (int k = 0; k < 3; ++k) mesh.indices.push_back(uint32_t(in.choice(vertices)));
    mesh.triangle_material.push_back(uint32_t(in.choice(materials)));
  }
  finish_mesh(mesh);
  return mesh;
}

glm::mat4 random_matrix(ByteReader& in) {
  switch (in.choice(3)) {
    case 0:
      return glm::mat4(1.0f);
    case 1: {  // scale and translate, as a scene file would give
      glm::mat4 m(1.0f);
      const glm::vec3 s = in.vec3(), t = in.vec3();
      m[0][0] = s.x;
      m[1][1] = s.y;
      m[2][2] = s.z;
      m[3] = glm::vec4(t, 1.0f);
      return m;
    }
    default: {
      glm::mat4 m;
      for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) m[c][r] = in.number();
      return m;
    }
  }
}

}  // namespace

int pipeline(const uint8_t* data, size_t size) {
  ByteReader in(data, size);
  SceneData scene;
  scene.limits = fuzz_limits();

  RenderOptions& o = scene.options;
  o.width = 1 + in.choice(48);
  o.height = 1 + in.choice(48);
  static constexpr int kMsaa[] = {1, 2, 4, 8};
  o.msaa = kMsaa[in.choice(4)];
  o.ssaa = 1 + in.choice(2);
  o.filter = TextureFilter(in.choice(4));
  o.anisotropy = 1 + in.choice(16);
  o.cull = CullMode(in.choice(3));
  o.shadows = ShadowMode(in.choice(kRayShadowsAvailable ? 3 : 2));
  o.shadow_map_size = 16 << in.choice(3);
  o.cache_shadows = in.choice(2);
  // Two workers, not one: the thread pool, the shadow faces prepared a face per worker and,
  // once SSAA makes several tiles, the tile pass run in parallel (their results are the same as
  // one worker's, so the input still decides everything).
  o.threads = 2;
  o.exposure = in.choice(4) == 0 ? in.number() : 1.0f;
  o.background = in.array3();

  Camera& camera = scene.camera;
  camera.position = in.array3();
  camera.look_at = in.array3();
  camera.up = in.choice(2) ? in.array3() : Vec3{0, 1, 0};
  camera.fov_y_degrees = in.choice(2) ? in.number() : 60.0f;
  camera.near_plane = in.choice(2) ? in.number() : 0.1f;
  camera.far_plane = in.choice(2) ? in.number() : 100.0f;
  scene.ambient = in.vec3();

  const int lights = in.choice(4);
  for (int i = 0; i < lights; ++i) {
    Light light;
    light.type = LightType(in.choice(3));
    light.position = in.vec3();
    light.direction = in.vec3();
    light.color = in.vec3();
    light.power = in.number();
    light.irradiance = in.number();
    light.cos_inner = in.number();
    light.cos_outer = in.number();
    scene.lights.push_back(light);
  }

  // A small texture with odd sides (the generated checker is 256² and would cost more than the
  // render): mip levels of every shape, alpha above and below the cut-out threshold.
  Texture texture;
  texture.path = "fuzz";
  texture.has_alpha = true;
  texture.levels.resize(1);
  texture.levels[0].width = 5;
  texture.levels[0].height = 3;
  for (int i = 0; i < 15; ++i)
    texture.levels[0].texels.emplace_back(float(i % 2), float(i % 3) * 0.5f, 0.25f,
                                          float(i % 4) / 3.0f);
  build_mip_chain(texture);
  scene.textures.push_back(std::move(texture));
  const int materials = 1 + in.choice(3);
  for (int i = 0; i < materials; ++i) {
    Material m;
    m.kd = in.vec3();
    m.ks = in.vec3();
    m.ke = in.vec3();
    m.ns = in.number();
    m.d = in.choice(2) ? in.number() : 1.0f;
    const uint8_t maps = in.byte();
    m.map_kd = maps & 1 ? 0 : -1;
    m.map_ks = maps & 2 ? 0 : -1;
    m.map_ke = maps & 4 ? 0 : -1;
    m.map_d = maps & 8 ? 0 : -1;
    m.map_normal = maps & 16 ? 0 : -1;
    m.alpha_test = maps & 32;
    m.bump_multiplier = maps & 64 ? in.number() : 1.0f;
    scene.materials.push_back(m);
  }

  const int objects = 1 + in.choice(3);
  for (int i = 0; i < objects; ++i) {
    Object object;
    object.geometry = std::make_shared<MeshGeometry>(random_mesh(in, 2));
    object.model = random_matrix(in);
    object.materials = {in.choice(materials), in.choice(materials)};
    scene.objects.push_back(std::move(object));
  }

  FrameRenderer renderer;
  Framebuffer frame;
  try {
    renderer.render(scene, scene.camera, scene.options, frame);
    if (in.choice(2)) renderer.render(scene, scene.camera, scene.options, frame);  // warm state
  } catch (const InputError&) {
    // Options out of range: refused before drawing.
  }
  return 0;
}

}  // namespace facet::fuzz
