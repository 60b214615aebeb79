// Real alpha masks (issue 4, acceptance 5): quads textured with the Crytek Sponza cut-out
// textures (chain, ivy leaves, vase plant) come out cut along the mask, and cast shadows cut the
// same way with `map` and with `ray`. Expected values come from the decoded PNG's own alpha: a
// pixel is judged only where the mask is the same all around its footprint.
#include <gtest/gtest.h>

#include "io/image_io.h"
#include "pipeline/analytic.h"

namespace facet {
namespace {

using namespace facet::test;

constexpr int kSize = 256;
const glm::dvec3 kEye{0, 8, 0.001}, kTarget{0.5, 0, 0}, kUp{0, 1, 0};
constexpr double kFov = 40;

struct Mask {
  Image8 image;
  // Alpha at plane-primitive point (x, z) of a 2×2 quad centred at the origin: u = x/2 + 1/2,
  // v = 1/2 - z/2, v = 0 at the image's bottom row. True/false when every texel within `radius`
  // texels agrees, nullopt otherwise.
  std::optional<bool> opaque(double x, double z, int radius) const {
    double u = x / 2 + 0.5, v = 0.5 - z / 2;
    if (u < 0 || u >= 1 || v < 0 || v >= 1) return false;
    int i = int(u * image.width), j = int((1 - v) * image.height);
    int first = -1;
    for (int dj = -radius; dj <= radius; ++dj)
      for (int di = -radius; di <= radius; ++di) {
        int ii = std::clamp(i + di, 0, image.width - 1),
            jj = std::clamp(j + dj, 0, image.height - 1);
        int a = image.pixels[(size_t(jj) * image.width + ii) * 4 + 3] >= 128;
        if (first < 0) first = a;
        if (a != first) return std::nullopt;
      }
    return first == 1;
  }
};

// `marker`: the quad is pure emissive green (albedo 0), so that any red in a pixel over it comes
// from the floor seen through a hole.
std::string scene(const std::string& texture, const char* shadows, bool marker = false) {
  const char* quad_colour = marker ? R"("kd": [0, 0, 0], "ke": [0, 1, 0])" : R"("kd": [1, 1, 1])";
  // The quad at height 1, the floor emissive magenta under a grey albedo, so holes show magenta;
  // the light along (1, -1, 0) throws the quad's shadow 1 m along +x, beside the quad.
  return std::string(R"({
    "camera": {"position": [0, 8, 0.001], "look_at": [0.5, 0, 0], "fov_y": 40},
    "image": {"width": 256, "height": 256},
    "render": {"shadows": ")") +
         shadows + R"(", "shadow_map_size": 2048, "cull": "none"},
    "lights": [{"type": "directional", "direction": [1, -1, 0], "irradiance": 2}],
    "objects": [
      {"primitive": "plane", "size": [6, 6], "material": {"kd": [0.5, 0.5, 0.5], "ke": [0.2, 0, 0.2]}},
      {"primitive": "plane", "size": [2, 2], "translate": [0, 1, 0],
       "material": {)" +
         quad_colour + R"(, "map_kd": ")" + texture + R"(", "alpha_test": true}}]})";
}

TEST(AlphaSponza, MasksCutTheImageAndTheShadows) {
  FACET_REQUIRE_ASSETS_OR_SKIP();
  for (const char* name : {"5061699253647017043", "16275776544635328252", "8006627369776289000"}) {
    const std::string texture =
        shared_path(std::string("assets/sponza_alpha_png/") + name + ".png");
    Mask mask{load_image(texture, Limits{})};
    ASSERT_EQ(mask.image.channels, 4);
    Framebuffer off = render_json(std::string("sponza_off_") + name, scene(texture, "off"));
    Framebuffer marked =
        render_json(std::string("sponza_marker_") + name, scene(texture, "off", true));
    for (const char* mode : {"map", "ray"}) {
      Framebuffer lit = render_json(std::string("sponza_") + mode + name, scene(texture, mode));
      int cut = 0, kept = 0, shadowed = 0, unshadowed = 0, wrong = 0;
      for (int y = 0; y < kSize; ++y) {
        for (int x = 0; x < kSize; ++x) {
          const Ray r = pixel_ray(kEye, kTarget, kUp, kFov, kSize, kSize, x, y);
          glm::dvec3 on_quad = hit_plane_y(r, 1.0), on_floor = hit_plane_y(r, 0.0);
          const uint8_t* px = &lit.rgba8[(size_t(y) * kSize + x) * 4];
          // Over the quad: a hole shows the floor, opaque texels the quad (checked on the
          // marker render, where only the floor has any red).
          if (std::abs(on_quad.x) < 1 && std::abs(on_quad.z) < 1) {
            std::optional<bool> opaque = mask.opaque(on_quad.x, on_quad.z, 14);
            if (!opaque) continue;
            bool floor_seen = marked.rgba8[(size_t(y) * kSize + x) * 4] > 0;
            if (floor_seen == *opaque && ++wrong <= 5)
              ADD_FAILURE() << name << " " << mode << ": pixel " << x << "," << y
                            << (*opaque ? " should show the texture" : " should be cut");
            (*opaque ? kept : cut)++;
            continue;
          }
          // Beside the quad, x ∈ [1, 2]: the floor, in the shadow of the quad point 1 m to -x.
          if (on_floor.x < 1.05 || on_floor.x > 1.95 || std::abs(on_floor.z) > 0.95) continue;
          std::optional<bool> opaque = mask.opaque(on_floor.x - 1, on_floor.z, 14);
          if (!opaque) continue;
          const uint8_t* ref = &off.rgba8[(size_t(y) * kSize + x) * 4];
          bool dark = px[1] < ref[1] / 2;
          if (dark != *opaque && ++wrong <= 5)
            ADD_FAILURE() << name << " " << mode << ": floor pixel " << x << "," << y
                          << (*opaque ? " should be in the leaf's shadow" : " should be lit");
          (*opaque ? shadowed : unshadowed)++;
        }
      }
      std::printf("%s %s: %d cut / %d kept quad pixels, %d shadowed / %d lit floor pixels judged\n",
                  name, mode, cut, kept, shadowed, unshadowed);
      EXPECT_EQ(wrong, 0) << name << " " << mode;
      EXPECT_GT(cut + kept, 500) << name;
      EXPECT_GT(shadowed + unshadowed, 200) << name;
    }
  }
}

}  // namespace
}  // namespace facet
