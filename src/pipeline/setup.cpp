// Setup stage: SourceTriangles in clip space → TriangleSetups ready to rasterize, by
// setup_snapped_triangle (pipeline/setup_triangle.h): every vertex snapped once, then the
// triangles in chunks on the worker threads, joined in submission order.
#include <algorithm>

#include "parallel/parallel_for.h"
#include "pipeline/setup_triangle.h"
#include "pipeline/snap_simd.h"
#include "pipeline/stages.h"

namespace facet {
namespace {

SetupCounts setup_range(const VertexBuffer& vertices, const std::vector<SnappedVertex>& snapped,
                        const std::vector<SourceTriangle>& triangles, const SetupParams& params,
                        uint32_t begin, uint32_t end, std::vector<TriangleSetup>& out,
                        std::vector<TriangleAttributes>& out_attributes) {
  out.clear();
  out_attributes.clear();
  SetupCounts counts;
  for (uint32_t t = begin; t < end; ++t) {
    const SourceTriangle& tri = triangles[t];
    const glm::vec4 clip[3] = {vertices.clip[tri.v[0]], vertices.clip[tri.v[1]],
                               vertices.clip[tri.v[2]]};
    const SnappedVertex corner[3] = {snapped[tri.v[0]], snapped[tri.v[1]], snapped[tri.v[2]]};
    TriangleSetup pieces[kMaxPieces];
    TriangleAttributes attributes[kMaxPieces];
    bool survived;
    const int n = setup_snapped_triangle(clip, corner, tri.mirrored, tri.alpha_tested, t, params,
                                         pieces, attributes, survived);
    for (int k = 0; k < n; ++k) {
      out.push_back(pieces[k]);
      out_attributes.push_back(attributes[k]);
    }
    counts.after_cull += survived;
  }
  counts.after_clip = out.size();
  return counts;
}

}  // namespace

SetupParams setup_params(const FrameView& view) {
  return {view.width, view.height, view.cull, view.depth_bias_constant, view.depth_bias_slope};
}

SetupCounts run_setup(const VertexBuffer& vertices, const std::vector<SourceTriangle>& triangles,
                      const FrameView& view, int threads, SetupChunks& chunks,
                      std::vector<TriangleSetup>& out,
                      std::vector<TriangleAttributes>& attributes) {
  const SetupParams params = setup_params(view);
  std::vector<SnappedVertex>& snapped = chunks.snapped;
  snapped.resize(vertices.clip.size());
  constexpr size_t kVertexChunk = 4096;
  parallel_for(int((snapped.size() + kVertexChunk - 1) / kVertexChunk), threads, [&](int c) {
    const size_t end = std::min(snapped.size(), (size_t(c) + 1) * kVertexChunk);
    const size_t begin = size_t(c) * kVertexChunk;
    snap_vertices(&vertices.clip[begin], end - begin, params, &snapped[begin]);
  });
  if (threads <= 1) {
    // One worker sets up straight into the frame's arrays: no chunks to join.
    return setup_range(vertices, snapped, triangles, params, 0, uint32_t(triangles.size()), out,
                       attributes);
  }
  constexpr uint32_t kChunk = 1024;
  const int count = int((triangles.size() + kChunk - 1) / kChunk);
  if (int(chunks.chunks.size()) < count) chunks.chunks.resize(count);
  parallel_for(count, threads, [&](int c) {
    uint32_t begin = uint32_t(c) * kChunk;
    uint32_t end = uint32_t(std::min<size_t>(triangles.size(), size_t(begin) + kChunk));
    SetupChunks::Chunk& chunk = chunks.chunks[c];
    chunk.counts = setup_range(vertices, snapped, triangles, params, begin, end, chunk.pieces,
                               chunk.attributes);
  });
  // Joined in chunk order, the pieces keep submission order: ids are the same for any thread
  // count.
  SetupCounts total;
  std::vector<size_t>& offset = chunks.offsets;
  offset.assign(count + 1, 0);
  for (int c = 0; c < count; ++c) {
    total.after_cull += chunks.chunks[c].counts.after_cull;
    offset[c + 1] = offset[c] + chunks.chunks[c].pieces.size();
  }
  out.resize(offset[count]);
  attributes.resize(offset[count]);
  parallel_for(count, threads, [&](int c) {
    const SetupChunks::Chunk& chunk = chunks.chunks[c];
    std::copy(chunk.pieces.begin(), chunk.pieces.end(), out.begin() + offset[c]);
    std::copy(chunk.attributes.begin(), chunk.attributes.end(), attributes.begin() + offset[c]);
  });
  total.after_clip = out.size();
  return total;
}

}  // namespace facet
