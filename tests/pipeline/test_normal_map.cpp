// Tangent-space normal maps (SPEC §5): a plane whose normal map holds one constant tilted normal
// is lit as if the surface were tilted by exactly that much in its (T, B, N) frame — for the
// plane primitive T = +X (increasing u), B = -Z (increasing v), N = +Y — and -bm scales the tilt.
#include <gtest/gtest.h>

#include "io/image_io.h"
#include "pipeline/analytic.h"

namespace facet {
namespace {

using namespace facet::test;

TEST(NormalMap, ConstantTiltLightsAsTheTiltedNormal) {
  std::string dir = scratch_dir("normal_map");
  // Tangent-space normal (0.5, 0, 0.866) stored as rgb = (n + 1)/2 in 8 bits.
  const uint8_t rgb[3] = {191, 128, 238};
  Image8 map;
  map.width = map.height = 4;
  map.channels = 3;
  for (int i = 0; i < 16; ++i) map.pixels.insert(map.pixels.end(), rgb, rgb + 3);
  write_png(dir + "/normal.png", map);

  for (float bump : {1.0f, 0.5f}) {
    // The plane as an OBJ with an MTL, so that -bm is exercised: u along +X, v along -Z.
    std::ofstream(dir + "/plane.mtl")
        << "newmtl m\nKd 0.5 0.5 0.5\nmap_Bump -bm " << bump << " normal.png\n";
    std::ofstream(dir + "/plane.obj")
        << "mtllib plane.mtl\nv -2 0 2\nv 2 0 2\nv 2 0 -2\nv -2 0 -2\n"
           "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvn 0 1 0\nusemtl m\n"
           "f 1/1/1 2/2/1 3/3/1\nf 1/1/1 3/3/1 4/4/1\n";
    std::ofstream(dir + "/scene.json") << R"({
      "camera": {"position": [0, 5, 0.001], "look_at": [0, 0, 0], "fov_y": 30},
      "image": {"width": 32, "height": 32},
      "lights": [{"type": "directional", "direction": [-1, -1, 0], "irradiance": 2}],
      "objects": [{"mesh": "plane.obj"}]})";
    Scene scene = Scene::load(dir + "/scene.json");
    Renderer renderer;
    Framebuffer frame;
    renderer.render(scene, frame);
    glm::dvec3 m(rgb[0] / 255.0 * 2 - 1, rgb[1] / 255.0 * 2 - 1, rgb[2] / 255.0 * 2 - 1);
    glm::dvec3 n = glm::normalize(glm::dvec3(m.x * bump, m.z, -m.y * bump));  // T=+X, N=+Y, B=-Z
    double n_dot_l = glm::dot(n, glm::normalize(glm::dvec3(1, 1, 0)));
    int expected = srgb8(2.0 * 0.5 / kPi * n_dot_l);
    EXPECT_NEAR(red(frame, 16, 16), expected, 1) << "bump " << bump;
    EXPECT_NEAR(red(frame, 5, 27), expected, 1) << "bump " << bump;
    // And it is not the flat plane's value.
    EXPECT_GT(std::abs(red(frame, 16, 16) - srgb8(2.0 * 0.5 / kPi * std::sqrt(0.5))), 5);
  }
}

}  // namespace
}  // namespace facet
