// Shade stage: one tile's TileSamples → the linear colour of each of its pixels. Each distinct
// triangle of a pixel is a fragment shaded at the pixel centre: a vector at a time by the SIMD
// path (shade_simd.h) where its material allows, else by shade_triangle_at (shade_pixel.h, the
// reference, shared with the CUDA backend); the pixel is their average as shade_visible_pixel
// defines it. The fragment queues live on the stack (about 150 KB with MSAA), so steady-state
// frames allocate nothing.
#include <algorithm>

#include "pipeline/shade_simd.h"
#include "pipeline/stages.h"
#include "shading/ray_shadows.h"

namespace facet {

ShadingData frame_shading_data(const FrameLighting& lighting, const FrameView& view,
                               TextureFilter filter, int anisotropy) {
  ShadingData d;
  d.light_count = int(lighting.lights.size());
  d.ambient = lighting.ambient;
  d.eye = view.eye;
  d.filter = filter;
  d.anisotropy = anisotropy;
  return d;
}

ShadingData make_shading_data(const SceneData& scene, const FrameLighting& lighting,
                              const VertexBuffer& vertices,
                              const std::vector<TriangleAttributes>& attributes,
                              const std::vector<TextureView>& views, const FrameView& view,
                              TextureFilter filter, int anisotropy) {
  ShadingData d = frame_shading_data(lighting, view, filter, anisotropy);
  d.world = vertices.world.data();
  d.normal = vertices.normal.data();
  d.tangent = vertices.tangent.data();
  d.uv = vertices.uv.data();
  d.color = vertices.color.empty() ? nullptr : vertices.color.data();
  d.vertex_count = vertices.uv.size();
  d.attributes = attributes.data();
  d.materials = scene.materials.data();
  d.textures = views.data();
  d.lights = lighting.lights.data();
  return d;
}

float cpu_shadow_visibility(const ShadowSource& source, int light, glm::vec3 p, glm::vec3 n) {
  return shadow_source_visibility(source, light, p, n, [&source](int l, glm::vec3 q, glm::vec3 m) {
    return source.embree->visibility(source.lights[l], q, m);
  });
}

namespace {

// Fragments queued for the SIMD path (shade_simd.h), then shaded a material at a time: fragment
// f is pixel pixels[f] of the tile, seeing triangle ids[f], and its colour goes to
// out[outputs[f]].
template <int kCapacity>
struct SimdFragments {
  uint16_t pixels[kCapacity];
  uint32_t ids[kCapacity], materials[kCapacity], outputs[kCapacity];
  int count = 0;

  void add(size_t pixel, uint32_t id, uint32_t material, size_t output) {
    pixels[count] = uint16_t(pixel);
    ids[count] = id;
    materials[count] = material;
    outputs[count++] = uint32_t(output);
  }

  void shade(const ShadeInputs& in, const ShadowMapView* maps, const TileSamples& tile,
             glm::vec3* out) {
    uint16_t batch_pixels[kCapacity];
    uint32_t batch_ids[kCapacity], batch_outputs[kCapacity];
    while (count > 0) {
      // Take out the first fragment's material; the rest keep their order.
      const uint32_t material = materials[0];
      int batch = 0, rest = 0;
      for (int f = 0; f < count; ++f) {
        if (materials[f] == material) {
          batch_pixels[batch] = pixels[f];
          batch_ids[batch] = ids[f];
          batch_outputs[batch++] = outputs[f];
        } else {
          pixels[rest] = pixels[f];
          ids[rest] = ids[f];
          outputs[rest] = outputs[f];
          materials[rest++] = materials[f];
        }
      }
      shade_fragments_simd(in.data, in.triangles->data(), maps, int(material), batch_pixels,
                           batch_ids, batch_outputs, batch, tile.x0, tile.y0, out);
      count = rest;
    }
  }
};

// simd_shades of the material of triangle `id`, asked once per run of one material.
class SimdEligibility {
 public:
  explicit SimdEligibility(const ShadingData& d) : d_(d) {}
  uint32_t material(uint32_t id) const { return d_.attributes[id].material; }
  bool operator()(uint32_t material) {
    if (material != last_material_) {
      last_material_ = material;
      last_ = simd_shades(d_, d_.materials[material]);
    }
    return last_;
  }

