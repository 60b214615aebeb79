// The frame: vertex → setup → bin → raster → shade → resolve (SPEC §6), with a timer per stage.
// Tiles are independent once binned, so raster, shade and resolve run as one pass, tile by tile,
// on a set of worker threads taking tiles from a shared counter; a tile's triangles are always
// visited in submission order, so the image is the same for every thread count.
#include "pipeline/frame.h"

#include <algorithm>
#include <chrono>
#include <glm/gtc/matrix_transform.hpp>
#include <string>
#include <thread>

#include "core/float_mode.h"
#include "core/vec3_conversion.h"
#include "parallel/parallel_for.h"
#include "scene/option_ranges.h"

namespace facet {
namespace {

using Clock = std::chrono::steady_clock;

double elapsed_ms(Clock::time_point since) {
  return std::chrono::duration<double, std::milli>(Clock::now() - since).count();
}

// Tiles in the order the workers take them: the drawn tiles fullest bin first, so that no long
// tile is left to start last while the other workers idle (ties in tile order), and the empty
// ones spread evenly between them. An empty tile is a background fill, bound by memory writes:
// spread out, one worker's fills overlap the others' shading instead of every worker filling at
// once at the end (seed.json's resolve on 2 threads: 0.57 -> 0.49 ms). Every tile is drawn on
// its own, so the order never changes the image.
void order_tiles(const TileBins& bins, std::vector<int>& drawn, std::vector<int>& order) {
  drawn.clear();
  order.clear();
  for (int tile = 0; tile < int(bins.triangles.size()); ++tile)
    (bins.triangles[tile].empty() ? order : drawn).push_back(tile);
  // std::sort, not stable_sort, which would allocate a buffer every frame.
  std::sort(drawn.begin(), drawn.end(), [&](int a, int b) {
    const size_t na = bins.triangles[a].size(), nb = bins.triangles[b].size();
    return na != nb ? na > nb : a < b;
  });
  if (drawn.empty()) return;
  // `order` holds the empty tiles; they go after drawn tile i while fewer than
  // (i + 1)·empty/drawn of them are placed.
  const size_t empty = order.size();
  order.resize(drawn.size() + empty);
  std::copy_backward(order.begin(), order.begin() + empty, order.end());
  size_t next_empty = drawn.size(), out = 0;
  for (size_t i = 0; i < drawn.size(); ++i) {
    order[out++] = drawn[i];
    for (const size_t until = drawn.size() + (i + 1) * empty / drawn.size(); next_empty < until;)
      order[out++] = order[next_empty++];
  }
}

// The samples and colours of one tile into the whole grid's buffers, for a resolve by rows.
void copy_tile_to_grid(const TileSamples& tile, const glm::vec3* linear, VisibilityBuffer& grid,
                       std::vector<glm::vec3>& grid_linear) {
  const int x1 = std::min(tile.x0 + kTileSize, grid.width);
  const int y1 = std::min(tile.y0 + kTileSize, grid.height);
  const size_t row_pixels = size_t(x1 - tile.x0);
  for (int y = tile.y0; y < y1; ++y) {
    const size_t from = tile.pixel(tile.x0, y), to = size_t(y) * grid.width + tile.x0;
    std::copy_n(linear + from, row_pixels, &grid_linear[to]);
    std::copy_n(tile.depth + from * tile.samples, row_pixels * tile.samples,
                &grid.depth[to * tile.samples]);
  }
}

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

FrameStats FrameRenderer::render(const SceneData& scene, const Camera& camera,
                                 const RenderOptions& options, Framebuffer& out) {
  const DenormalsAreZero denormals_are_zero;  // for this thread; the pool's are set for good
  validate_options(options, scene.limits, &scene);
  validate_camera(camera);
  FrameStats stats;
  stats.threads = worker_count(options.threads);
  const Clock::time_point frame_start = Clock::now();

  const FrameView view = camera_view(camera, options);

  // The image's vertex, setup and bin stages, on `threads` workers.
  auto run_geometry = [&](int threads) {
    Clock::time_point since = Clock::now();
    run_vertex(scene, view, threads, vertices_, sources_);
    stats.vertex_ms = elapsed_ms(since);
    since = Clock::now();
    const SetupCounts counts =
        run_setup(vertices_, sources_, view, threads, setup_chunks_, triangles_, attributes_);
    stats.setup_ms = elapsed_ms(since);
    stats.triangles_after_cull = counts.after_cull;
    stats.triangles_after_clip = counts.after_clip;
    since = Clock::now();
    run_bin(triangles_, setup_chunks_.ranges, view, threads, bins_);
    stats.bin_ms = elapsed_ms(since);
  };
  bool geometry_done = false;

  Clock::time_point t = Clock::now();
  const bool shadows = options.shadows != ShadowMode::kOff && !scene.lights.empty();
  const ShadowSource* shadow_source = nullptr;
  if (shadows && options.shadows == ShadowMode::kMap) {
    shadow_map_key(scene, options, next_shadow_key_);
    if (!options.cache_shadows || !(next_shadow_key_ == shadow_key_)) {
      // The image's geometry needs no shadow map: a small scene's runs on one worker beside the
      // faces' (run_shadow_maps).
      const AlongsideTask geometry{
          [](void* run) { (*static_cast<decltype(run_geometry)*>(run))(1); }, &run_geometry};
      geometry_done =
          run_shadow_maps(scene, options, stats.threads, shadow_work_, shadow_maps_, geometry);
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
  // Run beside the shadow maps, the geometry's stages keep their own times, and the shadow stage
  // the rest of the phase's, so that the stages still add up to the frame.
  if (geometry_done)
    stats.shadow_ms =
        std::max(0.0, stats.shadow_ms - (stats.vertex_ms + stats.setup_ms + stats.bin_ms));
  else
    run_geometry(stats.threads);
  stats.triangles_in = scene.triangle_count();

  const int tiles = bins_.tiles_x * bins_.tiles_y;
  make_texture_views(scene.textures, texture_views_);
  const ShadingData shading =
      make_shading_data(scene, vertices_, sources_, attributes_, texture_views_, view,
                        options.filter, options.anisotropy);
  const ShadeInputs inputs{shading, &triangles_, to_glm_vec3(options.background), shadow_source};
  prepare_framebuffer(options.width, options.height, options.keep_linear, out);
  const int ssaa = options.ssaa;
  // A tile is rasterized, shaded and resolved by one worker, in that worker's own tile of
  // samples and colours, which stays in its core's cache from tile to tile. When ssaa does not
  // divide the tile, output pixels straddle tiles: the tiles are then copied into whole-grid
  // buffers and resolved afterwards, by rows.
  const bool resolve_in_tile = kTileSize % ssaa == 0;
  if (!resolve_in_tile) {
    grid_.width = view.width;
    grid_.height = view.height;
    grid_.samples = view.samples;
    grid_.depth.resize(size_t(view.width) * view.height * view.samples);
    grid_linear_.resize(size_t(view.width) * view.height);
  }
  tile_scratch_.resize(std::max<size_t>(tile_scratch_.size(), size_t(stats.threads)));
  for (int w = 0; w < stats.threads; ++w) {
    TileScratch& scratch = tile_scratch_[w];
    scratch.ids.resize(kTilePixels * view.samples);
    scratch.depth.resize(kTilePixels * view.samples);
    scratch.linear.resize(kTilePixels);
  }
  const BackgroundPixel background =
      resolve_in_tile ? resolve_background(inputs.background, ssaa, view.samples, options.exposure)
                      : BackgroundPixel{};
  order_tiles(bins_, drawn_tiles_, tile_order_);
  for (TileScratch& scratch : tile_scratch_)
    scratch.raster_ns = scratch.shade_ns = scratch.resolve_ns = 0;
  auto add_since = [](int64_t& total, Clock::time_point& since) {
    const Clock::time_point now = Clock::now();
    total += std::chrono::duration_cast<std::chrono::nanoseconds>(now - since).count();
    since = now;
  };
  t = Clock::now();
  parallel_for(tiles, stats.threads, [&](int index, int worker) {
    const int tile = tile_order_[index];
    TileScratch& scratch = tile_scratch_[worker];
    const TileSamples samples =
        tile_samples(tile, bins_.tiles_x, view.samples, scratch.ids.data(), scratch.depth.data());
    const PixelRect rect{samples.x0 / ssaa, samples.y0 / ssaa,
                         std::min(samples.x0 + kTileSize, view.width) / ssaa,
                         std::min(samples.y0 + kTileSize, view.height) / ssaa};
    Clock::time_point since = Clock::now();
    // Binning is conservative, so a tile with an empty bin holds only background. The seed
    // method, the baseline that knows no bins, tests every pixel of every tile all the same.
    if (bins_.triangles[tile].empty() && resolve_in_tile && !options.seed_method) {
      fill_background(background, rect, out);
      add_since(scratch.resolve_ns, since);
      return;
    }
    if (options.seed_method)
      run_raster_tile_every_triangle(triangles_, setup_chunks_.ranges, view.width, view.height,
                                     samples);
    else
      run_raster_tile(tile, bins_, triangles_, shading, view.width, view.height, samples);
    add_since(scratch.raster_ns, since);
    run_shade_tile(inputs, view.width, view.height, samples, scratch.linear.data());
    add_since(scratch.shade_ns, since);
    if (resolve_in_tile)
      run_resolve_tile(samples, scratch.linear.data(), ssaa, options.exposure, background, rect,
                       out);
    else
      copy_tile_to_grid(samples, scratch.linear.data(), grid_, grid_linear_);
    add_since(scratch.resolve_ns, since);
  });
  // The pass's wall time, split between its stages in proportion to the workers' time in each.
  const double pass_ms = elapsed_ms(t);
  int64_t raster_ns = 0, shade_ns = 0, resolve_ns = 0;
  for (const TileScratch& scratch : tile_scratch_) {
    raster_ns += scratch.raster_ns;
    shade_ns += scratch.shade_ns;
    resolve_ns += scratch.resolve_ns;
  }
  const double worker_ns = std::max<double>(1.0, double(raster_ns + shade_ns + resolve_ns));
  stats.raster_ms = pass_ms * double(raster_ns) / worker_ns;
  stats.shade_ms = pass_ms * double(shade_ns) / worker_ns;
  stats.resolve_ms = pass_ms * double(resolve_ns) / worker_ns;

  if (!resolve_in_tile) {
    t = Clock::now();
    const int bands = (options.height + kTileSize - 1) / kTileSize;
    parallel_for(bands, stats.threads, [&](int band) {
      const PixelRect rows{0, band * kTileSize, options.width,
                           std::min(options.height, (band + 1) * kTileSize)};
      run_resolve(grid_linear_, grid_, ssaa, options.exposure, rows, out);
    });
    stats.resolve_ms += elapsed_ms(t);
  }
  stats.total_ms = elapsed_ms(frame_start);
  return stats;
}

}  // namespace facet
