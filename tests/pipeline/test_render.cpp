// Whole-frame renders checked against hand computations: perspective-correct texturing of a
// checker floor at a grazing angle, the radiometry of point, spot and directional lights, and
// normals under mirroring and non-uniform scale (SPEC §3–§5). Expected values come from ray
// casting in double precision here, independent of the renderer's matrices.
#include <gtest/gtest.h>

#include <functional>

#include "pipeline/analytic.h"

namespace facet {
namespace {

using namespace facet::test;

// (d) A checker floor seen at a grazing angle with nearest filtering: every pixel whose
// exact texel (by ray casting) is safely inside one checker square shows that square's value.
// Affine (non-perspective) interpolation misses by many squares near the horizon.
TEST(Render, CheckerFloorIsPerspectiveCorrect) {
  const int W = 256, H = 192;
  Framebuffer frame = render_json("checker_floor", R"({
    "camera": {"position": [0, 0.5, 0], "look_at": [0, 0.42, -1], "fov_y": 60, "near": 0.1, "far": 500},
    "image": {"width": 256, "height": 192},
    "render": {"filter": "nearest", "cull": "none"},
    "ambient": [1, 1, 1],
    "objects": [{"primitive": "plane", "size": [200, 200], "uv_scale": [50, 50],
                 "material": {"kd": [1, 1, 1], "map_kd": "checker"}}]})");
  ASSERT_EQ(frame.width, W);
  int checked = 0, wrong = 0;
  for (int y = H / 2; y < H; y += 3) {
    for (int x = 0; x < W; x += 3) {
      Ray ray = pixel_ray({0, 0.5, 0}, {0, 0.42, -1}, {0, 1, 0}, 60, W, H, x, y);
      if (ray.direction.y >= -1e-3) continue;
      double t = -ray.origin.y / ray.direction.y;
      glm::dvec3 p = ray.origin + t * ray.direction;
      if (std::abs(p.x) > 99 || std::abs(p.z) > 99) continue;
      // Plane UV: u = (x/w + 1/2)·su, v = (1/2 - z/d)·sv; 8 checker squares per UV unit.
      double su = (p.x / 200 + 0.5) * 50 * 8, sv = (0.5 - p.z / 200) * 50 * 8;
      double du = su - std::round(su), dv = sv - std::round(sv);
      if (std::abs(du) < 0.1 || std::abs(dv) < 0.1) continue;  // too near a square's edge
      bool bright = (int64_t(std::floor(su)) + int64_t(std::floor(sv))) % 2 == 0;
      int expected = bright ? 255 : srgb8(0.2);
      ++checked;
      if (std::abs(red(frame, x, y) - expected) > 0) {
        if (++wrong < 10)
          ADD_FAILURE() << "pixel " << x << "," << y << ": " << red(frame, x, y) << ", expected "
                        << expected;
      }
    }
  }
  EXPECT_GT(checked, 1000);
  EXPECT_EQ(wrong, 0) << "of " << checked;
}

// (f) Radiometry: a Lambertian plane of albedo 0.5 seen from straight above. Expected
// L = E · (a/π) · (n·l), E = Φ/(4πr²) for a point light (times the smoothstep cone for a spot),
// E = irradiance for a directional light; 8-bit values within ±1.
struct LightCase {
  const char* name;
  const char* light_json;
  std::function<double(glm::dvec3)> radiance;
};

TEST(Render, RadiometryMatchesHandComputation) {
  const double albedo = 0.5;
  auto smoothstep = [](double e0, double e1, double x) {
    double t = std::clamp((x - e0) / (e1 - e0), 0.0, 1.0);
    return t * t * (3 - 2 * t);
  };
  const LightCase cases[] = {
      {"point", R"({"type": "point", "position": [1, 2, 0.5], "power": 100})",
       [&](glm::dvec3 p) {
         glm::dvec3 d = glm::dvec3(1, 2, 0.5) - p;
         double r2 = glm::dot(d, d);
         return 100.0 / (4 * kPi * r2) * albedo / kPi * (d.y / std::sqrt(r2));
       }},
      {"directional", R"({"type": "directional", "direction": [-1, -2, -1], "irradiance": 2.0})",
       [&](glm::dvec3) { return 2.0 * albedo / kPi * (2.0 / std::sqrt(6.0)); }},
      {"spot",
       R"({"type": "spot", "position": [0, 3, 0], "direction": [0, -1, 0], "power": 800,
           "inner_angle": 20, "outer_angle": 30})",
       [&](glm::dvec3 p) {
         glm::dvec3 d = glm::dvec3(0, 3, 0) - p;
         double r2 = glm::dot(d, d), r = std::sqrt(r2);
         double cone = smoothstep(std::cos(30 * kPi / 180), std::cos(20 * kPi / 180), d.y / r);
         return 800.0 / (4 * kPi * r2) * cone * albedo / kPi * (d.y / r);
       }},
  };
  for (const LightCase& c : cases) {
    const int W = 128, H = 128;
    Framebuffer frame = render_json(std::string("radiometry_") + c.name, std::string(R"({
      "camera": {"position": [0, 5, 0], "look_at": [0, 0, 0], "up": [0, 0, -1], "fov_y": 60},
      "image": {"width": 128, "height": 128},
      "lights": [)") + c.light_json + R"(],
      "objects": [{"primitive": "plane", "size": [20, 20], "material": {"kd": [0.5, 0.5, 0.5]}}]})");
    int checked = 0;
    for (int y = 4; y < H; y += 8) {
      for (int x = 4; x < W; x += 8) {
        Ray ray = pixel_ray({0, 5, 0}, {0, 0, 0}, {0, 0, -1}, 60, W, H, x, y);
        glm::dvec3 p = ray.origin + (-ray.origin.y / ray.direction.y) * ray.direction;
        int expected = srgb8(c.radiance(p));
        EXPECT_NEAR(red(frame, x, y), expected, 1) << c.name << " light, pixel " << x << "," << y;
        ++checked;
      }
    }
    EXPECT_EQ(checked, 256);
  }
}

