// Shadow stage: the scene and its lights → one ShadowMap per light (SPEC §5), drawn by the same
// vertex, setup, bin and raster stages as the image, in a depth-only mode: one sample per texel,
// no face culling (both sides of a surface cast), and a slope-scaled depth bias so that a lit
// surface does not shadow itself.
#include "pipeline/shadow.h"

#include <algorithm>

#include "parallel/parallel_for.h"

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

namespace {

// A scene this small is drawn a face per worker: a face's vertex, setup and bin stages are too
// short to share between workers (seed.json's six faces of 5k triangles gain almost nothing from
// a second thread a face at a time), so the faces are spread over the workers instead, and
// every face's tiles then go through one parallel raster pass. Larger scenes are drawn a face at
// a time by every worker, and keep one face's geometry in memory, not six.
constexpr size_t kFacesAtOnceTriangles = 16384;

// The stages before the raster, for one face: into `work`, with `threads` workers.
void prepare_face(const SceneData& scene, const RenderOptions& options, const ShadowMap& map,
                  ShadowFace& face, int threads, ShadowWork& shared, GeometryPass& work) {
  static const FrameLighting unlit;  // depth only
  run_geometry_pass(scene, unlit, shadow_face_view(map, face), shared.texture_views, options.filter,
                    options.anisotropy, threads, work);
  // Drawn straight into the face's own storage (kept from the last frame), tile by tile; only
  // tiles that some triangle touches are cleared and drawn (ShadowFace::tile_drawn).
  static_assert(kShadowTile == kTileSize);
  face.tiles_x = work.bins.tiles_x;
  const size_t tiles = work.bins.triangles.size();
  if (face.depth.size() != (tiles + 1) * kTilePixels) {
    face.depth.resize((tiles + 1) * kTilePixels);
    std::fill_n(&face.depth[tiles * kTilePixels], kTilePixels, 1.0f);  // the undrawn tiles' depth
  }
  face.tile_drawn.resize(tiles);
  face.tile_offset.resize(tiles);
  for (size_t tile = 0; tile < tiles; ++tile) {
    face.tile_drawn[tile] = !work.bins.triangles[tile].empty();
    face.tile_offset[tile] = int32_t((face.tile_drawn[tile] ? tile : tiles) * kTilePixels);
  }
}

// Appends the drawn tiles of `face` (drawn as work.faces[index]).
void list_drawn_tiles(const ShadowFace& face, int index, ShadowWork& work) {
  for (size_t tile = 0; tile < face.tile_drawn.size(); ++tile)
    if (face.tile_drawn[tile]) work.drawn_tiles.push_back({index, int(tile)});
}

// Rasterizes work.drawn_tiles, fullest bin first, so that no worker is left with a long tile
// at the end; each tile is independent, so the order changes no texel.
void raster_drawn_tiles(int threads, int size, ShadowWork& work, int first_face) {
  std::sort(work.drawn_tiles.begin(), work.drawn_tiles.end(),
            [&](const ShadowWork::DrawnTile& a, const ShadowWork::DrawnTile& b) {
              const size_t na = work.faces[a.face].bins.triangles[a.tile].size();
              const size_t nb = work.faces[b.face].bins.triangles[b.tile].size();
              return na != nb ? na > nb : (a.face != b.face ? a.face < b.face : a.tile < b.tile);
            });
  parallel_for(int(work.drawn_tiles.size()), threads, [&](int i) {
    const ShadowWork::DrawnTile drawn = work.drawn_tiles[i];
    const GeometryPass& face_work = work.faces[drawn.face];
    ShadowFace& face = *work.face_list[size_t(first_face + drawn.face)];
    run_raster_tile(drawn.tile, face_work.bins, face_work.triangles, face_work.shading, size, size,
                    tile_samples(drawn.tile, face.tiles_x, 1, nullptr,
                                 &face.depth[size_t(drawn.tile) * kTilePixels]));
  });
}

}  // namespace

bool run_shadow_maps(const SceneData& scene, const std::vector<ShadowMap>& planned,
                     const RenderOptions& options, int threads, ShadowWork& work, ShadowMapSet& set,
                     AlongsideTask alongside) {
  const int size = options.shadow_map_size;
  // Alpha-tested surfaces cut their shadows too (SPEC §4), sampled as the image samples them.
  make_texture_views(scene.textures, work.texture_views);
  set.maps.resize(planned.size());
  work.face_list.clear();
  work.face_maps.clear();
  for (size_t l = 0; l < planned.size(); ++l) {
    ShadowMap& map = set.maps[l];
    adopt_shadow_plan(planned[l], map);
    for (ShadowFace& face : map.faces) {
      work.face_list.push_back(&face);
      work.face_maps.push_back(&map);
    }
  }
  const int faces = int(work.face_list.size());
  if (scene.triangle_count() <= kFacesAtOnceTriangles) {
    if (int(work.faces.size()) < faces) work.faces.resize(faces);
    // The costliest faces first, judged by the triangles each had last frame: the faces of one
    // light differ many times over (the face a model fills against the empty ones), and a
    // costly face taken last would leave the other workers idle.
    // Task `faces` is the alongside work, costed as a face of every triangle.
    const int tasks = faces + (alongside.run ? 1 : 0);
    work.face_order.resize(tasks);
    for (int f = 0; f < tasks; ++f) work.face_order[f] = f;
    auto cost = [&](int task) {
      return task == faces ? scene.triangle_count() : work.faces[task].triangles.size();
    };
    std::sort(work.face_order.begin(), work.face_order.end(), [&](int a, int b) {
      const size_t na = cost(a), nb = cost(b);
      return na != nb ? na > nb : a < b;
    });
    parallel_for(tasks, threads, [&](int i) {
      const int f = work.face_order[i];
      if (f == faces)
        alongside.run(alongside.context);
      else
        prepare_face(scene, options, *work.face_maps[f], *work.face_list[f], 1, work,
                     work.faces[f]);
    });
    work.drawn_tiles.clear();
    for (int f = 0; f < faces; ++f) list_drawn_tiles(*work.face_list[f], f, work);
    raster_drawn_tiles(threads, size, work, 0);
    set.refresh_views();
    return alongside.run != nullptr;
  }
  if (work.faces.empty()) work.faces.resize(1);
  for (int f = 0; f < faces; ++f) {
    prepare_face(scene, options, *work.face_maps[f], *work.face_list[f], threads, work,
                 work.faces[0]);
    work.drawn_tiles.clear();
    list_drawn_tiles(*work.face_list[f], 0, work);
    raster_drawn_tiles(threads, size, work, f);
  }
  set.refresh_views();
  return false;
}

void shadow_map_key(const SceneData& scene, const std::vector<Light>& lights,
                    const RenderOptions& options, ShadowMapKey& key) {
  key.lights.clear();
  key.objects.clear();
  key.geometry.clear();
  key.scene = &scene;
  key.size = options.shadow_map_size;
  key.filter = options.filter;
  key.anisotropy = options.anisotropy;
  for (const Light& light : lights)
    key.lights.insert(key.lights.end(),
                      {float(light.type), light.position.x, light.position.y, light.position.z,
                       light.direction.x, light.direction.y, light.direction.z, light.cos_outer});
  for (const Object& object : scene.objects) {
    const float* m = &object.model[0][0];
    key.objects.insert(key.objects.end(), m, m + 16);
    key.objects.push_back(object.visible ? 1.0f : 0.0f);
    key.geometry.push_back(object.geometry.get());
  }
}

}  // namespace facet
