// Bin stage: TriangleSetups → TileBins. Each triangle id goes into every 64×64 tile its pixel
// bounding box touches, in submission order, which is what makes the image independent of the
// order in which tiles are later processed. Large frames bin in parallel (SPEC §6): each thread
// bins one contiguous range of ids into bins of its own, and the tiles then join the ranges' bins
// in range order — still submission order.
#include "parallel/parallel_for.h"
#include "pipeline/stages.h"

namespace facet {
namespace {

// Below this many triangles one thread bins faster than the join costs.
constexpr size_t kParallelBinMinimum = 32768;

void bin_range(const std::vector<TriangleSetup>& triangles, size_t begin, size_t end, int tiles_x,
               std::vector<std::vector<uint32_t>>& bins) {
  for (size_t id = begin; id < end; ++id) {
    const TriangleSetup& t = triangles[id];
    for (int ty = t.min_y / kTileSize; ty <= t.max_y / kTileSize; ++ty)
      for (int tx = t.min_x / kTileSize; tx <= t.max_x / kTileSize; ++tx)
        bins[size_t(ty) * tiles_x + tx].push_back(uint32_t(id));
  }
}

// Resizes to `tiles` bins and empties them, keeping each bin's capacity between frames.
void reset(std::vector<std::vector<uint32_t>>& bins, size_t tiles) {
  bins.resize(tiles);
  for (auto& bin : bins) bin.clear();
}

}  // namespace

void run_bin(const std::vector<TriangleSetup>& triangles, const FrameView& view, int threads,
             TileBins& bins) {
  bins.tiles_x = (view.width + kTileSize - 1) / kTileSize;
  bins.tiles_y = (view.height + kTileSize - 1) / kTileSize;
  const size_t tiles = size_t(bins.tiles_x) * bins.tiles_y;
  reset(bins.triangles, tiles);
  const size_t n = triangles.size();
  const int ranges = n < kParallelBinMinimum ? 1 : std::max(1, threads);
  if (ranges == 1) {
    bin_range(triangles, 0, n, bins.tiles_x, bins.triangles);
    return;
  }
  if (bins.range_bins.size() < size_t(ranges)) bins.range_bins.resize(ranges);
  parallel_for(ranges, threads, [&](int r) {
    reset(bins.range_bins[r], tiles);
    bin_range(triangles, n * r / ranges, n * (r + 1) / ranges, bins.tiles_x, bins.range_bins[r]);
  });
  parallel_for(int(tiles), threads, [&](int tile) {
    std::vector<uint32_t>& bin = bins.triangles[tile];
    for (int r = 0; r < ranges; ++r)
      bin.insert(bin.end(), bins.range_bins[r][tile].begin(), bins.range_bins[r][tile].end());
  });
}

}  // namespace facet
