// Shadow stage: the scene and its lights → one ShadowMap per light (SPEC §5), drawn by the same
// vertex, setup, bin and raster stages as the image, in a depth-only mode: one sample per texel,
// no face culling (both sides of a surface cast), and a slope-scaled depth bias so that a lit
// surface does not shadow itself.
#include "parallel/parallel_for.h"
#include "pipeline/stages.h"

namespace facet {

FrameView shadow_face_view(const ShadowMap& map, const ShadowFace& face) {
  FrameView view;
  view.width = view.height = map.size;
  view.samples = 1;
  view.view_projection = face.view_projection;
  view.eye = map.light_position;
  view.cull = CullMode::kNone;
  view.depth_only = true;
  view.depth_bias_slope = kShadowBiasSlope;
  view.depth_bias_constant = map.type == LightType::kDirectional ? kShadowBiasConstantOrthographic
                                                                 : kShadowBiasConstantPerspective;
  return view;
}

void run_shadow_maps(const SceneData& scene, const RenderOptions& options, int threads,
                     ShadowWork& work, ShadowMapSet& set) {
  const int size = options.shadow_map_size;
  // Alpha-tested surfaces cut their shadows too (SPEC §4), sampled as the image samples them.
  make_texture_views(scene.textures, work.texture_views);
  glm::vec3 lo, hi;
  scene.world_bounds(lo, hi);
  set.maps.resize(scene.lights.size());
  for (size_t l = 0; l < scene.lights.size(); ++l) {
    ShadowMap& map = set.maps[l];
    plan_shadow_map(scene.lights[l], size, lo, hi, map);
    for (ShadowFace& face : map.faces) {
      const FrameView view = shadow_face_view(map, face);
      run_vertex(scene, view, threads, work.vertices, work.sources);
      run_setup(work.vertices, work.sources, view, threads, work.setup_chunks, work.triangles,
                work.attributes);
      run_bin(work.triangles, view, threads, work.bins);
      const ShadingData alpha =
          make_shading_data(scene, work.vertices, work.sources, work.attributes, work.texture_views,
                            view, options.filter, options.anisotropy);
      // Draw straight into the face's own storage (kept from the last frame), tile by tile.
      static_assert(kShadowTile == kTileSize);
      face.tiles_x = work.bins.tiles_x;
      face.depth.resize(work.bins.triangles.size() * kTilePixels);
      // Only tiles that some triangle touches are cleared and drawn (ShadowFace::tile_drawn).
      face.tile_drawn.resize(work.bins.triangles.size());
      work.drawn_tiles.clear();
      for (size_t tile = 0; tile < work.bins.triangles.size(); ++tile) {
        face.tile_drawn[tile] = !work.bins.triangles[tile].empty();
        if (face.tile_drawn[tile]) work.drawn_tiles.push_back(int(tile));
      }
      parallel_for(int(work.drawn_tiles.size()), threads, [&](int i) {
        const int tile = work.drawn_tiles[i];
        run_raster_tile(
            tile, work.bins, work.triangles, alpha, size, size,
            tile_samples(tile, face.tiles_x, 1, nullptr, &face.depth[size_t(tile) * kTilePixels]));
      });
    }
  }
  set.refresh_views();
}

void shadow_map_key(const SceneData& scene, const RenderOptions& options, ShadowMapKey& key) {
  key.lights.clear();
  key.objects.clear();
  key.geometry.clear();
  key.scene = &scene;
  key.size = options.shadow_map_size;
  key.filter = options.filter;
  key.anisotropy = options.anisotropy;
  for (const Light& light : scene.lights)
    key.lights.insert(key.lights.end(),
                      {float(light.type), light.position.x, light.position.y, light.position.z,
                       light.direction.x, light.direction.y, light.direction.z, light.cos_outer});
  for (const Object& object : scene.objects) {
    const float* m = &object.model[0][0];
    key.objects.insert(key.objects.end(), m, m + 16);
    key.geometry.push_back(object.geometry.get());
  }
}

}  // namespace facet
