// Runs the stages of one frame in order and keeps their working memory between frames.
#pragma once

#include "pipeline/frame_plan.h"
#include "shading/ray_shadows.h"

namespace facet {

// The CPU backend.
class FrameRenderer : public FrameBackend {
 public:
  // kEveryTriangle: the seed renderer's method, for bench/seed_method.cpp only — every pixel of
  // every tile tested against every triangle of the frame at its centre (no bounding boxes, no
  // bins), one sample per pixel, to measure what facet's pipeline saves.
  enum class RasterMethod { kBinned, kEveryTriangle };
  explicit FrameRenderer(RasterMethod method = RasterMethod::kBinned) : method_(method) {}

 protected:
  FrameStats draw(const SceneData& scene, const FramePlan& plan, Framebuffer& out) override;

 private:
  // The shadow stage (maps or the ray BVH) and the image's geometry, beside it where it can be.
  ShadowSource draw_shadows_and_geometry(const SceneData& scene, const FramePlan& plan,
                                         FrameStats& stats);
  // Raster, shade and resolve, tile by tile.
  void draw_tiles(const FramePlan& plan, const ShadowSource& shadows, FrameStats& stats,
                  Framebuffer& out);

  GeometryPass image_;
  // Per worker, the tile it is drawing: samples and shaded colours (kTilePixels each), and its
  // time in each stage of the tile pass. A cache line of its own: written only by its worker.
  struct alignas(64) TileScratch {
    std::vector<uint32_t> ids;
    std::vector<float> depth;
    std::vector<glm::vec3> linear;
    int64_t raster_ns = 0, shade_ns = 0, resolve_ns = 0;
  };
  std::vector<TileScratch> tile_scratch_;
  // The whole sample grid, only for an ssaa that does not divide kTileSize.
  VisibilityBuffer grid_;
  std::vector<glm::vec3> grid_linear_;
  std::vector<int> tile_order_;   // the tile pass's order (kept: no allocation per frame)
  std::vector<int> drawn_tiles_;  // order_tiles' scratch
  std::vector<TextureView> texture_views_;
  ShadowWork shadow_work_;
  ShadowMapSet shadow_maps_;
  RayShadows ray_shadows_;
  RasterMethod method_;
};

}  // namespace facet
