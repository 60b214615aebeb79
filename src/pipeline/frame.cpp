// The frame: vertex → setup → bin → raster → shade → resolve (SPEC §6), with a timer per stage.
// Tiles are independent once binned, so raster+shade run tile by tile on a set of worker
// threads taking tiles from a shared counter; a tile's triangles are always visited in
// submission order, so the image is the same for every thread count.
#include "pipeline/frame.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <glm/gtc/matrix_transform.hpp>
#include <string>
#include <thread>

#include "parallel/parallel_for.h"

namespace facet {
namespace {

using Clock = std::chrono::steady_clock;

double elapsed_ms(Clock::time_point since) {
  return std::chrono::duration<double, std::milli>(Clock::now() - since).count();
}

glm::vec3 to_vec3(const Vec3& v) {
  return {v[0], v[1], v[2]};
}

int worker_count(int requested) {
  if (requested > 0) return requested;
  return std::max(1, int(std::thread::hardware_concurrency()));
}

// The frame's working memory, estimated before any of it is allocated: per sample a triangle id
// and a depth, per supersampled pixel a linear colour, per output pixel the Framebuffer (RGBA8,
// depth, linear) and the largest encoded copy an output file makes (linear .npy, 16 bytes), and
// per shadow-map face its depth texels.
uint64_t frame_bytes(const RenderOptions& o, const SceneData* scene) {
  const uint64_t pixels = uint64_t(o.width) * uint64_t(o.height);
  const uint64_t grid = pixels * uint64_t(o.ssaa) * uint64_t(o.ssaa);
  uint64_t bytes = grid * uint64_t(o.msaa) * (sizeof(uint32_t) + sizeof(float)) +
                   grid * sizeof(glm::vec3) + pixels * (4 + sizeof(float) + 3 * sizeof(float) + 16);
  if (scene && o.shadows == ShadowMode::kMap) {
    const uint64_t face = uint64_t(o.shadow_map_size) * uint64_t(o.shadow_map_size) * sizeof(float);
    for (const Light& light : scene->lights)
      bytes += face * (light.type == LightType::kPoint ? 6 : 1);
  }
  return bytes;
}

}  // namespace

void validate_options(const RenderOptions& o, const Limits& limits, const SceneData* scene) {
  auto fail = [](const std::string& message) { throw InputError(message); };
  if (o.width < 1 || o.height < 1 || o.width > limits.max_output_dimension ||
      o.height > limits.max_output_dimension)
    fail("image size " + std::to_string(o.width) + "x" + std::to_string(o.height) +
         " is outside 1.." + std::to_string(limits.max_output_dimension));
  if (o.msaa != 1 && o.msaa != 2 && o.msaa != 4 && o.msaa != 8) fail("msaa must be 1, 2, 4 or 8");
  if (o.ssaa < 1) fail("ssaa must be at least 1");
  if (o.msaa * o.ssaa * o.ssaa > limits.max_samples_per_pixel)
    fail("msaa × ssaa² = " + std::to_string(o.msaa * o.ssaa * o.ssaa) + " exceeds " +
         std::to_string(limits.max_samples_per_pixel) + " samples per pixel");
  if (int64_t(o.width) * o.ssaa > limits.max_output_dimension ||
      int64_t(o.height) * o.ssaa > limits.max_output_dimension)
    fail("the supersampled image would be over " + std::to_string(limits.max_output_dimension) +
         " pixels on a side");
  if (o.anisotropy < 1 || o.anisotropy > 16) fail("anisotropy must be in 1..16");
  if (o.seed_method && (o.msaa != 1 || o.ssaa != 1))
    fail("the seed method has one sample per pixel");
  if (o.threads < 0 || o.threads > 1024) fail("threads must be in 0..1024 (0 = all cores)");
  // (The CUDA backend traces its own BVH, shading/bvh.h.)
  if (o.shadows == ShadowMode::kRay && !kRayShadowsAvailable && o.backend == Backend::kCpu)
    fail("ray shadows need Embree, which this build lacks");
  if (o.shadow_map_size < 16 || o.shadow_map_size > 16384)
    fail("shadow map size must be in 16..16384");
  if (!(o.exposure >= 0.0f) || !std::isfinite(o.exposure)) fail("exposure must be finite and >= 0");
  // Sizes are in range here, so the estimate cannot overflow.
  if (const uint64_t bytes = frame_bytes(o, scene); bytes > limits.max_frame_bytes)
    throw LimitError("the frame needs about " + std::to_string(bytes >> 20) +
                     " MiB (image, samples and shadow maps), over the memory limit of " +
                     std::to_string(limits.max_frame_bytes >> 20) + " MiB (--max-memory)");
}

void validate_camera(const Camera& c) {
  auto finite = [](const Vec3& v) {
    return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
  };
  if (!finite(c.position) || !finite(c.look_at) || !finite(c.up))
    throw InputError("the camera's position, look_at and up must be finite");
  if (!(c.fov_y_degrees > 0.0f && c.fov_y_degrees < 180.0f))
    throw InputError("the camera's fov_y must be in (0, 180) degrees");
  // The setup stage relies on near > 0: clipping at z = -w then keeps w > 0 (SPEC §4).
  if (!(c.near_plane > 0.0f && c.far_plane > c.near_plane && std::isfinite(c.far_plane)))
    throw InputError("the camera needs 0 < near < far, both finite");
}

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

FrameStats FrameRenderer::render(const SceneData& scene, const Camera& camera,
                                 const RenderOptions& options, Framebuffer& out) {
  validate_options(options, scene.limits, &scene);
  validate_camera(camera);
  FrameStats stats;
  stats.threads = worker_count(options.threads);
  const Clock::time_point frame_start = Clock::now();

  const FrameView view = camera_view(camera, options);

  Clock::time_point t = Clock::now();
  const bool shadows = options.shadows != ShadowMode::kOff && !scene.lights.empty();
  const ShadowSource* shadow_source = nullptr;
  if (shadows && options.shadows == ShadowMode::kMap) {
    shadow_map_key(scene, options, next_shadow_key_);
    if (!options.cache_shadows || !(next_shadow_key_ == shadow_key_)) {
      run_shadow_maps(scene, options, stats.threads, shadow_work_, shadow_maps_);
      std::swap(shadow_key_, next_shadow_key_);
      for (const ShadowMap& map : shadow_maps_.maps)
        stats.shadow_faces_drawn += int(map.faces.size());
    }
    shadow_source = &shadow_maps_;
  } else if (shadows) {
    // The BVH is kept while the scene's geometry stays the same (RayShadows::update).
    ray_shadows_.update(scene, stats.threads);
    shadow_source = &ray_shadows_;
  }
  stats.shadow_ms = elapsed_ms(t);

  t = Clock::now();
  run_vertex(scene, view, stats.threads, vertices_, sources_);
  stats.vertex_ms = elapsed_ms(t);
  stats.triangles_in = scene.triangle_count();

  t = Clock::now();
  SetupCounts counts =
      run_setup(vertices_, sources_, view, stats.threads, setup_chunks_, triangles_, attributes_);
  stats.setup_ms = elapsed_ms(t);
  stats.triangles_after_cull = counts.after_cull;
  stats.triangles_after_clip = counts.after_clip;

  t = Clock::now();
  run_bin(triangles_, view, stats.threads, bins_);
  stats.bin_ms = elapsed_ms(t);

  visibility_.width = view.width;
  visibility_.height = view.height;
  visibility_.samples = view.samples;
  size_t sample_count = size_t(view.width) * view.height * view.samples;
  visibility_.triangle.resize(sample_count);
  visibility_.depth.resize(sample_count);
  linear_.resize(size_t(view.width) * view.height);

  const int tiles = bins_.tiles_x * bins_.tiles_y;
  t = Clock::now();
  make_texture_views(scene.textures, texture_views_);
  const ShadingData shading =
      make_shading_data(scene, vertices_, sources_, attributes_, texture_views_, view,
                        options.filter, options.anisotropy);
  if (options.seed_method) {
    parallel_for(tiles, stats.threads, [&](int tile) {
      run_raster_tile_every_triangle(tile, bins_, triangles_, visibility_);
    });
  } else {
    parallel_for(tiles, stats.threads,
                 [&](int tile) { run_raster_tile(tile, bins_, triangles_, shading, visibility_); });
  }
  stats.raster_ms = elapsed_ms(t);

  const ShadeInputs inputs{shading, &triangles_, &visibility_, to_vec3(options.background),
                           shadow_source};
  t = Clock::now();
  parallel_for(tiles, stats.threads,
               [&](int tile) { run_shade_tile(tile, bins_, inputs, linear_); });
  stats.shade_ms = elapsed_ms(t);

  t = Clock::now();
  prepare_framebuffer(options.width, options.height, options.keep_linear, out);
  const int bands = (options.height + kTileSize - 1) / kTileSize;
  parallel_for(bands, stats.threads, [&](int band) {
    run_resolve(linear_, visibility_, options.ssaa, options.exposure, band * kTileSize,
                std::min(options.height, (band + 1) * kTileSize), out);
  });
  stats.resolve_ms = elapsed_ms(t);
  stats.total_ms = elapsed_ms(frame_start);
  return stats;
}

}  // namespace facet
