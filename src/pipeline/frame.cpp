// The frame: vertex → setup → bin → raster → shade → resolve (SPEC §6), with a timer per stage.
// Tiles are independent once binned, so raster, shade and resolve run as one pass, tile by tile,
// on a set of worker threads taking tiles from a shared counter; a tile's triangles are always
// visited in submission order, so the image is the same for every thread count.
#include "pipeline/frame.h"

#include <algorithm>
#include <chrono>

#include "core/float_mode.h"
#include "core/stopwatch.h"
#include "parallel/parallel_for.h"

namespace facet {
namespace {

// Tiles in the order the workers take them: the drawn tiles fullest bin first, so that no long
// tile is left to start last while the other workers idle (ties in tile order), and the empty
// ones spread evenly between them. An empty tile is a background fill, bound by memory writes:
// spread out, one worker's fills overlap the others' shading instead of every worker filling at
// once at the end. Every tile is drawn on its own, so the order never changes the image.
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

}  // namespace

FrameStats FrameRenderer::draw(const SceneData& scene, const FramePlan& plan, Framebuffer& out) {
  if (method_ == RasterMethod::kEveryTriangle && (plan.options.msaa != 1 || plan.options.ssaa != 1))
    throw InputError("the seed method has one sample per pixel");
  const DenormalsAreZero denormals_are_zero;  // for this thread; the pool's are set for good
  const Clock::time_point frame_start = Clock::now();
  FrameStats stats = plan.stats;
  make_texture_views(scene.textures, texture_views_);
  const ShadowSource shadows = draw_shadows_and_geometry(scene, plan, stats);
  prepare_framebuffer(plan.options, out);
  // Where ssaa does not divide the tile, output pixels straddle tiles: the tile pass then fills
  // whole-grid buffers, resolved afterwards by rows.
  const RenderOptions& o = plan.options;
  const bool resolve_by_rows = kTileSize % o.ssaa != 0;
  if (resolve_by_rows) {
    grid_.width = plan.view.width;
    grid_.height = plan.view.height;
    grid_.samples = plan.view.samples;
    grid_.depth.resize(size_t(plan.view.width) * plan.view.height * plan.view.samples);
    grid_linear_.resize(size_t(plan.view.width) * plan.view.height);
  }
  draw_tiles(plan, shadows, stats, out);
  if (resolve_by_rows) {
    const Clock::time_point t = Clock::now();
    parallel_for((o.height + kTileSize - 1) / kTileSize, plan.threads, [&](int band) {
      const PixelRect rows{0, band * kTileSize, o.width,
                           std::min(o.height, (band + 1) * kTileSize)};
      run_resolve(grid_linear_, grid_, resolve_options(o), rows, out);
    });
    stats.resolve_ms += elapsed_ms(t);
  }
  stats.total_ms = elapsed_ms(frame_start);
  return stats;
}

ShadowSource FrameRenderer::draw_shadows_and_geometry(const SceneData& scene, const FramePlan& plan,
                                                      FrameStats& stats) {
  // The image's vertex, setup and bin stages, on `threads` workers.
  auto run_geometry = [&](int threads) {
    const GeometryTimes times =
        run_geometry_pass(scene, plan.lighting, plan.view, texture_views_, plan.options.filter,
                          plan.options.anisotropy, threads, image_);
    stats.vertex_ms = times.vertex_ms;
    stats.setup_ms = times.setup_ms;
    stats.bin_ms = times.bin_ms;
    stats.triangles_after_cull = times.counts.after_cull;
    stats.triangles_after_clip = times.counts.after_clip;
  };
  bool geometry_done = false;
  const Clock::time_point t = Clock::now();
  ShadowSource source;
  source.mode = plan.shadows;
  if (plan.shadows == ShadowMode::kMap) {
    if (plan.draw_shadow_maps) {
      // The image's geometry needs no shadow map: a small scene's runs on one worker beside the
      // faces' (run_shadow_maps).
      const AlongsideTask geometry{
          [](void* run) { (*static_cast<decltype(run_geometry)*>(run))(1); }, &run_geometry};
      geometry_done = run_shadow_maps(scene, plan.shadow_maps, plan.options, plan.threads,
                                      shadow_work_, shadow_maps_, geometry);
      for (const ShadowMap& map : shadow_maps_.maps)
        stats.shadow_faces_drawn += int(map.faces.size());
    }
    source.maps = shadow_maps_.views.data();
  } else if (plan.shadows == ShadowMode::kRay) {
    // The BVH is kept while the scene's geometry stays the same (RayShadows::update).
    ray_shadows_.update(scene, plan.threads);
    source.embree = &ray_shadows_;
    source.lights = plan.lighting.lights.data();
  }
  stats.shadow_ms = elapsed_ms(t);
  // Run beside the shadow maps, the geometry's stages keep their own times, and the shadow stage
  // the rest of the phase's, so that the stages still add up to the frame (SPEC §9).
  if (geometry_done)
    stats.shadow_ms =
        std::max(0.0, stats.shadow_ms - (stats.vertex_ms + stats.setup_ms + stats.bin_ms));
  else
    run_geometry(plan.threads);
  return source;
}

// A tile is rasterized, shaded and resolved by one worker, in that worker's own tile of samples
// and colours, which stays in its core's cache from tile to tile; where ssaa does not divide the
// tile, it is copied into the whole grid's buffers instead of resolved.
void FrameRenderer::draw_tiles(const FramePlan& plan, const ShadowSource& shadows,
                               FrameStats& stats, Framebuffer& out) {
  const FrameView& view = plan.view;
  const RenderOptions& options = plan.options;
  const TileBins& bins = image_.bins;
  const std::vector<TriangleSetup>& triangles = image_.triangles;
  const ShadeInputs inputs{image_.shading, &triangles, plan.background, shadows};
  const AovInputs aov_inputs{
      &image_.shading, triangles.data(), &image_.vertices.object_first_triangle,
      view.eye,        view.forward,     options.ssaa};
  // The outputs of run_aov_tile; the shade stage's time includes theirs.
  const bool surface_outputs = (options.aovs & ~(aov_bit(Aov::kColor) | aov_bit(Aov::kLinear) |
                                                 aov_bit(Aov::kWindowDepth))) != 0;
  const int ssaa = options.ssaa;
  const bool resolve_in_tile = kTileSize % ssaa == 0;
  tile_scratch_.resize(std::max<size_t>(tile_scratch_.size(), size_t(plan.threads)));
  for (int w = 0; w < plan.threads; ++w) {
    TileScratch& scratch = tile_scratch_[w];
    scratch.ids.resize(kTilePixels * view.samples);
    scratch.depth.resize(kTilePixels * view.samples);
    scratch.linear.resize(kTilePixels);
  }
  const BackgroundPixel background =
      resolve_in_tile
          ? resolve_background(inputs.background, view.samples, resolve_options(options))
          : BackgroundPixel{};
  order_tiles(bins, drawn_tiles_, tile_order_);
  for (TileScratch& scratch : tile_scratch_)
    scratch.raster_ns = scratch.shade_ns = scratch.resolve_ns = 0;
  auto add_since = [](int64_t& total, Clock::time_point& since) {
    const Clock::time_point now = Clock::now();
    total += std::chrono::duration_cast<std::chrono::nanoseconds>(now - since).count();
    since = now;
  };
  const Clock::time_point t = Clock::now();
  parallel_for(bins.tiles_x * bins.tiles_y, plan.threads, [&](int index, int worker) {
    const int tile = tile_order_[index];
    TileScratch& scratch = tile_scratch_[worker];
    const TileSamples samples =
        tile_samples(tile, bins.tiles_x, view.samples, scratch.ids.data(), scratch.depth.data());
    const PixelRect rect{samples.x0 / ssaa, samples.y0 / ssaa,
                         std::min(samples.x0 + kTileSize, view.width) / ssaa,
                         std::min(samples.y0 + kTileSize, view.height) / ssaa};
    Clock::time_point since = Clock::now();
    // Binning is conservative, so a tile with an empty bin holds only background. The seed
    // method, the baseline that knows no bins, tests every pixel of every tile all the same.
    if (bins.triangles[tile].empty() && resolve_in_tile && method_ == RasterMethod::kBinned) {
      fill_background(background, rect, out);
      if (surface_outputs) fill_aov_background(rect, out);
      add_since(scratch.resolve_ns, since);
      return;
    }
    if (method_ == RasterMethod::kEveryTriangle)
      run_raster_tile_every_triangle(triangles, image_.setup_chunks.ranges, view.width, view.height,
                                     samples);
    else
      run_raster_tile(tile, bins, triangles, image_.shading, view.width, view.height, samples);
    add_since(scratch.raster_ns, since);
    run_shade_tile(inputs, view.width, view.height, samples, scratch.linear.data());
    if (surface_outputs) run_aov_tile(aov_inputs, samples, out);
    add_since(scratch.shade_ns, since);
    if (resolve_in_tile)
      run_resolve_tile(samples, scratch.linear.data(), resolve_options(options), background, rect,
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
}

}  // namespace facet
