// Bin stage: TriangleSetups → TileBins. Each piece's id goes into every 64×64 tile its pixel
// bounding box touches, in submission order, which is what makes the image independent of the
// order in which tiles are later processed. Large frames bin in parallel (SPEC §6): each thread
// bins one contiguous run of the pieces into bins of its own, and the tiles then join the runs'
// bins in order — still submission order.
#include <algorithm>

#include "parallel/parallel_for.h"
#include "pipeline/stages.h"

namespace facet {
namespace {

// Below this many triangles one thread bins faster than the join costs.
constexpr size_t kParallelBinMinimum = 32768;

// Bins the pieces of `ranges` from the first-th to before the last-th, counted in range order.
void bin_pieces(const std::vector<TriangleSetup>& triangles, const PieceRange* ranges,
                size_t range_count, size_t first, size_t last, int tiles_x,
                std::vector<std::vector<uint32_t>>& bins) {
  size_t seen = 0;  // pieces in the ranges before this one
  for (size_t r = 0; r < range_count && seen < last; ++r) {
    const size_t size = ranges[r].end - ranges[r].begin;
    const size_t from = std::max(first, seen) - seen, to = std::min(last, seen + size) - seen;
    for (size_t i = from; i < to; ++i) {
      const uint32_t id = ranges[r].begin + uint32_t(i);
      const TriangleSetup& t = triangles[id];
      for (int ty = t.min_y / kTileSize; ty <= t.max_y / kTileSize; ++ty)
        for (int tx = t.min_x / kTileSize; tx <= t.max_x / kTileSize; ++tx)
          bins[size_t(ty) * tiles_x + tx].push_back(id);
    }
    seen += size;
  }
}

// Resizes to `tiles` bins and empties them, keeping each bin's capacity between frames.
void reset(std::vector<std::vector<uint32_t>>& bins, size_t tiles) {
  bins.resize(tiles);
  for (auto& bin : bins) bin.clear();
}

void bin(const std::vector<TriangleSetup>& triangles, const PieceRange* ranges, size_t range_count,
         const FrameView& view, int threads, TileBins& bins) {
  bins.tiles_x = (view.width + kTileSize - 1) / kTileSize;
  bins.tiles_y = (view.height + kTileSize - 1) / kTileSize;
  const size_t tiles = size_t(bins.tiles_x) * bins.tiles_y;
  reset(bins.triangles, tiles);
  size_t n = 0;
  for (size_t r = 0; r < range_count; ++r) n += ranges[r].end - ranges[r].begin;
  const int parts = n < kParallelBinMinimum ? 1 : std::max(1, threads);
  if (parts == 1) {
    bin_pieces(triangles, ranges, range_count, 0, n, bins.tiles_x, bins.triangles);
    return;
  }
  if (bins.range_bins.size() < size_t(parts)) bins.range_bins.resize(parts);
  parallel_for(parts, threads, [&](int p) {
    reset(bins.range_bins[p], tiles);
    bin_pieces(triangles, ranges, range_count, n * p / parts, n * (p + 1) / parts, bins.tiles_x,
               bins.range_bins[p]);
  });
  parallel_for(int(tiles), threads, [&](int tile) {
    std::vector<uint32_t>& bin = bins.triangles[tile];
    for (int p = 0; p < parts; ++p)
      bin.insert(bin.end(), bins.range_bins[p][tile].begin(), bins.range_bins[p][tile].end());
  });
}

}  // namespace

void run_bin(const std::vector<TriangleSetup>& triangles, const std::vector<PieceRange>& ranges,
             const FrameView& view, int threads, TileBins& bins) {
  bin(triangles, ranges.data(), ranges.size(), view, threads, bins);
}

void run_bin(const std::vector<TriangleSetup>& triangles, const FrameView& view, int threads,
             TileBins& bins) {
  const PieceRange all{0, uint32_t(triangles.size())};
  bin(triangles, &all, 1, view, threads, bins);
}

}  // namespace facet
