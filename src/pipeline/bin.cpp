// Bin stage: TriangleSetups → TileBins. Each triangle id goes into every 64×64 tile its pixel
// bounding box touches, in submission order, which is what makes the image independent of the
// order in which tiles are later processed.
#include "pipeline/stages.h"

namespace facet {

void run_bin(const std::vector<TriangleSetup>& triangles, const FrameView& view, TileBins& bins) {
  bins.tiles_x = (view.width + kTileSize - 1) / kTileSize;
  bins.tiles_y = (view.height + kTileSize - 1) / kTileSize;
  bins.triangles.resize(size_t(bins.tiles_x) * bins.tiles_y);
  for (auto& bin : bins.triangles) bin.clear();  // keeps each bin's capacity between frames
  for (uint32_t id = 0; id < triangles.size(); ++id) {
    const TriangleSetup& t = triangles[id];
    for (int ty = t.min_y / kTileSize; ty <= t.max_y / kTileSize; ++ty)
      for (int tx = t.min_x / kTileSize; tx <= t.max_x / kTileSize; ++tx)
        bins.triangles[size_t(ty) * bins.tiles_x + tx].push_back(id);
  }
}

}  // namespace facet
