// The setup stage on several workers writes each chunk's pieces into a region of its own
// (stages.h PieceRange); read in range order, they must be exactly the pieces one worker writes
// in one run, and the bins the same ids' pieces — with regions to spare, and when heavy clipping
// overflows them and the pieces are joined after all.
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "pipeline/stages.h"

namespace facet {
namespace {

// Triangles around the view; with `crossing`, triangles far larger than the guard band around
// the image (which is ±(1 + 2·2^21/640) ≈ ±6550 in x_ndc), which it cuts into four or five
// pieces each.
void make_triangles(bool crossing, VertexBuffer& vertices, std::vector<SourceTriangle>& triangles) {
  std::mt19937 rng(crossing ? 5 : 9);
  std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
  vertices.clip.clear();
  triangles.clear();
  for (uint32_t t = 0; t < 5000; ++t) {
    const float w = 1.0f + 0.5f * (unit(rng) + 1.0f);
    if (crossing) {
      const float g = 3e4f * w;
      vertices.clip.push_back({-g * (1 + 0.1f * unit(rng)), -g, 0.5f * unit(rng) * w, w});
      vertices.clip.push_back({2 * g, -g * (1 + 0.1f * unit(rng)), 0.5f * unit(rng) * w, w});
      vertices.clip.push_back({-g, 2 * g * (1 + 0.1f * unit(rng)), 0.5f * unit(rng) * w, w});
    } else {
      for (int k = 0; k < 3; ++k)
        vertices.clip.push_back({unit(rng) * 1.2f * w, unit(rng) * 1.2f * w, unit(rng) * w, w});
    }
    triangles.push_back({{3 * t, 3 * t + 1, 3 * t + 2}, 0, false, false});
  }
}

void expect_same_as_one_worker(bool crossing) {
  VertexBuffer vertices;
  std::vector<SourceTriangle> triangles;
  make_triangles(crossing, vertices, triangles);
  FrameView view;
  view.width = 640;
  view.height = 480;
  view.cull = CullMode::kNone;

  SetupChunks one_chunks, two_chunks;
  std::vector<TriangleSetup> one, two;
  std::vector<TriangleAttributes> one_attributes, two_attributes;
  const SetupCounts one_counts =
      run_setup(vertices, triangles, view, 1, one_chunks, one, one_attributes);
  const SetupCounts two_counts =
      run_setup(vertices, triangles, view, 2, two_chunks, two, two_attributes);
  EXPECT_EQ(one_counts.after_cull, two_counts.after_cull);
  EXPECT_EQ(one_counts.after_clip, two_counts.after_clip);
  ASSERT_EQ(one_chunks.ranges.size(), 1u);
  EXPECT_EQ(one_counts.after_clip, one.size());
  // A clipped scene must overflow some region (else the join goes untested), a plain one none.
  if (crossing)
    EXPECT_EQ(two_chunks.ranges.size(), 1u) << "expected the overflow join";
  else
    EXPECT_GT(two_chunks.ranges.size(), 1u) << "expected one range per chunk";

  size_t piece = 0;
  std::vector<uint32_t> id_of(one.size());  // two's slot of one's piece
  for (const PieceRange& range : two_chunks.ranges)
    for (uint32_t id = range.begin; id < range.end; ++id, ++piece) {
      ASSERT_LT(piece, one.size());
      ASSERT_EQ(std::memcmp(&two[id], &one[piece], sizeof(TriangleSetup)), 0) << "piece " << piece;
      ASSERT_EQ(two_attributes[id].source, one_attributes[piece].source);
      ASSERT_EQ(two_attributes[id].area2, one_attributes[piece].area2);
      id_of[piece] = id;
    }
  EXPECT_EQ(piece, one.size());

  TileBins one_bins, two_bins;
  run_bin(one, one_chunks.ranges, view, 1, one_bins);
  run_bin(two, two_chunks.ranges, view, 2, two_bins);
  ASSERT_EQ(one_bins.triangles.size(), two_bins.triangles.size());
  for (size_t tile = 0; tile < one_bins.triangles.size(); ++tile) {
    ASSERT_EQ(one_bins.triangles[tile].size(), two_bins.triangles[tile].size()) << "tile " << tile;
    for (size_t i = 0; i < one_bins.triangles[tile].size(); ++i)
      ASSERT_EQ(id_of[one_bins.triangles[tile][i]], two_bins.triangles[tile][i]) << "tile " << tile;
  }
}

TEST(SetupRegions, TwoWorkersGiveOneWorkersPiecesInOrder) {
  expect_same_as_one_worker(false);
}

TEST(SetupRegions, OverflowingRegionsAreJoinedInOrder) {
  expect_same_as_one_worker(true);
}

}  // namespace
}  // namespace facet