 private:
  const ShadingData& d_;
  uint32_t last_material_ = kNoTriangle;
  bool last_ = false;
};

// How far ahead, in pixels of a row, the tile's triangles are prefetched: a pixel's triangle
// costs two cache misses (its TriangleAttributes for the material, its TriangleSetup for the
// barycentrics) that nothing else would overlap, since pixels are taken in order.
constexpr int kPrefetchPixels = 8;

void prefetch_triangle(const ShadingData& d, const TriangleSetup* triangles, uint32_t id) {
  if (id == kNoTriangle) return;
  const char* attributes = reinterpret_cast<const char*>(&d.attributes[id]);
  const char* setup = reinterpret_cast<const char*>(&triangles[id]);
  __builtin_prefetch(attributes);
  __builtin_prefetch(attributes + sizeof(TriangleAttributes) - 1);
  __builtin_prefetch(setup);
  __builtin_prefetch(setup + sizeof(TriangleSetup) - 1);
}

}  // namespace

void run_shade_tile(const ShadeInputs& in, int width, int height, const TileSamples& tile,
                    glm::vec3* linear) {
  const int x1 = std::min(tile.x0 + kTileSize, width), y1 = std::min(tile.y0 + kTileSize, height);
  const ShadowSource& shadows = in.shadows;
  auto visibility = [&shadows](int light, glm::vec3 p, glm::vec3 n) {
    return cpu_shadow_visibility(shadows, light, p, n);
  };
  const ShadingData& d = in.data;
  const TriangleSetup* triangles = in.triangles->data();
  // The SIMD path takes fragments of the materials it can shade, with shadow maps or none.
  if (shadows.mode == ShadowMode::kRay) {
    for (int y = tile.y0; y < y1; ++y)
      for (int x = tile.x0; x < x1; ++x) {
        const size_t pixel = tile.pixel(x, y);
        linear[pixel] = shade_visible_pixel(d, triangles, &tile.ids[pixel * tile.samples],
                                            tile.samples, x, y, in.background, visibility);
      }
    return;
  }
  const ShadowMapView* views = shadows.mode == ShadowMode::kMap ? shadows.maps : nullptr;
  SimdEligibility simd(d);

  if (tile.samples == 1) {
    // The whole tile's fragments at once, their colours straight into `linear`.
    SimdFragments<kTilePixels> queue;
    for (int y = tile.y0; y < y1; ++y)
      for (int x = tile.x0; x < x1; ++x) {
        const size_t pixel = tile.pixel(x, y);
        if (x + kPrefetchPixels < x1)
          prefetch_triangle(d, triangles, tile.ids[pixel + kPrefetchPixels]);
        const uint32_t id = tile.ids[pixel];
        // Most pixels of a tile on a silhouette see nothing: the background, as
        // shade_visible_pixel would return it.
        if (id == kNoTriangle) {
          linear[pixel] = in.background;
        } else if (const uint32_t material = simd.material(id); simd(material)) {
          queue.add(pixel, id, material, pixel);
        } else {
          linear[pixel] = shade_triangle_at(d, triangles[id], id, x, y, visibility);
        }
      }
    queue.shade(in, views, tile, linear);
    return;
  }

  // MSAA: a band of kBandRows rows at a time, each distinct triangle of a pixel shaded once into
  // a colour slot, then each pixel's slots summed as shade_visible_pixel sums them: in the order
  // of first appearance, weighted by their sample counts.
  constexpr int kBandRows = 8;
  constexpr int kBandSlots = kBandRows * kTileSize * 8;  // at most one slot per sample
  glm::vec3 colours[kBandSlots];
  uint8_t weights[kBandSlots];
  int pixel_end[kBandRows * kTileSize];  // one past each pixel's last slot
  for (int band = tile.y0; band < y1; band += kBandRows) {
    const int band_end = std::min(band + kBandRows, y1);
    SimdFragments<kBandSlots> queue;
    int slots = 0, pixels = 0;
    for (int y = band; y < band_end; ++y)
      for (int x = tile.x0; x < x1; ++x) {
        const size_t pixel = tile.pixel(x, y);
        const uint32_t* ids = &tile.ids[pixel * tile.samples];
        if (x + kPrefetchPixels < x1) {
          // The first and last samples see a pixel's triangles but for the rare third.
          const uint32_t* ahead = ids + kPrefetchPixels * tile.samples;
          prefetch_triangle(d, triangles, ahead[0]);
          if (ahead[tile.samples - 1] != ahead[0])
            prefetch_triangle(d, triangles, ahead[tile.samples - 1]);
        }
        auto add_slot = [&](uint32_t id, int count) {
          const int slot = slots++;
          weights[slot] = uint8_t(count);
          if (id == kNoTriangle) {
            colours[slot] = in.background;
          } else if (const uint32_t material = simd.material(id); simd(material)) {
            queue.add(pixel, id, material, size_t(slot));
          } else {
            colours[slot] = shade_triangle_at(d, triangles[id], id, x, y, visibility);
          }
        };
        // Most pixels see one triangle or nothing with all their samples: one slot, or none
        // for the background (see below).
        bool uniform = true;
        for (int s = 1; s < tile.samples; ++s) uniform = uniform && ids[s] == ids[0];
        if (!uniform)
          for_each_distinct_id(ids, tile.samples, add_slot);
        else if (ids[0] != kNoTriangle)
          add_slot(ids[0], tile.samples);
        pixel_end[pixels++] = slots;
      }
    queue.shade(in, views, tile, colours);
    int slot = 0, p = 0;
    for (int y = band; y < band_end; ++y)
      for (int x = tile.x0; x < x1; ++x, ++p) {
        // No slot: the background, which n samples of it average to exactly (n is 2, 4 or 8).
        if (slot == pixel_end[p]) {
          linear[tile.pixel(x, y)] = in.background;
          continue;
        }
        glm::vec3 sum(0.0f);
        for (; slot < pixel_end[p]; ++slot) sum += colours[slot] * float(weights[slot]);
        linear[tile.pixel(x, y)] = sum / float(tile.samples);
      }
  }
}

}  // namespace facet
