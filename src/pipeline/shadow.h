// shadow.cpp: draws the depth of every face of every light's shadow map with the stages of
// stages.h (depth only, no face culling, slope-scaled bias), and says when the maps of the last
// frame can be kept (ShadowMapKey).
#pragma once

#include <vector>

#include "pipeline/stages.h"

namespace facet {

// The shadow stage's scratch, reused between frames.
struct ShadowWork {
  std::vector<GeometryPass> faces;  // every face's, or one reused face after face
  struct DrawnTile {
    int face, tile;  // index into `faces`' order of drawing, and tile of that face
  };
  std::vector<DrawnTile> drawn_tiles;
  std::vector<ShadowFace*> face_list;  // every face of every map, in order
  std::vector<const ShadowMap*> face_maps;
  std::vector<int> face_order;  // the order faces are prepared in, costliest first
  std::vector<TextureView> texture_views;
};
// The view a shadow face is drawn with: depth only, one sample per texel, no face culling, and
// the slope-scaled bias of shading/shadow_map.h.
FrameView shadow_face_view(const ShadowMap& map, const ShadowFace& face);
// `alongside` (if any) is work that needs no shadow map: with a scene small enough that the
// faces are prepared one per worker, it runs on one worker as one more such task, and the call
// returns true; otherwise it is not run and the call returns false.
struct AlongsideTask {
  void (*run)(void* context) = nullptr;
  void* context = nullptr;
};
// `planned`: the frame's shadow passes (plan_shadow_maps), whose matrices `maps` take.
bool run_shadow_maps(const SceneData& scene, const std::vector<ShadowMap>& planned,
                     const RenderOptions& options, int threads, ShadowWork& work,
                     ShadowMapSet& maps, AlongsideTask alongside = {});

// What shadow maps depend on: when two frames' keys are equal, the maps can be reused.
struct ShadowMapKey {
  const SceneData* scene = nullptr;
  int size = 0;
  TextureFilter filter = TextureFilter::kNearest;  // the alpha test samples with it
  int anisotropy = 0;
  std::vector<float> lights;   // type, position, direction and cone of every light
  std::vector<float> objects;  // model matrix and visibility of every object
  std::vector<const void*> geometry;
  bool operator==(const ShadowMapKey&) const = default;
};
// Into `key`, reusing its storage: for `scene` lit by `lights` (the frame's).
void shadow_map_key(const SceneData& scene, const std::vector<Light>& lights,
                    const RenderOptions& options, ShadowMapKey& key);

}  // namespace facet
