// The frame plan (frame_plan.h): the decisions both backends share, made once.
#include "pipeline/frame_plan.h"

#include <algorithm>
#include <glm/gtc/matrix_transform.hpp>
#include <thread>

#include "pipeline/frame.h"

namespace facet {
namespace {

glm::vec3 to_vec3(const Vec3& v) {
  return {v[0], v[1], v[2]};
}

int worker_count(int requested) {
  if (requested > 0) return requested;
  return std::max(1, int(std::thread::hardware_concurrency()));
}

}  // namespace

FrameView camera_view(const Camera& camera, const RenderOptions& options) {
  FrameView view;
  view.width = options.width * options.ssaa;
  view.height = options.height * options.ssaa;
  view.samples = options.msaa;
  view.cull = options.cull;
  view.eye = to_vec3(camera.position);
  glm::mat4 view_matrix = glm::lookAt(view.eye, to_vec3(camera.look_at), to_vec3(camera.up));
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
  plan.background = to_vec3(options.background);
  plan.threads = worker_count(options.threads);
  plan.shadows = scene.lights.empty() ? ShadowMode::kOff : options.shadows;
  plan.draw_shadow_maps = false;
  if (plan.shadows == ShadowMode::kMap) {
    shadow_map_key(scene, options, frame_key_);
    plan.draw_shadow_maps = !options.cache_shadows || !(frame_key_ == drawn_key_);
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
