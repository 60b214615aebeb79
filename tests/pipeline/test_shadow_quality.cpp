// Shadow quality (issue 4, acceptance 4): a box over a plane lit by each light type. `ray` gives
// the analytic outline — the convex hull of the box's corners projected from the light onto the
// floor — within one pixel; `map` agrees with `ray` on ≥ 99% of pixels outside a 2-pixel band
// around it; a lit plane with no occluder has no shadowed pixel (no acne), even at grazing light;
// a box resting on the floor casts a contact shadow with no gap of light at its foot.
#include <gtest/gtest.h>

#include <algorithm>

#include "pipeline/analytic.h"

namespace facet {
namespace {

using namespace facet::test;

constexpr int kSize = 200;
const glm::dvec3 kEye{0, 14, 0.001}, kTarget{0, 0, 0}, kUp{0, 1, 0};
constexpr double kFov = 45;

struct LightCase {
  const char* name;
  std::string json;
  // Where the ray from floor point p towards the light crosses height h.
  std::function<glm::dvec3(glm::dvec3 p, double h)> towards_light;
};

std::vector<LightCase> light_cases() {
  return {
      {"directional", R"({"type": "directional", "direction": [1, -2, 0.5], "irradiance": 2})",
       [](glm::dvec3 p, double h) { return p - glm::dvec3(1, -2, 0.5) * (h / 2.0); }},
      {"spot",
       R"({"type": "spot", "position": [-1, 6, 0], "direction": [0.1, -1, 0], "power": 3000,
           "inner_angle": 55, "outer_angle": 65})",
       [](glm::dvec3 p, double h) { return p + (glm::dvec3(-1, 6, 0) - p) * (h / 6.0); }},
      {"point", R"({"type": "point", "position": [-1.5, 5, 1], "power": 3000})",
       [](glm::dvec3 p, double h) { return p + (glm::dvec3(-1.5, 5, 1) - p) * (h / 5.0); }},
  };
}

// The box [-0.6, 0.6] × [1, 2.2] × [-0.6, 0.6] (a cube of size 1.2 centred at height 1.6): the
// floor point p is shadowed when its ray to the light passes through the box, i.e. crosses the
// box's x-z square at some height in [1, 2.2]. The ray is a straight line, so sampling its x-z
// position finely between the two heights (1/256 of the range, well under a pixel) is enough.
bool box_shadows(const LightCase& light, glm::dvec3 p, double grow = 0.0) {
  for (int i = 0; i <= 256; ++i) {
    glm::dvec3 q = light.towards_light(p, 1.0 + 1.2 * i / 256.0);
    if (std::abs(q.x) <= 0.6 + grow && std::abs(q.z) <= 0.6 + grow) return true;
  }
  return false;
}

std::string box_scene(const LightCase& light, const char* shadows, bool with_box,
                      double box_bottom = 1.0) {
  char box[256];
  std::snprintf(box, sizeof box,
                R"(, {"primitive": "cube", "size": 1.2, "translate": [0, %g, 0],
                      "material": {"kd": [0.2, 0.2, 0.2]}})",
                box_bottom + 0.6);
  return std::string(R"({
    "camera": {"position": [0, 14, 0.001], "look_at": [0, 0, 0], "fov_y": 45},
    "image": {"width": 200, "height": 200},
    "render": {"shadows": ")") +
         shadows + R"(", "shadow_map_size": 2048},
    "lights": [)" +
         light.json + R"(],
    "objects": [{"primitive": "plane", "size": [40, 40], "material": {"kd": [0.5, 0.5, 0.5]}})" +
         (with_box ? box : "") + "]}";
}

// World size of one pixel on the floor, for this camera.
double pixel_size() {
  return 2.0 * 14.0 * std::tan(kFov * kPi / 360.0) / kSize;
}

