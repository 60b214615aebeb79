// The frame plan (frame_plan.h): the decisions both backends share, made once.
#include "pipeline/frame_plan.h"

#include <fmt/core.h>

#include <algorithm>
#include <glm/gtc/matrix_transform.hpp>
#include <thread>

#include "core/diagnostics.h"
#include "core/vec3_conversion.h"
#include "scene/framing.h"
#include "scene/option_ranges.h"
#include "shading/ray_shadows.h"

namespace facet {
namespace {

int worker_count(int requested) {
  if (requested > 0) return requested;
  return std::max(1, int(std::thread::hardware_concurrency()));
}

// The frame's working memory, estimated before any of it is allocated: per output pixel the
// Framebuffer (RGBA8, depth, linear, the other outputs asked for) and the largest encoded copy
// an output file makes (linear .npy, 16 bytes); per sample a depth and per supersampled pixel a
// linear colour when ssaa does not divide the tile (the whole-grid resolve; otherwise each worker
// has one tile of them); and per shadow-map face its depth texels, in whole tiles.
uint64_t frame_bytes(const RenderOptions& o, const std::vector<Light>* lights) {
  const uint64_t pixels = uint64_t(o.width) * uint64_t(o.height);
  const uint64_t grid = pixels * uint64_t(o.ssaa) * uint64_t(o.ssaa);
  uint64_t bytes = pixels * (4 + sizeof(float) + 3 * sizeof(float) + 16);
  for (auto [aov, size] : {std::pair{Aov::kDepth, 4},
                           {Aov::kNormal, 12},
                           {Aov::kUv, 8},
                           {Aov::kObjectId, 4},
                           {Aov::kMaterialId, 4},
                           {Aov::kTriangleId, 4}})
    if (o.wants(aov)) bytes += pixels * uint64_t(size);
  if (kTileSize % o.ssaa != 0)
    bytes += grid * (uint64_t(o.msaa) * sizeof(float) + sizeof(glm::vec3));
  if (lights && o.shadows == ShadowMode::kMap) {
    const uint64_t tiles = uint64_t(o.shadow_map_size + kShadowTile - 1) / kShadowTile;
    const uint64_t face = (tiles * tiles + 1) * kShadowTile * kShadowTile * sizeof(float);
    for (const Light& light : *lights) bytes += face * (light.type == LightType::kPoint ? 6 : 1);
  }
  return bytes;
}

// OpenGL's perspective matrix for OpenCV intrinsics (SPEC §10). A point (x, y, z) of the camera's
// frame (looking down -z) lands, in OpenCV's pixels (centres at integers, rows down), at
// u = fx·x/(-z) + cx, v = fy·(-y)/(-z) + cy; SPEC §4's pixel centres are at u + 0.5, v + 0.5,
// so x_ndc = 2(u + 0.5)/W - 1 and y_ndc = 1 - 2(v + 0.5)/H. Times w = -z, both are linear in
// (x, y, z), which gives the first two rows; depth is glm::perspective's.
glm::mat4 intrinsic_projection(const Camera& c, int width, int height) {
  const double n = c.near_plane, f = c.far_plane;
  glm::dmat4 p(0.0);
  p[0][0] = 2.0 * c.fx / width;
  p[2][0] = 1.0 - 2.0 * (c.cx + 0.5) / width;
  p[1][1] = 2.0 * c.fy / height;
  p[2][1] = 2.0 * (c.cy + 0.5) / height - 1.0;
  p[2][2] = -(f + n) / (f - n);
  p[2][3] = -1.0;
  p[3][2] = -2.0 * f * n / (f - n);
  return glm::mat4(p);
}

}  // namespace

// The warnings of a picture that is probably not what was meant, before it is drawn (SPEC §2).
void warn_before_drawing(const SceneData& scene, const FramePlan& plan, FrameStats& stats) {
  if (scene.triangle_count() == 0)
    stats.warnings.push_back(
        locate(scene.source, 0, "nothing to draw: the scene has no triangles"));
  else if (!has_any_light(scene, plan.lighting))
    stats.warnings.push_back(
        locate(scene.source, 0,
               "no light, ambient or emission: the picture will be black (light the scene, or "
               "use a light rig: --light-rig studio)"));
}

// And after: no sample covered. (Window depth is cleared to 1 and tested LESS, so a covered
// pixel's depth is below 1.)
void warn_after_drawing(const SceneData& scene, CullMode cull, const Framebuffer& out,
                        FrameStats& stats) {
  if (stats.triangles_in == 0) return;
  for (float depth : out.depth)
    if (depth < 1.0f) return;
  const uint64_t in = stats.triangles_in, after_cull = stats.triangles_after_cull;
  std::string why =
      after_cull == 0
          ? fmt::format(
                "all {} triangles are culled: outside the view, of no area on screen, or "
                "facing away (cull: {})",
                in, enum_name(cull))
          : fmt::format(
                "{} of {} triangles reach the rasterizer but cover no sample centre "
                "(edge-on or too small)",
                after_cull, in);
  stats.warnings.push_back(locate(scene.source, 0, "no triangle is visible: " + why));
}

void validate_options(const RenderOptions& o, const Limits& limits,
                      const std::vector<Light>* lights) {
  validate_option_ranges(o, limits);
  if (o.backend == Backend::kCuda)
    for (Aov aov :
         {Aov::kDepth, Aov::kNormal, Aov::kObjectId, Aov::kMaterialId, Aov::kTriangleId, Aov::kUv})
      if (o.wants(aov))
        throw InputError(fmt::format(
            "the CUDA backend writes colour, linear and window depth; the output \"{}\" needs "
            "the CPU backend",
            enum_name(aov)));
  // (The CUDA backend traces its own BVH, shading/bvh.h.)
  if (o.shadows == ShadowMode::kRay && !kRayShadowsAvailable && o.backend == Backend::kCpu)
    throw InputError("ray shadows need Embree, which this build lacks");
  // Sizes are in range here, so the estimate cannot overflow.
  if (const uint64_t bytes = frame_bytes(o, lights); bytes > limits.max_frame_bytes)
    throw LimitError("the frame needs about " + std::to_string(bytes >> 20) +
                     " MiB (image, samples and shadow maps), over the memory limit of " +
                     std::to_string(limits.max_frame_bytes >> 20) + " MiB (--max-memory)");
}

Camera check_frame(const SceneData& scene, const Camera& camera, const RenderOptions& options,
                   FrameLighting& lighting, std::vector<std::string>* warnings) {
  validate_camera(camera);
  Camera fitted = frame_camera(scene, camera);
  if (const auto warning = fix_parallel_up(fitted); warning && warnings)
    warnings->push_back(locate(scene.source, 0, *warning));
  frame_lighting(scene, fitted, options.light_rig, lighting);
  validate_options(options, scene.limits, &lighting.lights);
  return fitted;
}

FrameView camera_view(const Camera& camera, const RenderOptions& options) {
  FrameView view;
  view.width = options.width * options.ssaa;
  view.height = options.height * options.ssaa;
  view.samples = options.msaa;
  view.cull = options.cull;
  view.eye = to_glm_vec3(camera.position);
  view.forward = glm::normalize(to_glm_vec3(camera.look_at) - view.eye);
  glm::mat4 view_matrix =
      glm::lookAt(view.eye, to_glm_vec3(camera.look_at), to_glm_vec3(camera.up));
  const float aspect = float(options.width) / float(options.height);
  glm::mat4 projection;
  if (camera.fx > 0) {
    projection = intrinsic_projection(camera, options.width, options.height);
  } else if (camera.projection == Projection::kOrthographic) {
    const float half_height = 0.5f * camera.ortho_height, half_width = half_height * aspect;
    projection = glm::ortho(-half_width, half_width, -half_height, half_height, camera.near_plane,
                            camera.far_plane);
  } else {
    projection = glm::perspective(glm::radians(camera.fov_y_degrees), aspect, camera.near_plane,
                                  camera.far_plane);
  }
  view.view_projection = projection * view_matrix;
  return view;
}

FrameStats FrameBackend::render(const SceneData& scene, const Camera& camera,
                                const RenderOptions& options, Framebuffer& out) {
  FramePlan& plan = plan_;
  plan.stats = FrameStats{};
  plan.camera = check_frame(scene, camera, options, plan.lighting, &plan.stats.warnings);
  plan.options = options;
  plan.view = camera_view(plan.camera, options);
  plan.background =
      options.transparent_background ? glm::vec3(0.0f) : to_glm_vec3(options.background);
  plan.threads = worker_count(options.threads);
  const std::vector<Light>& lights = plan.lighting.lights;
  plan.shadows = lights.empty() ? ShadowMode::kOff : options.shadows;
  plan.draw_shadow_maps = false;
  if (plan.shadows == ShadowMode::kMap) {
    shadow_map_key(scene, lights, options, frame_key_);
    plan.draw_shadow_maps = !options.cache_shadows || !(frame_key_ == drawn_key_);
    if (plan.draw_shadow_maps)
      plan_shadow_maps(scene, lights, options.shadow_map_size, plan.shadow_maps);
  }
  plan.stats.threads = plan.threads;
  plan.stats.triangles_in = scene.triangle_count();
  warn_before_drawing(scene, plan, plan.stats);
  // Until the maps are all drawn they match no key: a frame that fails half-way through them
  // leaves nothing a later frame could take for finished maps.
  if (plan.draw_shadow_maps) drawn_key_.scene = nullptr;
  FrameStats stats = draw(scene, plan, out);
  if (plan.draw_shadow_maps) std::swap(drawn_key_, frame_key_);
  warn_after_drawing(scene, options.cull, out, stats);
  return stats;
}

}  // namespace facet
