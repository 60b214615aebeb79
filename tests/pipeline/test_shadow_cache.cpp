// --cache-shadows: shadow maps are reused only while lights and geometry stay put. A cached
// frame after a light or an object moved must equal an uncached render of the moved scene.
#include <gtest/gtest.h>

#include <fstream>

#include "pipeline/frame.h"
#include "scene/scene_loader.h"
#include "support/test_support.h"

namespace facet {
namespace {

TEST(ShadowCache, ReusedOnlyWhileNothingMoves) {
  std::string path = test::scratch_dir("shadow_cache") + "/scene.json";
  std::ofstream(path) << R"({
    "camera": {"position": [0, 6, 6], "look_at": [0, 0, 0]},
    "image": {"width": 96, "height": 64},
    "render": {"shadows": "map", "shadow_map_size": 256},
    "lights": [{"type": "point", "position": [1, 4, 1], "power": 800}],
    "objects": [{"primitive": "plane", "size": [10, 10]},
                {"primitive": "sphere", "radius": 0.7, "translate": [0, 1, 0]}]})";
  std::unique_ptr<SceneData> scene = load_scene_file(path, LoadOptions{});
  RenderOptions cached = scene->options, uncached = scene->options;
  cached.cache_shadows = true;

  FrameRenderer renderer, reference;
  Framebuffer first, again, expected;
  EXPECT_EQ(renderer.render(*scene, scene->camera, cached, first).shadow_faces_drawn, 6);
  EXPECT_EQ(renderer.render(*scene, scene->camera, cached, again).shadow_faces_drawn, 0);
  EXPECT_EQ(first.rgba8, again.rgba8);
  EXPECT_EQ(reference.render(*scene, scene->camera, uncached, expected).shadow_faces_drawn, 6);
  EXPECT_EQ(reference.render(*scene, scene->camera, uncached, expected).shadow_faces_drawn, 6);

  scene->lights[0].position = glm::vec3(-2, 4, 0);
  EXPECT_EQ(renderer.render(*scene, scene->camera, cached, again).shadow_faces_drawn, 6);
  reference.render(*scene, scene->camera, uncached, expected);
  EXPECT_EQ(again.rgba8, expected.rgba8) << "a moved light must redraw the maps";
  EXPECT_NE(again.rgba8, first.rgba8);

  scene->objects[1].model[3][0] = 1.5f;  // move the sphere along x
  renderer.render(*scene, scene->camera, cached, again);
  reference.render(*scene, scene->camera, uncached, expected);
  EXPECT_EQ(again.rgba8, expected.rgba8) << "a moved object must redraw the maps";
}

}  // namespace
}  // namespace facet
