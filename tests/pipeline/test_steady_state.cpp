// Issue 5: "steady-state rendering allocates nothing per frame". This binary's operator new
// counts every allocation made while a test has counting on (support/allocation_counter.h); a
// renderer that has drawn a scene once must draw it again — every stage, shadow maps rebuilt,
// worker threads included — without one.
#include <gtest/gtest.h>

#include "facet/facet.h"
#include "shading/ray_shadows.h"
#include "support/allocation_counter.h"
#include "support/test_support.h"

namespace facet::test {
namespace {

// Allocations during `frames` renders after `warmup` renders of the same scene.
long allocations_in_steady_state(Scene& scene, int warmup = 2, int frames = 3) {
  Renderer renderer;
  Framebuffer out;
  for (int i = 0; i < warmup; ++i) renderer.render(scene, out);
  Counting counting;
  for (int i = 0; i < frames; ++i) renderer.render(scene, out);
  return counting.count().allocations;
}

// The demo at width × height on 2 threads.
Scene small_demo(int width, int height) {
  Scene scene = Scene::demo();
  scene.options().width = width;
  scene.options().height = height;
  scene.options().threads = 2;
  return scene;
}

TEST(SteadyState, DemoWithShadowMapsAndMsaaAllocatesNothing) {
  Scene scene = small_demo(320, 180);
  scene.options().msaa = 4;
  scene.options().shadows = ShadowMode::kMap;
  scene.options().shadow_map_size = 256;
  EXPECT_EQ(allocations_in_steady_state(scene), 0);
  // The counter does count: a new renderer's first frame allocates its buffers.
  Counting counting;
  Renderer fresh;
  Framebuffer out;
  fresh.render(scene, out);
  EXPECT_GT(counting.count().allocations, 0);
}

TEST(SteadyState, SupersampledAnisotropicAllocatesNothing) {
  Scene scene = small_demo(160, 90);
  scene.options().ssaa = 2;
  scene.options().filter = TextureFilter::kAnisotropic;
  scene.options().aovs |= facet::aov_bit(facet::Aov::kLinear);
  EXPECT_EQ(allocations_in_steady_state(scene), 0);
}

TEST(SteadyState, RayShadowsAllocateNothing) {
  if (!kRayShadowsAvailable) GTEST_SKIP() << "no Embree in this build";
  Scene scene = small_demo(160, 90);
  scene.options().shadows = ShadowMode::kRay;
  EXPECT_EQ(allocations_in_steady_state(scene), 0);
}

TEST(SteadyState, SeedSceneAllocatesNothing) {
  FACET_REQUIRE_ASSETS_OR_SKIP();
  Scene scene = Scene::load(shared_path("scenes/seed.json"));
  scene.options().threads = 2;
  EXPECT_EQ(allocations_in_steady_state(scene), 0);
}

TEST(SteadyState, ShowcaseAllocatesNothing) {
  FACET_REQUIRE_ASSETS_OR_SKIP();
  Scene scene = Scene::load(shared_path("scenes/showcase.json"));
  scene.options().width = 480;
  scene.options().height = 270;
  scene.options().threads = 2;
  EXPECT_EQ(allocations_in_steady_state(scene, 2, 2), 0);
}

}  // namespace
}  // namespace facet::test
