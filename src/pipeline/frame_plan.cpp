// The frame plan (frame_plan.h): the decisions both backends share, made once.
#include "pipeline/frame_plan.h"

#include <algorithm>
#include <glm/gtc/matrix_transform.hpp>
#include <thread>

#include "core/vec3_conversion.h"
#include "scene/option_ranges.h"
#include "shading/ray_shadows.h"

namespace facet {
namespace {

int worker_count(int requested) {
  if (requested > 0) return requested;
  return std::max(1, int(std::thread::hardware_concurrency()));
}

// The frame's working memory, estimated before any of it is allocated: per output pixel the
// Framebuffer (RGBA8, depth, linear) and the largest encoded copy an output file makes (linear
// .npy, 16 bytes); per sample a depth and per supersampled pixel a linear colour when ssaa does
// not divide the tile (the whole-grid resolve; otherwise each worker has one tile of them); and
// per shadow-map face its depth texels, in whole tiles.
uint64_t frame_bytes(const RenderOptions& o, const SceneData* scene) {
  const uint64_t pixels = uint64_t(o.width) * uint64_t(o.height);
  const uint64_t grid = pixels * uint64_t(o.ssaa) * uint64_t(o.ssaa);
  uint64_t bytes = pixels * (4 + sizeof(float) + 3 * sizeof(float) + 16);
  if (kTileSize % o.ssaa != 0)
    bytes += grid * (uint64_t(o.msaa) * sizeof(float) + sizeof(glm::vec3));
  if (scene && o.shadows == ShadowMode::kMap) {
    const uint64_t tiles = uint64_t(o.shadow_map_size + kShadowTile - 1) / kShadowTile;
    const uint64_t face = (tiles * tiles + 1) * kShadowTile * kShadowTile * sizeof(float);
    for (const Light& light : scene->lights)
      bytes += face * (light.type == LightType::kPoint ? 6 : 1);
  }
  return bytes;
}

}  // namespace

void validate_options(const RenderOptions& o, const Limits& limits, const SceneData* scene) {
  validate_option_ranges(o, limits);
  // (The CUDA backend traces its own BVH, shading/bvh.h.)
  if (o.shadows == ShadowMode::kRay && !kRayShadowsAvailable && o.backend == Backend::kCpu)
    throw InputError("ray shadows need Embree, which this build lacks");
  // Sizes are in range here, so the estimate cannot overflow.
  if (const uint64_t bytes = frame_bytes(o, scene); bytes > limits.max_frame_bytes)
    throw LimitError("the frame needs about " + std::to_string(bytes >> 20) +
                     " MiB (image, samples and shadow maps), over the memory limit of " +
                     std::to_string(limits.max_frame_bytes >> 20) + " MiB (--max-memory)");
}

FrameView camera_view(const Camera& camera, const RenderOptions& options) {
  FrameView view;
  view.width = options.width * options.ssaa;
  view.height = options.height * options.ssaa;
  view.samples = options.msaa;
  view.cull = options.cull;
  view.eye = to_glm_vec3(camera.position);
  glm::mat4 view_matrix =
      glm::lookAt(view.eye, to_glm_vec3(camera.look_at), to_glm_vec3(camera.up));
  glm::mat4 projection = glm::perspective(glm::radians(camera.fov_y_degrees),
                                          float(options.width) / float(options.height),
                                          camera.near_plane, camera.far_plane);
  view.view_projection = projection * view_matrix;
  return view;
}

FrameStats FrameBackend::render(const SceneData& scene, const Camera& camera,
                                const RenderOptions& options, Framebuffer& out) {
  validate_options(options, scene.limits, &scene);
  validate_camera(camera);
  FramePlan& plan = plan_;
  plan.options = options;
  plan.view = camera_view(camera, options);
  plan.background = to_glm_vec3(options.background);
  plan.threads = worker_count(options.threads);
  plan.shadows = scene.lights.empty() ? ShadowMode::kOff : options.shadows;
  plan.draw_shadow_maps = false;
  if (plan.shadows == ShadowMode::kMap) {
    shadow_map_key(scene, options, frame_key_);
    plan.draw_shadow_maps = !options.cache_shadows || !(frame_key_ == drawn_key_);
    if (plan.draw_shadow_maps) plan_shadow_maps(scene, options.shadow_map_size, plan.shadow_maps);
  }
  plan.stats = FrameStats{};
  plan.stats.threads = plan.threads;
  plan.stats.triangles_in = scene.triangle_count();
  // Until the maps are all drawn they match no key: a frame that fails half-way through them
  // leaves nothing a later frame could take for finished maps.
  if (plan.draw_shadow_maps) drawn_key_.scene = nullptr;
  const FrameStats stats = draw(scene, plan, out);
  if (plan.draw_shadow_maps) std::swap(drawn_key_, frame_key_);
  return stats;
}

}  // namespace facet
