// Setup stage: SourceTriangles in clip space → TriangleSetups ready to rasterize, by
// setup_snapped_triangle (pipeline/setup_triangle.h): every vertex snapped once, then the
// triangles in chunks on the worker threads, each into a region of the output of its own.
#include <algorithm>

#include "parallel/parallel_for.h"
#include "pipeline/setup_triangle.h"
#include "pipeline/snap_simd.h"
#include "pipeline/stages.h"

namespace facet {
namespace {

// Sets up triangles [begin, end), handing each piece to put(setup, attributes) in order.
template <typename Put>
SetupCounts setup_range(const VertexBuffer& vertices, const std::vector<SnappedVertex>& snapped,
                        const std::vector<SourceTriangle>& triangles, const SetupParams& params,
                        uint32_t begin, uint32_t end, Put&& put) {
  SetupCounts counts;
  for (uint32_t t = begin; t < end; ++t) {
    const SourceTriangle& tri = triangles[t];
    const glm::vec4 clip[3] = {vertices.clip[tri.v[0]], vertices.clip[tri.v[1]],
                               vertices.clip[tri.v[2]]};
    const SnappedVertex corner[3] = {snapped[tri.v[0]], snapped[tri.v[1]], snapped[tri.v[2]]};
    TriangleSetup pieces[kMaxPieces];
    TriangleAttributes attributes[kMaxPieces];
    bool survived;
    const int n =
        setup_snapped_triangle(clip, corner, tri, t, params, pieces, attributes, survived);
    for (int k = 0; k < n; ++k) put(pieces[k], attributes[k]);
    counts.after_cull += survived;
    counts.after_clip += n;
  }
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
  std::vector<PieceRange>& ranges = chunks.ranges;
  ranges.clear();
  if (threads <= 1) {
    // One worker sets up straight into the frame's arrays, one range.
    out.clear();
    attributes.clear();
    const SetupCounts counts =
        setup_range(vertices, snapped, triangles, params, 0, uint32_t(triangles.size()),
                    [&](const TriangleSetup& piece, const TriangleAttributes& a) {
                      out.push_back(piece);
                      attributes.push_back(a);
                    });
    ranges.push_back({0, uint32_t(out.size())});
    return counts;
  }
  const int count = int((triangles.size() + kSetupChunk - 1) / kSetupChunk);
  if (int(chunks.chunks.size()) < count) chunks.chunks.resize(count);
  // Sized, not filled: TriangleSetup and TriangleAttributes construct as nothing.
  out.resize(size_t(count) * kSetupRegion);
  attributes.resize(out.size());
  parallel_for(count, threads, [&](int c) {
    const uint32_t begin = uint32_t(c) * kSetupChunk;
    const uint32_t end = uint32_t(std::min<size_t>(triangles.size(), size_t(begin) + kSetupChunk));
    SetupChunks::Chunk& chunk = chunks.chunks[c];
    TriangleSetup* region = &out[size_t(c) * kSetupRegion];
    TriangleAttributes* region_attributes = &attributes[size_t(c) * kSetupRegion];
    chunk.in_region = 0;
    chunk.overflow.clear();
    chunk.overflow_attributes.clear();
    chunk.counts = setup_range(vertices, snapped, triangles, params, begin, end,
                               [&](const TriangleSetup& piece, const TriangleAttributes& a) {
                                 if (chunk.in_region < kSetupRegion) {
                                   region[chunk.in_region] = piece;
                                   region_attributes[chunk.in_region++] = a;
                                 } else {
                                   chunk.overflow.push_back(piece);
                                   chunk.overflow_attributes.push_back(a);
                                 }
                               });
  });
  SetupCounts total;
  bool overflowed = false;
  for (int c = 0; c < count; ++c) {
    const SetupChunks::Chunk& chunk = chunks.chunks[c];
    total.after_cull += chunk.counts.after_cull;
    total.after_clip += chunk.counts.after_clip;
    overflowed = overflowed || !chunk.overflow.empty();
    const uint32_t first = uint32_t(c) * kSetupRegion;
    if (chunk.in_region > 0) ranges.push_back({first, first + chunk.in_region});
  }
  if (!overflowed) return total;
  // Some chunk's pieces did not fit its region: join them all, in submission order, into one
  // range (the joined arrays keep their storage from frame to frame).
  std::vector<TriangleSetup>& joined = chunks.joined;
  std::vector<TriangleAttributes>& joined_attributes = chunks.joined_attributes;
  joined.clear();
  joined_attributes.clear();
  for (int c = 0; c < count; ++c) {
    const SetupChunks::Chunk& chunk = chunks.chunks[c];
    const size_t first = size_t(c) * kSetupRegion;
    joined.insert(joined.end(), out.begin() + first, out.begin() + first + chunk.in_region);
    joined_attributes.insert(joined_attributes.end(), attributes.begin() + first,
                             attributes.begin() + first + chunk.in_region);
    joined.insert(joined.end(), chunk.overflow.begin(), chunk.overflow.end());
    joined_attributes.insert(joined_attributes.end(), chunk.overflow_attributes.begin(),
                             chunk.overflow_attributes.end());
  }
  out.swap(joined);
  attributes.swap(joined_attributes);
  ranges.assign(1, {0, uint32_t(out.size())});
  return total;
}

}  // namespace facet
