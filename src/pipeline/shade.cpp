// Shade stage: one tile's TileSamples → the linear colour of each of its pixels, by
// shade_visible_pixel (pipeline/shade_pixel.h, shared with the CUDA backend).
#include <algorithm>

#include "pipeline/stages.h"

namespace facet {

ShadingData make_shading_data(const SceneData& scene, const VertexBuffer& vertices,
                              const std::vector<SourceTriangle>& sources,
                              const std::vector<TriangleAttributes>& attributes,
                              const std::vector<TextureView>& views, const FrameView& view,
                              TextureFilter filter, int anisotropy) {
  ShadingData d;
  d.world = vertices.world.data();
  d.normal = vertices.normal.data();
  d.tangent = vertices.tangent.data();
  d.uv = vertices.uv.data();
  d.sources = sources.data();
  d.attributes = attributes.data();
  d.materials = scene.materials.data();
  d.textures = views.data();
  d.lights = scene.lights.data();
  d.light_count = int(scene.lights.size());
  d.ambient = scene.ambient;
  d.eye = view.eye;
  d.filter = filter;
  d.anisotropy = anisotropy;
  return d;
}

void run_shade_tile(const ShadeInputs& in, int width, int height, const TileSamples& tile,
                    glm::vec3* linear) {
  const int x1 = std::min(tile.x0 + kTileSize, width), y1 = std::min(tile.y0 + kTileSize, height);
  const ShadowSource* shadows = in.shadows;
  auto visibility = [shadows](int light, glm::vec3 p, glm::vec3 n) {
    return shadows ? shadows->visibility(size_t(light), p, n) : 1.0f;
  };
  for (int y = tile.y0; y < y1; ++y)
    for (int x = tile.x0; x < x1; ++x) {
      const size_t pixel = tile.pixel(x, y);
      const uint32_t* ids = &tile.ids[pixel * tile.samples];
      // Most pixels of a tile on a silhouette see nothing; one sample of nothing is exactly the
      // background, which shade_visible_pixel would return too.
      linear[pixel] = tile.samples == 1 && ids[0] == kNoTriangle
                          ? in.background
                          : shade_visible_pixel(in.data, in.triangles->data(), ids, tile.samples, x,
                                                y, in.background, visibility);
    }
}

}  // namespace facet
