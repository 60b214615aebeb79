// AOV stage: one tile's TileSamples → the per-pixel outputs of SPEC §10 that are not colour —
// camera depth, normal, uv and the object, material and triangle ids — for the output pixels it
// holds the centre of. They describe one surface, never a blend: the front-most triangle at the
// pixel centre, which is the triangle of the sample nearest the centre (with SSAA, of the
// sample-grid pixel at the centre), with its attributes interpolated at that pixel's centre as
// shading interpolates them (interpolate_pixel: perspective-correct, clamped onto the triangle).
#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>

#include "pipeline/stages.h"

namespace facet {
namespace {

// The sample of `pattern` nearest the pixel centre; the first of equals. (For the D3D patterns
// of SPEC §4 that is sample 0, whose offsets are all as near as any other's.)
int nearest_sample(const SamplePattern& pattern) {
  int best = 0, best_distance = 1 << 30;
  for (int s = 0; s < pattern.count; ++s) {
    const int dx = pattern.offset[s][0], dy = pattern.offset[s][1];
    if (dx * dx + dy * dy < best_distance) {
      best_distance = dx * dx + dy * dy;
      best = s;
    }
  }
  return best;
}

// The output pixels whose grid pixel at the centre, o·ssaa + ssaa/2, lies in [begin, end).
struct OutputSpan {
  int first, last;  // [first, last)
};
OutputSpan output_span(int begin, int end, int ssaa) {
  const int half = ssaa / 2;
  // The least o with o·ssaa + half ≥ begin, and one past the largest with o·ssaa + half < end.
  const int first = std::max(0, (begin - half + ssaa - 1) / ssaa);
  const int last = end - 1 - half < 0 ? 0 : (end - 1 - half) / ssaa + 1;
  return {first, std::max(first, last)};
}

// The outputs of output pixel o where it sees no triangle.
void put_nothing(size_t o, Framebuffer& out) {
  if (!out.camera_depth.empty()) out.camera_depth[o] = INFINITY;
  if (!out.normal.empty()) std::fill_n(&out.normal[o * 3], 3, 0.0f);
  if (!out.uv.empty()) std::fill_n(&out.uv[o * 2], 2, 0.0f);
  if (!out.object_id.empty()) out.object_id[o] = -1;
  if (!out.material_id.empty()) out.material_id[o] = -1;
  if (!out.triangle_id.empty()) out.triangle_id[o] = -1;
}

}  // namespace

void fill_aov_background(const PixelRect& rect, Framebuffer& out) {
  for (int y = rect.y0; y < rect.y1; ++y)
    for (int x = rect.x0; x < rect.x1; ++x) put_nothing(size_t(y) * out.width + x, out);
}

void run_aov_tile(const AovInputs& in, const TileSamples& tile, Framebuffer& out) {
  const ShadingData& d = *in.data;
  const std::vector<uint32_t>& first_triangle = *in.object_first_triangle;
  const int sample = nearest_sample(sample_pattern(tile.samples));
  const int ssaa = in.ssaa, half = ssaa / 2;
  const OutputSpan xs = output_span(tile.x0, std::min(tile.x0 + kTileSize, out.width * ssaa), ssaa);
  const OutputSpan ys =
      output_span(tile.y0, std::min(tile.y0 + kTileSize, out.height * ssaa), ssaa);
  for (int oy = ys.first; oy < ys.last; ++oy)
    for (int ox = xs.first; ox < xs.last; ++ox) {
      const int gx = ox * ssaa + half, gy = oy * ssaa + half;
      const size_t o = size_t(oy) * out.width + ox;
      const uint32_t id = tile.ids[tile.pixel(gx, gy) * tile.samples + sample];
      if (id == kNoTriangle) {
        put_nothing(o, out);
        continue;
      }
      const TriangleAttributes& attributes = d.attributes[id];
      const uint32_t* vertex = attributes.vertex;
      const PixelBarycentrics pb = interpolate_pixel(in.triangles[id], attributes, gx, gy, false);
      if (!out.camera_depth.empty())
        out.camera_depth[o] =
            glm::dot(interpolate_vertex(d.world, vertex, pb.b) - in.eye, in.forward);
      if (!out.normal.empty()) {
        const glm::vec3 n = interpolate_vertex(d.normal, vertex, pb.b);
        const float length = glm::length(n);
        const glm::vec3 unit = length > 0.0f ? n / length : glm::vec3(0.0f);
        std::copy_n(&unit.x, 3, &out.normal[o * 3]);
      }
      if (!out.uv.empty()) {
        const glm::vec2 uv = interpolate_vertex(d.uv, vertex, pb.b);
        std::copy_n(&uv.x, 2, &out.uv[o * 2]);
      }
      if (!out.material_id.empty()) out.material_id[o] = int32_t(attributes.material);
      if (!out.object_id.empty() || !out.triangle_id.empty()) {
        // The last object whose first triangle is at or before this one: objects with no
        // triangles in the frame start where the next one does, and are passed over.
        const auto next =
            std::upper_bound(first_triangle.begin(), first_triangle.end(), attributes.source);
        const size_t object = size_t(next - first_triangle.begin()) - 1;
        if (!out.object_id.empty()) out.object_id[o] = int32_t(object);
        if (!out.triangle_id.empty())
          out.triangle_id[o] = int32_t(attributes.source - first_triangle[object]);
      }
    }
}

}  // namespace facet
