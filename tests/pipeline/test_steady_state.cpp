// Issue 5: "steady-state rendering allocates nothing per frame". This binary's operator new
// counts every allocation made while a test has counting on; a renderer that has drawn a scene
// once must draw it again — every stage, shadow maps rebuilt, worker threads included — without
// one.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "facet/facet.h"
#include "shading/ray_shadows.h"
#include "support/test_support.h"

namespace {

std::atomic<bool> counting{false};
std::atomic<long> allocations{0};

void* allocate(std::size_t size, std::size_t alignment) {
  if (counting.load(std::memory_order_relaxed)) allocations.fetch_add(1);
  if (size == 0) size = 1;
  void* p = alignment > alignof(std::max_align_t)
                ? std::aligned_alloc(alignment, (size + alignment - 1) / alignment * alignment)
                : std::malloc(size);
  return p;
}

}  // namespace

void* operator new(std::size_t size) {
  if (void* p = allocate(size, 0)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) {
  return operator new(size);
}
void* operator new(std::size_t size, std::align_val_t alignment) {
  if (void* p = allocate(size, std::size_t(alignment))) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size, std::align_val_t alignment) {
  return operator new(size, alignment);
}
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  return allocate(size, 0);
}
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept {
  return allocate(size, 0);
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete(void* p, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept {
  std::free(p);
}

namespace facet::test {
namespace {

// Allocations during `frames` renders after `warmup` renders of the same scene.
long allocations_in_steady_state(Scene& scene, int warmup = 2, int frames = 3) {
  Renderer renderer;
  Framebuffer out;
  for (int i = 0; i < warmup; ++i) renderer.render(scene, out);
  allocations = 0;
  counting = true;
  for (int i = 0; i < frames; ++i) renderer.render(scene, out);
  counting = false;
  return allocations.load();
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
  counting = true;
  Renderer fresh;
  Framebuffer out;
  fresh.render(scene, out);
  counting = false;
  EXPECT_GT(allocations.load(), 0);
}

TEST(SteadyState, SupersampledAnisotropicAllocatesNothing) {
  Scene scene = small_demo(160, 90);
  scene.options().ssaa = 2;
  scene.options().filter = TextureFilter::kAnisotropic;
  scene.options().keep_linear = true;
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
