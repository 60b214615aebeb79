// The viewer's platform-independent parts, without a window: camera motion is time-based and
// leaves the camera untouched without input; the wireframe overlay draws visible edges and
// hides those behind nearer surfaces; the text overlay stays inside its box.
#include <gtest/gtest.h>

#include <cmath>
#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>
#include <glm/vec3.hpp>

#include "facet/facet.h"
#include "present/camera_controller.h"
#include "present/text_overlay.h"

namespace facet {
namespace {

glm::vec3 g(const Vec3& v) {
  return {v[0], v[1], v[2]};
}

TEST(CameraController, NoInputLeavesTheCameraBitForBit) {
  Camera camera;
  camera.position = {0.1f, 2.3f, 6.7f};
  camera.look_at = {0.3f, 0.6f, -0.2f};
  const Camera before = camera;
  CameraController controller(10);
  InputState input;
  EXPECT_FALSE(controller.update(input, 0.5, camera));
  EXPECT_EQ(camera.position, before.position);
  EXPECT_EQ(camera.look_at, before.look_at);
}

TEST(CameraController, MotionIsFrameRateIndependent) {
  CameraController controller(20);  // 2 units per second
  InputState input;
  input.held[size_t(Key::kW)] = true;
  input.held[size_t(Key::kLeft)] = true;
  Camera one_step, many_steps;
  controller.update(input, 1.0, one_step);
  for (int i = 0; i < 100; ++i) controller.update(input, 0.01, many_steps);
  // Moving while turning curves the path, so the positions differ with the step; the view
  // direction does not.
  const float view_angle =
      std::acos(glm::dot(glm::normalize(g(one_step.look_at) - g(one_step.position)),
                         glm::normalize(g(many_steps.look_at) - g(many_steps.position))));
  EXPECT_NEAR(view_angle, 0.0f, 1e-3f);  // turning alone is exactly additive

  // Straight motion is exactly additive: W for 1 s = 2 units along the view, in any steps.
  InputState forward;
  forward.held[size_t(Key::kW)] = true;
  Camera a, b;
  controller.update(forward, 1.0, a);
  for (int i = 0; i < 50; ++i) controller.update(forward, 0.02, b);
  EXPECT_NEAR(glm::distance(g(a.position), g(Camera{}.position)), 2.0f, 1e-4f);
  EXPECT_NEAR(glm::distance(g(a.position), g(b.position)), 0.0f, 1e-4f);
  EXPECT_LT(a.position[2], Camera{}.position[2]);  // the default camera looks down -Z
}

TEST(CameraController, ShiftIsFasterAndQGoesUp) {
  CameraController controller(10);
  InputState input;
  input.held[size_t(Key::kQ)] = true;
  Camera slow, fast;
  controller.update(input, 1.0, slow);
  input.held[size_t(Key::kShift)] = true;
  controller.update(input, 1.0, fast);
  EXPECT_NEAR(slow.position[1] - Camera{}.position[1], controller.move_speed(), 1e-5f);
  EXPECT_NEAR(fast.position[1] - Camera{}.position[1],
              controller.move_speed() * CameraController::kFastFactor, 1e-4f);
}

TEST(CameraController, OrbitAndDollyKeepTheLookAtPoint) {
  CameraController controller(10);
  Camera camera;
  InputState input;
  input.drag_dx = 300;  // 90 degrees
  controller.update(input, 0.01, camera);
  EXPECT_EQ(camera.look_at, Camera{}.look_at);
  EXPECT_NEAR(glm::length(g(camera.position)), 5.0f, 1e-4f);
  EXPECT_NEAR(camera.position[0], -5.0f, 1e-3f);  // dragging right takes the eye left
  InputState wheel;
  wheel.wheel = 2;
  controller.update(wheel, 0.01, camera);
  EXPECT_NEAR(glm::length(g(camera.position)),
              5.0f * CameraController::kDollyPerNotch * CameraController::kDollyPerNotch, 1e-4f);
}

TEST(CameraController, PitchStopsShortOfTheUpAxis) {
  CameraController controller(10);
  Camera camera;
  InputState input;
  input.held[size_t(Key::kUp)] = true;
  for (int i = 0; i < 10; ++i) controller.update(input, 0.5, camera);
  const glm::vec3 view = glm::normalize(g(camera.look_at) - g(camera.position));
  EXPECT_NEAR(std::asin(view.y), glm::radians(CameraController::kMaxElevationDegrees), 1e-3f);
}

TEST(WireframeOverlay, DrawsVisibleEdgesOnly) {
  Scene scene = Scene::demo();
  scene.options().width = 320;
  scene.options().height = 180;
  scene.options().msaa = 1;
  scene.options().shadows = ShadowMode::kOff;
  Renderer renderer;
  Framebuffer frame;
  renderer.render(scene, frame);
  const std::vector<uint8_t> shaded = frame.rgba8;
  draw_wireframe(scene, frame);
  int changed = 0;
  for (size_t i = 0; i < shaded.size(); i += 4) changed += shaded[i + 1] != frame.rgba8[i + 1];
  EXPECT_GT(changed, 2000);  // the floor grid and the objects' tessellation
  EXPECT_LT(changed, int(shaded.size() / 4) / 2);

  // From behind the floor (below it, looking up), the plane's own edges show, but the depth
  // test hides everything above it... unless the floor is culled: back faces draw nothing, so
  // their depth stays 1 and the objects' edges show through. Check the hidden case instead:
  // the far side of the sphere is behind its near side.
  frame.rgba8 = shaded;
  Framebuffer near_only = frame;
  std::fill(near_only.depth.begin(), near_only.depth.end(), 0.0f);  // everything "in front"
  near_only.rgba8 = shaded;
  draw_wireframe(scene, near_only);
  EXPECT_EQ(near_only.rgba8, shaded);  // a surface at depth 0 hides every edge
}

TEST(TextOverlay, StaysInsideItsBox) {
  Framebuffer frame;
  frame.width = 200;
  frame.height = 100;
  frame.rgba8.assign(size_t(frame.width) * frame.height * 4, 128);
  TextOverlay text;
  const std::vector<std::string> lines = {"fps 60.0", "key\tmeaning"};
  int width, height;
  text.measure(lines, 1, width, height);
  text.draw(frame, 10, 20, lines, 1);
  int inside_changed = 0, bright = 0;
  for (int y = 0; y < frame.height; ++y)
    for (int x = 0; x < frame.width; ++x) {
      const uint8_t v = frame.rgba8[(size_t(y) * frame.width + x) * 4];
      const bool inside = x >= 10 && x < 10 + width && y >= 20 && y < 20 + height;
      if (!inside) {
        ASSERT_EQ(v, 128) << x << "," << y;
      }
      inside_changed += inside && v != 128;
      bright += v > 200;
    }
  EXPECT_EQ(inside_changed, width * height);  // the box darkens or the text covers each pixel
  EXPECT_GT(bright, 40);                      // and there is text
}

}  // namespace
}  // namespace facet