// (g) Normals under a non-uniform scale and under a mirroring scale. The quad lies in the
// object-space plane y = x, normal (-1, 1, 0)/√2. Scaled by (2, 1, 1) the world surface is
// y = x/2 with normal (-1, 2, 0)/√5 (the inverse transpose; M·n would give (-2, 1, 0)/√5).
// Mirrored by (-2, 1, 1) it is y = -x/2, normal (1, 2, 0)/√5, and still front-facing.
TEST(Render, MirroredAndNonUniformScaleLightCorrectly) {
  const char* obj =
      "v -1 -1 -1\nv 1 1 -1\nv 1 1 1\nv -1 -1 1\n"
      "vn -0.70710678 0.70710678 0\n"
      "f 1//1 4//1 3//1\nf 1//1 3//1 2//1\n";
  struct Case {
    const char* scale;
    glm::dvec3 normal;
  };
  const Case cases[] = {{"[2, 1, 1]", glm::normalize(glm::dvec3(-1, 2, 0))},
                        {"[-2, 1, 1]", glm::normalize(glm::dvec3(1, 2, 0))}};
  for (const Case& c : cases) {
    Framebuffer frame = render_json("scaled_normals",
                                    std::string(R"({
      "camera": {"position": [0, 3, 6], "look_at": [0, 0, 0], "fov_y": 40},
      "image": {"width": 64, "height": 64},
      "lights": [{"type": "directional", "direction": [-1, -1, 0], "irradiance": 3}],
      "objects": [{"mesh": "quad.obj", "scale": )") +
                                        c.scale + R"(,
                   "material": {"kd": [0.5, 0.5, 0.5]}}]})",
                                    "quad.obj", obj);
    glm::dvec3 l = glm::normalize(glm::dvec3(1, 1, 0));
    int expected = srgb8(3.0 * 0.5 / kPi * std::max(0.0, glm::dot(c.normal, l)));
    EXPECT_NEAR(red(frame, 32, 32), expected, 1) << "scale " << c.scale;
    EXPECT_NEAR(red(frame, 28, 34), expected, 1) << "scale " << c.scale;
  }
}

TEST(Render, BackFaceWithCullNoneIsLitFromTheViewersSide) {
  // A plane seen from below (its back) with cull none: lit by a light below it, as if its normal
  // pointed down, and black with the light above.
  auto render_with_light = [](const char* direction) {
    return render_json("back_face", std::string(R"({
      "camera": {"position": [0, -3, 0.01], "look_at": [0, 0, 0], "fov_y": 60},
      "image": {"width": 32, "height": 32},
      "render": {"cull": "none"},
      "lights": [{"type": "directional", "direction": )") +
                                        direction + R"(, "irradiance": 2}],
      "objects": [{"primitive": "plane", "size": [10, 10], "material": {"kd": [0.5, 0.5, 0.5]}}]})");
  };
  EXPECT_NEAR(red(render_with_light("[0, 1, 0]"), 16, 16), srgb8(2.0 * 0.5 / kPi), 1);
  EXPECT_EQ(red(render_with_light("[0, -1, 0]"), 16, 16), 0);
}

TEST(Render, OcclusionKeepsTheNearestSurface) {
  // A red plane in front of a green one: the centre pixel is red whatever the submission order.
  for (bool red_first : {true, false}) {
    std::string red_plane = R"({"primitive": "plane", "size": [4, 4], "rotate": [90, 0, 0],
        "translate": [0, 0, 1], "material": {"kd": [0, 0, 0], "ke": [1, 0, 0]}})";
    std::string green_plane = R"({"primitive": "plane", "size": [4, 4], "rotate": [90, 0, 0],
        "translate": [0, 0, -1], "material": {"kd": [0, 0, 0], "ke": [0, 1, 0]}})";
    Framebuffer frame = render_json(
        "occlusion",
        std::string(R"({
      "camera": {"position": [0, 0, 5], "fov_y": 60},
      "image": {"width": 32, "height": 32},
      "objects": [)") +
            (red_first ? red_plane + "," + green_plane : green_plane + "," + red_plane) + "]}");
    size_t centre = (16 * 32 + 16) * 4;
    EXPECT_EQ(frame.rgba8[centre + 0], 255);
    EXPECT_EQ(frame.rgba8[centre + 1], 0);
    EXPECT_LT(frame.depth[16 * 32 + 16], 1.0f);
  }
}

}  // namespace
}  // namespace facet
