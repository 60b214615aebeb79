// Shade stage: one tile's TileSamples → the linear colour of each of its pixels, by
// shade_visible_pixel (pipeline/shade_pixel.h, shared with the CUDA backend).
#include <algorithm>

#include "pipeline/shade_simd.h"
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
  auto shade_scalar = [&](int x, int y) {
    const size_t pixel = tile.pixel(x, y);
    linear[pixel] =
        shade_visible_pixel(in.data, in.triangles->data(), &tile.ids[pixel * tile.samples],
                            tile.samples, x, y, in.background, visibility);
  };
  // The SIMD path (shade_simd.h) takes one-sample pixels, with shadow maps or none.
  const auto* maps = dynamic_cast<const ShadowMapSet*>(shadows);
  if (tile.samples != 1 || (shadows && !maps)) {
    for (int y = tile.y0; y < y1; ++y)
      for (int x = tile.x0; x < x1; ++x) shade_scalar(x, y);
    return;
  }
  // The tile's fragments whose material the SIMD path takes, then shaded a material at a time.
  uint16_t pixels[kTilePixels];
  uint32_t ids[kTilePixels], materials[kTilePixels];
  int count = 0;
  const ShadingData& d = in.data;
  uint32_t last_material = kNoTriangle;  // simd_shades of the last material seen
  bool last_simd = false;
  for (int y = tile.y0; y < y1; ++y)
    for (int x = tile.x0; x < x1; ++x) {
      const size_t pixel = tile.pixel(x, y);
      const uint32_t id = tile.ids[pixel];
      // Most pixels of a tile on a silhouette see nothing: the background, as
      // shade_visible_pixel would return it.
      if (id == kNoTriangle) {
        linear[pixel] = in.background;
        continue;
      }
      const uint32_t material = d.sources[d.attributes[id].source].material;
      if (material != last_material) {
        last_material = material;
        last_simd = simd_shades(d, d.materials[material]);
      }
      if (!last_simd) {
        shade_scalar(x, y);
        continue;
      }
      pixels[count] = uint16_t(pixel);
      ids[count] = id;
      materials[count] = material;
      ++count;
    }
  const ShadowMapView* views = maps ? maps->views.data() : nullptr;
  while (count > 0) {
    // Take out the first fragment's material; the rest keep their order.
    const uint32_t material = materials[0];
    uint16_t batch_pixels[kTilePixels];
    uint32_t batch_ids[kTilePixels];
    int batch = 0, rest = 0;
    for (int f = 0; f < count; ++f) {
      if (materials[f] == material) {
        batch_pixels[batch] = pixels[f];
        batch_ids[batch++] = ids[f];
      } else {
        pixels[rest] = pixels[f];
        ids[rest] = ids[f];
        materials[rest++] = materials[f];
      }
    }
    shade_fragments_simd(d, in.triangles->data(), views, int(material), batch_pixels, batch_ids,
                         batch, tile.x0, tile.y0, linear);
    count = rest;
  }
}

}  // namespace facet