TEST(ShadowQuality, RayGivesTheAnalyticOutlineAndMapsAgree) {
  const double px = pixel_size();
  for (const LightCase& light : light_cases()) {
    Framebuffer lit =
        render_json(std::string("q_off_") + light.name, box_scene(light, "off", true));
    Framebuffer ray =
        render_json(std::string("q_ray_") + light.name, box_scene(light, "ray", true));
    Framebuffer map =
        render_json(std::string("q_map_") + light.name, box_scene(light, "map", true));
    int judged = 0, wrong = 0, outside_band = 0, agree = 0, shadowed = 0;
    for (int y = 0; y < kSize; ++y) {
      for (int x = 0; x < kSize; ++x) {
        Ray r = pixel_ray(kEye, kTarget, kUp, kFov, kSize, kSize, x, y);
        glm::dvec3 p = hit_plane_y(r, 0.0);
        // The camera sees the box itself here, not the floor.
        if (std::abs(hit_plane_y(r, 2.2).x) <= 0.62 && std::abs(hit_plane_y(r, 2.2).z) <= 0.62)
          continue;
        if (red(lit, x, y) < 8) continue;  // outside the light (spot cone): nothing to compare
        bool in = box_shadows(light, p), in_grown = box_shadows(light, p, 1.0 * px),
             in_shrunk = box_shadows(light, p, -1.0 * px);
        bool ray_dark = red(ray, x, y) < red(lit, x, y) / 2;
        bool map_dark = red(map, x, y) < red(lit, x, y) / 2;
        shadowed += in;
        // Ray: exact within one pixel of the outline.
        if (in_grown == in_shrunk) {
          ++judged;
          if (ray_dark != in && ++wrong <= 5)
            ADD_FAILURE() << light.name << " ray: pixel " << x << "," << y << " floor (" << p.x
                          << ", " << p.z << ") " << (in ? "should be shadowed" : "should be lit");
        }
        // Map vs ray outside a 2-pixel band.
        if (box_shadows(light, p, 2.0 * px) == box_shadows(light, p, -2.0 * px)) {
          ++outside_band;
          agree += ray_dark == map_dark;
        }
      }
    }
    double agreement = double(agree) / outside_band;
    std::printf("%s: ray judged %d pixels, %d wrong; map agrees with ray on %.2f%% of %d pixels\n",
                light.name, judged, wrong, 100 * agreement, outside_band);
    EXPECT_GT(shadowed, 200) << light.name;
    EXPECT_EQ(wrong, 0) << light.name;
    EXPECT_GE(agreement, 0.99) << light.name;
  }
}

TEST(ShadowQuality, LitPlaneHasNoAcne) {
  // Light at grazing angles (down to ~6° above the plane): with no occluder, shadow maps must
  // leave every pixel exactly as lit as with shadows off.
  for (const char* direction : {"[1, -1, 0]", "[1, -0.3, 0.2]", "[0.3, -0.1, 1]"}) {
    LightCase grazing{"grazing",
                      std::string(R"({"type": "directional", "direction": )") + direction +
                          R"(, "irradiance": 3})",
                      nullptr};
    Framebuffer off = render_json("acne_off", box_scene(grazing, "off", false));
    Framebuffer map = render_json("acne_map", box_scene(grazing, "map", false));
    EXPECT_EQ(off.rgba8, map.rgba8) << "direction " << direction;
  }
  for (const LightCase& light : light_cases()) {
    Framebuffer off = render_json("acne_off", box_scene(light, "off", false));
    Framebuffer map = render_json("acne_map", box_scene(light, "map", false));
    EXPECT_EQ(off.rgba8, map.rgba8) << light.name;
  }
}

TEST(ShadowQuality, RestingBoxHasContactShadow) {
  // The box stands on the floor (bottom at y = 0); the light comes from -x, so the floor right
  // against the box's +x face is in its shadow: no lit gap wider than one pixel at the foot.
  LightCase side{"side", R"({"type": "directional", "direction": [1, -0.7, 0], "irradiance": 2})",
                 nullptr};
  for (const char* mode : {"map", "ray"}) {
    Framebuffer lit = render_json("contact_off", box_scene(side, "off", true, 0.0));
    Framebuffer shadowed =
        render_json(std::string("contact_") + mode, box_scene(side, mode, true, 0.0));
    const double px = pixel_size();
    int checked = 0;
    for (int y = 0; y < kSize; ++y) {
      for (int x = 0; x < kSize; ++x) {
        Ray r = pixel_ray(kEye, kTarget, kUp, kFov, kSize, kSize, x, y);
        glm::dvec3 p = hit_plane_y(r, 0.0);
        glm::dvec3 top = hit_plane_y(r, 1.2);
        // Floor pixels just beyond the +x face, from 1 to 3 pixels away, away from the corners,
        // and not hidden by the box's top from the camera.
        if (std::abs(top.x) <= 0.62 && std::abs(top.z) <= 0.62) continue;
        if (p.x < 0.6 + 1.0 * px || p.x > 0.6 + 3.0 * px || std::abs(p.z) > 0.5) continue;
        EXPECT_LT(red(shadowed, x, y), red(lit, x, y) / 2)
            << mode << ": light leaks at the box's foot, pixel " << x << "," << y;
        ++checked;
      }
    }
    EXPECT_GT(checked, 10) << mode;
  }
}

}  // namespace
}  // namespace facet
