// The CUDA backend: kernels for the stages of SPEC §6 over the shared FACET_HD maths, and the
// host code that uploads the scene once and runs the kernels of one frame in order.
//
// Per pass (the image, or one shadow-map face):
//   vertex   one thread per vertex: transform_vertex (or the clip position only, depth passes)
//   setup    one thread per source triangle: setup_triangle into kMaxPieces slots of its own,
//            then an exclusive scan of the piece counts and a compaction, which keeps the
//            pieces in submission order
//   bin      one thread per piece: the tiles its bounding box touches, counted, scanned and
//            written as (tile, piece) pairs, then a stable radix sort by tile — each tile's
//            pieces stay in submission order, which makes the image the CPU's
//   raster   one block per 64×64 tile, 16 pixels per thread, the tile's pieces staged through
//            shared memory in order; coverage, alpha test and depth as raster.h computes them
//   shade    one thread per pixel: shade_visible_pixel with shadow maps or BVH rays
//   resolve  one thread per output pixel: resolve_pixel
#include <cuda_runtime.h>

#include <chrono>
#include <cub/device/device_radix_sort.cuh>
#include <cub/device/device_reduce.cuh>
#include <cub/device/device_scan.cuh>
#include <stdexcept>
#include <string>
#include <vector>

#include "cuda/cuda_renderer.h"
#include "pipeline/frame.h"
#include "pipeline/raster.h"
#include "pipeline/resolve_pixel.h"
#include "pipeline/shade_pixel.h"
#include "pipeline/stages.h"
#include "shading/bvh.h"
#include "shading/shadow_ray.h"
#include "shading/shadow_source.h"

namespace facet {
namespace {

void check(cudaError_t error, const char* what) {
  if (error != cudaSuccess)
    throw std::runtime_error(std::string("CUDA: ") + what + ": " + cudaGetErrorString(error));
}

// A device array that only grows: steady-state frames allocate nothing.
template <typename T>
class DeviceArray {
 public:
  DeviceArray() = default;
  DeviceArray(const DeviceArray&) = delete;
  DeviceArray& operator=(const DeviceArray&) = delete;
  DeviceArray(DeviceArray&& other) noexcept
      : data_(other.data_), size_(other.size_), capacity_(other.capacity_) {
    other.data_ = nullptr;
    other.size_ = other.capacity_ = 0;
  }
  ~DeviceArray() {
    if (data_) cudaFree(data_);
  }
  void resize(size_t n) {
    if (n > capacity_) {
      if (data_) check(cudaFree(data_), "cudaFree");
      data_ = nullptr;
      check(cudaMalloc(&data_, n * sizeof(T)), "cudaMalloc");
      capacity_ = n;
    }
    size_ = n;
  }
  void upload(const T* host, size_t n) {
    resize(n);
    if (n) check(cudaMemcpy(data_, host, n * sizeof(T), cudaMemcpyHostToDevice), "upload");
  }
  void upload(const std::vector<T>& host) { upload(host.data(), host.size()); }
  void download(T* host, size_t n) const {
    if (n) check(cudaMemcpy(host, data_, n * sizeof(T), cudaMemcpyDeviceToHost), "download");
  }
  T* data() { return data_; }
  const T* data() const { return data_; }
  size_t size() const { return size_; }

 private:
  T* data_ = nullptr;
  size_t size_ = 0, capacity_ = 0;
};

unsigned blocks_for(size_t n, unsigned threads) {
  return unsigned((n + threads - 1) / threads);
}
constexpr unsigned kThreads = 256;

// ---- kernels ----------------------------------------------------------------------------------

struct VertexInputs {
  const glm::vec3* positions;
  const glm::vec3* normals;
  const glm::vec4* tangents;
  const uint32_t* vertex_object;
  const ObjectTransform* transforms;
  glm::mat4 view_projection;
  bool depth_only;
};

__global__ void vertex_kernel(VertexInputs in, size_t count, glm::vec4* clip, glm::vec3* world,
                              glm::vec3* normal, glm::vec4* tangent) {
  const size_t i = size_t(blockIdx.x) * blockDim.x + threadIdx.x;
  if (i >= count) return;
  const ObjectTransform& o = in.transforms[in.vertex_object[i]];
  if (in.depth_only) {  // as run_vertex: the clip position only
    clip[i] = in.view_projection * (o.model * glm::vec4(in.positions[i], 1.0f));
    return;
  }
  const TransformedVertex v =
      transform_vertex(o, in.view_projection, in.positions[i], in.normals[i], in.tangents[i]);
  clip[i] = v.clip;
  world[i] = v.world;
  normal[i] = v.normal;
  tangent[i] = v.tangent;
}

struct SetupInputs {
  const uint32_t* indices;            // 3 per triangle, into the scene's vertex arrays
  const uint32_t* triangle_material;  // scene material
  const uint32_t* triangle_object;
  const ObjectTransform* transforms;
  const Material* materials;
  const glm::vec4* clip;
  SetupParams params;
};

__global__ void setup_kernel(SetupInputs in, size_t count, TriangleSetup* slots,
                             TriangleAttributes* slot_attributes, uint32_t* piece_count,
                             uint32_t* survived) {
  const size_t t = size_t(blockIdx.x) * blockDim.x + threadIdx.x;
  if (t >= count) return;
  SourceTriangle source;
  for (int k = 0; k < 3; ++k) source.v[k] = in.indices[t * 3 + k];
  source.material = in.triangle_material[t];
  source.mirrored = in.transforms[in.triangle_object[t]].mirrored;
  source.alpha_tested = in.materials[source.material].alpha_tested();
  const glm::vec4 clip[3] = {in.clip[source.v[0]], in.clip[source.v[1]], in.clip[source.v[2]]};
  bool kept;
  piece_count[t] =
      uint32_t(setup_triangle(clip, source, uint32_t(t), in.params, slots + t * kMaxPieces,
                              slot_attributes + t * kMaxPieces, kept));
  survived[t] = kept;
}

__global__ void compact_kernel(size_t count, const TriangleSetup* slots,
                               const TriangleAttributes* slot_attributes,
                               const uint32_t* piece_count, const uint32_t* piece_offset,
                               TriangleSetup* setups, TriangleAttributes* attributes) {
  const size_t t = size_t(blockIdx.x) * blockDim.x + threadIdx.x;
  if (t >= count) return;
  for (uint32_t k = 0; k < piece_count[t]; ++k) {
    setups[piece_offset[t] + k] = slots[t * kMaxPieces + k];
    attributes[piece_offset[t] + k] = slot_attributes[t * kMaxPieces + k];
  }
}

// The tiles of a piece's bounding box, as run_bin counts them.
__device__ inline uint32_t tiles_of(const TriangleSetup& t) {
  return uint32_t(t.max_x / kTileSize - t.min_x / kTileSize + 1) *
         uint32_t(t.max_y / kTileSize - t.min_y / kTileSize + 1);
}

__global__ void tile_count_kernel(size_t count, const TriangleSetup* setups, uint32_t* tiles) {
  const size_t i = size_t(blockIdx.x) * blockDim.x + threadIdx.x;
  if (i < count) tiles[i] = tiles_of(setups[i]);
}

__global__ void tile_pairs_kernel(size_t count, const TriangleSetup* setups, const uint32_t* offset,
                                  int tiles_x, uint32_t* keys, uint32_t* values) {
  const size_t i = size_t(blockIdx.x) * blockDim.x + threadIdx.x;
  if (i >= count) return;
  const TriangleSetup& t = setups[i];
  uint32_t out = offset[i];
  for (int ty = t.min_y / kTileSize; ty <= t.max_y / kTileSize; ++ty)
    for (int tx = t.min_x / kTileSize; tx <= t.max_x / kTileSize; ++tx) {
      keys[out] = uint32_t(ty * tiles_x + tx);
      values[out++] = uint32_t(i);
    }
}

// Each tile's range [begin, end) in the sorted pairs; tiles with no pair keep begin = end = 0.
__global__ void tile_ranges_kernel(size_t count, const uint32_t* keys, uint32_t* begin,
                                   uint32_t* end) {
  const size_t i = size_t(blockIdx.x) * blockDim.x + threadIdx.x;
  if (i >= count) return;
  if (i == 0 || keys[i] != keys[i - 1]) begin[keys[i]] = uint32_t(i);
  if (i + 1 == count || keys[i] != keys[i + 1]) end[keys[i]] = uint32_t(i + 1);
}

__global__ void tile_drawn_kernel(size_t tiles, const uint32_t* begin, const uint32_t* end,
                                  uint8_t* drawn) {
  const size_t i = size_t(blockIdx.x) * blockDim.x + threadIdx.x;
  if (i < tiles) drawn[i] = end[i] > begin[i];
}

struct RasterInputs {
  int width, height, tiles_x;
  SamplePattern pattern;
  const uint32_t* tile_begin;
  const uint32_t* tile_end;
  const uint32_t* tile_pieces;  // piece ids, sorted by tile
  const TriangleSetup* setups;
  ShadingData alpha;  // for alpha-tested pieces
};

constexpr int kRasterThreads = 256;
constexpr int kPixelsPerThread = kTileSize * kTileSize / kRasterThreads;
constexpr int kRasterBatch = 64;  // pieces staged in shared memory at a time

// One tile per block. Each thread owns 16 pixels and walks the tile's pieces in order, so the
// depth test LESS with ties kept by the earlier piece is exactly the CPU's.
template <bool kWithIds>
__global__ void __launch_bounds__(kRasterThreads)
    raster_kernel(RasterInputs in, uint32_t* out_ids, float* out_depth) {
  __shared__ TriangleSetup batch[kRasterBatch];
  __shared__ uint32_t batch_ids[kRasterBatch];
  const int tile = int(blockIdx.x);
  const int x0 = (tile % in.tiles_x) * kTileSize, y0 = (tile / in.tiles_x) * kTileSize;
  const int samples = in.pattern.count;
  float depth[kPixelsPerThread][8];
  uint32_t ids[kPixelsPerThread][8];
  for (int p = 0; p < kPixelsPerThread; ++p)
    for (int s = 0; s < samples; ++s) {
      depth[p][s] = 1.0f;
      ids[p][s] = kNoTriangle;
    }
  const uint32_t begin = in.tile_begin[tile], end = in.tile_end[tile];
  for (uint32_t base = begin; base < end; base += kRasterBatch) {
    const int n = int(min(uint32_t(kRasterBatch), end - base));
    __syncthreads();
    for (int i = threadIdx.x; i < n; i += blockDim.x) {
      batch_ids[i] = in.tile_pieces[base + i];
      batch[i] = in.setups[batch_ids[i]];
    }
    __syncthreads();
    for (int j = 0; j < n; ++j) {
      const TriangleSetup& t = batch[j];
      for (int p = 0; p < kPixelsPerThread; ++p) {
        const int q = int(threadIdx.x) + p * kRasterThreads;
        const int x = x0 + q % kTileSize, y = y0 + q / kTileSize;
        if (x < t.min_x || x > t.max_x || y < t.min_y || y > t.max_y) continue;
        const unsigned mask = sample_coverage(t, x, y, in.pattern);
        if (!mask) continue;
        if ((t.flags & kAlphaTested) && !alpha_passes(in.alpha, batch_ids[j], t, x, y)) continue;
        const float z = depth_in_row(t, depth_row(t, y), x);
        for (int s = 0; s < samples; ++s) {
          if (!(mask & (1u << s))) continue;
          const float zs = z + sample_depth_offset(t, in.pattern, s);
          if (zs < depth[p][s]) {
            depth[p][s] = zs;
            ids[p][s] = batch_ids[j];
          }
        }
      }
    }
  }
  for (int p = 0; p < kPixelsPerThread; ++p) {
    const int q = int(threadIdx.x) + p * kRasterThreads;
    const int x = x0 + q % kTileSize, y = y0 + q / kTileSize;
    if (x >= in.width || y >= in.height) continue;
    // The image's samples are one grid; a shadow face (depth only) is stored tile after tile
    // (ShadowFace::depth).
    const size_t i =
        kWithIds ? (size_t(y) * in.width + x) * samples : size_t(tile) * kTilePixels + size_t(q);
    for (int s = 0; s < samples; ++s) {
      out_depth[i + s] = depth[p][s];
      if (kWithIds) out_ids[i + s] = ids[p][s];
    }
  }
}

struct ShadeKernelInputs {
  ShadingData data;
  const TriangleSetup* setups;
  const uint32_t* ids;
  int width, height, samples;
  glm::vec3 background;
  ShadowSource shadows;
};

__global__ void shade_kernel(ShadeKernelInputs in, glm::vec3* linear) {
  const int x = int(blockIdx.x * blockDim.x + threadIdx.x);
  const int y = int(blockIdx.y * blockDim.y + threadIdx.y);
  if (x >= in.width || y >= in.height) return;
  const size_t pixel = size_t(y) * in.width + x;
  const uint32_t* ids = in.ids + pixel * in.samples;
  const ShadingData& d = in.data;
  const BvhShadows& rays = in.shadows.bvh;
  auto trace_ray = [&](int light, glm::vec3 p, glm::vec3 n) -> float {
    ShadowRay ray;
    if (!shadow_ray(d.lights[light], p, n, rays.ray_offset, ray)) return 1.0f;
    auto opaque = [&](uint32_t triangle, float u, float v) {
      const uint32_t* c = rays.indices + size_t(triangle) * 3;
      return shadow_hit_opaque(d.materials[rays.triangle_material[triangle]], d.textures,
                               rays.uvs[c[0]], rays.uvs[c[1]], rays.uvs[c[2]], u, v);
    };
    return bvh_occluded(rays.bvh, ray.origin, ray.direction, ray.t_max, opaque) ? 0.0f : 1.0f;
  };
  auto visibility = [&](int light, glm::vec3 p, glm::vec3 n) {
    return shadow_source_visibility(in.shadows, light, p, n, trace_ray);
  };
  linear[pixel] =
      shade_visible_pixel(d, in.setups, ids, in.samples, x, y, in.background, visibility);
}

__global__ void background_kernel(size_t count, glm::vec3 background, glm::vec3* linear) {
  const size_t i = size_t(blockIdx.x) * blockDim.x + threadIdx.x;
  if (i < count) linear[i] = background;
}

__global__ void resolve_kernel(ResolveTarget target, int height) {
  const int x = int(blockIdx.x * blockDim.x + threadIdx.x);
  const int y = int(blockIdx.y * blockDim.y + threadIdx.y);
  if (x < target.width && y < height) resolve_pixel(target, x, y);
}

void check_launch(const char* what) {
  check(cudaGetLastError(), what);
}

// ---- host side --------------------------------------------------------------------------------

// The scene as uploaded: every object's vertices and triangles in scene order (no object is
// culled on the GPU; setup rejects its triangles one by one), materials, lights and textures.
struct DeviceScene {
  const SceneData* uploaded_from = nullptr;
  std::vector<const MeshGeometry*> geometry;  // what the arrays hold, to notice a change
  size_t vertex_count = 0, triangle_count = 0;
  DeviceArray<glm::vec3> positions, normals;
  DeviceArray<glm::vec2> uvs;
  DeviceArray<glm::vec3> colors;  // empty when no mesh has vertex colours
  DeviceArray<glm::vec4> tangents;
  DeviceArray<uint32_t> vertex_object, indices, triangle_material, triangle_object;
  DeviceArray<glm::vec4> texels;
  DeviceArray<TextureView> textures;
  DeviceArray<Material> materials;
  DeviceArray<Light> lights;
  DeviceArray<ObjectTransform> transforms;
  std::vector<glm::vec3> world_positions;  // host, for the BVH
  std::vector<uint32_t> host_indices;
};

// The working arrays of one pass; the image pass and the shadow passes have one each.
struct PassBuffers {
  DeviceArray<glm::vec4> clip, tangent;
  DeviceArray<glm::vec3> world, normal;
  DeviceArray<TriangleSetup> slots, setups;
  DeviceArray<TriangleAttributes> slot_attributes, attributes;
  DeviceArray<uint32_t> piece_count, piece_offset, survived, tile_count, tile_offset;
  DeviceArray<uint32_t> keys, values, sorted_keys, sorted_values, tile_begin, tile_end;
  DeviceArray<uint8_t> scratch;  // cub's temporary storage
  DeviceArray<uint32_t> reduced;
  int tiles_x = 0, tiles_y = 0;
  size_t pieces = 0;
};

struct DeviceShadowFace {
  DeviceArray<float> depth;
  DeviceArray<uint8_t> tile_drawn;
};

double elapsed_ms(std::chrono::steady_clock::time_point since) {
  check(cudaDeviceSynchronize(), "kernel");
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - since)
      .count();
}

}  // namespace

struct CudaRenderer::Impl {
  DeviceScene scene;
  PassBuffers image_pass, shadow_pass;
  DeviceArray<uint32_t> ids;
  DeviceArray<float> depth;
  DeviceArray<glm::vec3> linear;
  DeviceArray<uint8_t> rgba8;
  DeviceArray<float> out_depth, out_linear;
  DeviceArray<SrgbTables> srgb;
  std::vector<std::vector<DeviceShadowFace>> shadow_faces;  // per light, per face
  std::vector<ShadowMap> shadow_plans;
  DeviceArray<ShadowMapView> shadow_views;
  Bvh bvh;
  DeviceArray<BvhNode> bvh_nodes;
  DeviceArray<BvhTriangle> bvh_triangles;
  DeviceArray<uint32_t> bvh_ids;
  ShadowMapKey bvh_key;
  bool bvh_valid = false;
  float ray_offset = 0.0f;

  void upload_scene(const SceneData& s);
  void upload_frame_constants(const SceneData& s, const FramePlan& plan);
  size_t run_pass(const FrameView& view, PassBuffers& pass, FrameStats* stats);
  size_t scan(PassBuffers& pass, const uint32_t* counts, uint32_t* offsets, size_t n);
  void draw_shadow_maps(const std::vector<ShadowMap>& planned, const RenderOptions& options,
                        FrameStats& stats);
  void update_bvh(const SceneData& s, const RenderOptions& options);
  ShadingData shading_data(PassBuffers& pass, const FrameView& view, const RenderOptions& o,
                           const FrameLighting& lighting);
};

void CudaRenderer::Impl::upload_scene(const SceneData& s) {
  // A hidden object's vertices stay (vertex_object keeps its meaning), its triangles are left out;
  // it is keyed as no geometry, so that showing or hiding it uploads again.
  std::vector<const MeshGeometry*> geometry;
  for (const Object& object : s.objects)
    geometry.push_back(object.visible ? object.geometry.get() : nullptr);
  if (scene.uploaded_from == &s && scene.geometry == geometry) return;
  std::vector<glm::vec3> positions, normals;
  std::vector<glm::vec2> uvs;
  std::vector<glm::vec3> colors;  // white for meshes without, where any mesh has them
  const bool colored = s.has_vertex_colors();
  std::vector<glm::vec4> tangents;
  std::vector<uint32_t> vertex_object, indices, triangle_material, triangle_object;
  for (size_t o = 0; o < s.objects.size(); ++o) {
    const Object& object = s.objects[o];
    const MeshGeometry& mesh = *object.geometry;
    const uint32_t base = uint32_t(positions.size());
    positions.insert(positions.end(), mesh.positions.begin(), mesh.positions.end());
    normals.insert(normals.end(), mesh.normals.begin(), mesh.normals.end());
    uvs.insert(uvs.end(), mesh.uvs.begin(), mesh.uvs.end());
    if (colored && mesh.colors.empty())
      colors.insert(colors.end(), mesh.positions.size(), glm::vec3(1.0f));
    if (colored) colors.insert(colors.end(), mesh.colors.begin(), mesh.colors.end());
    tangents.insert(tangents.end(), mesh.tangents.begin(), mesh.tangents.end());
    vertex_object.insert(vertex_object.end(), mesh.positions.size(), uint32_t(o));
    if (!object.visible) continue;
    for (uint32_t index : mesh.indices) indices.push_back(base + index);
    for (uint32_t slot : mesh.triangle_material)
      triangle_material.push_back(uint32_t(object.materials[slot]));
    triangle_object.insert(triangle_object.end(), mesh.indices.size() / 3, uint32_t(o));
  }
  scene.positions.upload(positions);
  scene.normals.upload(normals);
  scene.uvs.upload(uvs);
  scene.colors.upload(colors);
  scene.tangents.upload(tangents);
  scene.vertex_object.upload(vertex_object);
  scene.indices.upload(indices);
  scene.triangle_material.upload(triangle_material);
  scene.triangle_object.upload(triangle_object);
  scene.vertex_count = positions.size();
  scene.triangle_count = indices.size() / 3;
  scene.host_indices = std::move(indices);

  // Every level of every texture in one array; the views point into it.
  size_t texel_count = 0;
  for (const Texture& t : s.textures)
    for (const TextureLevel& level : t.levels) texel_count += level.texels.size();
  scene.texels.resize(texel_count);
  std::vector<TextureView> views(s.textures.size());
  size_t at = 0;
  for (size_t i = 0; i < s.textures.size(); ++i) {
    views[i] = texture_view(s.textures[i]);
    for (int l = 0; l < views[i].level_count; ++l) {
      const TextureLevel& level = s.textures[i].levels[l];
      check(cudaMemcpy(scene.texels.data() + at, level.texels.data(),
                       level.texels.size() * sizeof(glm::vec4), cudaMemcpyHostToDevice),
            "texture upload");
      views[i].levels[l].texels = scene.texels.data() + at;
      at += level.texels.size();
    }
  }
  scene.textures.upload(views);
  scene.uploaded_from = &s;
  scene.geometry = std::move(geometry);
  bvh_valid = false;
}

// Materials, lights and model matrices may change between frames (the viewer moves lights);
// they are small, so they travel every frame.
void CudaRenderer::Impl::upload_frame_constants(const SceneData& s, const FramePlan& plan) {
  scene.materials.upload(s.materials);
  scene.lights.upload(plan.lighting.lights);
  std::vector<ObjectTransform> transforms;
  for (const Object& object : s.objects) transforms.push_back(object_transform(object.model));
  scene.transforms.upload(transforms);
}

// Exclusive prefix sum of counts[0..n) into offsets; returns the total (n > 0).
size_t CudaRenderer::Impl::scan(PassBuffers& pass, const uint32_t* counts, uint32_t* offsets,
                                size_t n) {
  size_t bytes = 0;
  check(cub::DeviceScan::ExclusiveSum(nullptr, bytes, counts, offsets, n), "scan");
  pass.scratch.resize(bytes);
  check(cub::DeviceScan::ExclusiveSum(pass.scratch.data(), bytes, counts, offsets, n), "scan");
  uint32_t last[2];
  check(cudaMemcpy(&last[0], offsets + n - 1, sizeof(uint32_t), cudaMemcpyDeviceToHost), "scan");
  check(cudaMemcpy(&last[1], counts + n - 1, sizeof(uint32_t), cudaMemcpyDeviceToHost), "scan");
  return size_t(last[0]) + last[1];
}

ShadingData CudaRenderer::Impl::shading_data(PassBuffers& pass, const FrameView& view,
                                             const RenderOptions& o,
                                             const FrameLighting& lighting) {
  ShadingData d = frame_shading_data(lighting, view, o.filter, o.anisotropy);
  d.world = pass.world.data();
  d.normal = pass.normal.data();
  d.tangent = pass.tangent.data();
  d.uv = scene.uvs.data();
  d.color = scene.colors.size() ? scene.colors.data() : nullptr;
  d.attributes = pass.attributes.data();
  d.materials = scene.materials.data();
  d.textures = scene.textures.data();
  d.lights = scene.lights.data();
  return d;
}

// vertex → setup → bin → raster of one pass into `ids` (null: depth only) and `depth`. Returns
// the number of pieces; per-stage times go to `stats` when given.
size_t CudaRenderer::Impl::run_pass(const FrameView& view, PassBuffers& pass, FrameStats* stats) {
  using Clock = std::chrono::steady_clock;
  const size_t nv = scene.vertex_count, nt = scene.triangle_count;
  Clock::time_point t = Clock::now();
  pass.clip.resize(nv);
  if (!view.depth_only) {
    pass.world.resize(nv);
    pass.normal.resize(nv);
    pass.tangent.resize(nv);
  }
  if (nv) {
    const VertexInputs in{scene.positions.data(),  scene.normals.data(),
                          scene.tangents.data(),   scene.vertex_object.data(),
                          scene.transforms.data(), view.view_projection,
                          view.depth_only};
    vertex_kernel<<<blocks_for(nv, kThreads), kThreads>>>(
        in, nv, pass.clip.data(), pass.world.data(), pass.normal.data(), pass.tangent.data());
    check_launch("vertex kernel");
  }
  if (stats) stats->vertex_ms = elapsed_ms(t);

  t = Clock::now();
  pass.slots.resize(nt * kMaxPieces);
  pass.slot_attributes.resize(nt * kMaxPieces);
  pass.piece_count.resize(nt);
  pass.piece_offset.resize(nt);
  pass.survived.resize(nt);
  pass.pieces = 0;
  if (nt) {
    const SetupInputs in{
        scene.indices.data(),    scene.triangle_material.data(), scene.triangle_object.data(),
        scene.transforms.data(), scene.materials.data(),         pass.clip.data(),
        setup_params(view)};
    setup_kernel<<<blocks_for(nt, kThreads), kThreads>>>(
        in, nt, pass.slots.data(), pass.slot_attributes.data(), pass.piece_count.data(),
        pass.survived.data());
    check_launch("setup kernel");
    pass.pieces = scan(pass, pass.piece_count.data(), pass.piece_offset.data(), nt);
    pass.setups.resize(pass.pieces);
    pass.attributes.resize(pass.pieces);
    compact_kernel<<<blocks_for(nt, kThreads), kThreads>>>(
        nt, pass.slots.data(), pass.slot_attributes.data(), pass.piece_count.data(),
        pass.piece_offset.data(), pass.setups.data(), pass.attributes.data());
    check_launch("compact kernel");
    if (stats) {
      size_t bytes = 0;
      pass.reduced.resize(1);
      check(cub::DeviceReduce::Sum(nullptr, bytes, pass.survived.data(), pass.reduced.data(), nt),
            "reduce");
      pass.scratch.resize(bytes);
      check(cub::DeviceReduce::Sum(pass.scratch.data(), bytes, pass.survived.data(),
                                   pass.reduced.data(), nt),
            "reduce");
      uint32_t survived = 0;
      pass.reduced.download(&survived, 1);
      stats->triangles_after_cull = survived;
      stats->triangles_after_clip = pass.pieces;
    }
  }
  if (stats) stats->setup_ms = elapsed_ms(t);

  t = Clock::now();
  pass.tiles_x = (view.width + kTileSize - 1) / kTileSize;
  pass.tiles_y = (view.height + kTileSize - 1) / kTileSize;
  const size_t tiles = size_t(pass.tiles_x) * pass.tiles_y;
  pass.tile_begin.resize(tiles);
  pass.tile_end.resize(tiles);
  check(cudaMemset(pass.tile_begin.data(), 0, tiles * sizeof(uint32_t)), "memset");
  check(cudaMemset(pass.tile_end.data(), 0, tiles * sizeof(uint32_t)), "memset");
  if (pass.pieces) {
    const size_t np = pass.pieces;
    pass.tile_count.resize(np);
    pass.tile_offset.resize(np);
    tile_count_kernel<<<blocks_for(np, kThreads), kThreads>>>(np, pass.setups.data(),
                                                              pass.tile_count.data());
    check_launch("tile count kernel");
    const size_t pairs = scan(pass, pass.tile_count.data(), pass.tile_offset.data(), np);
    pass.keys.resize(pairs);
    pass.values.resize(pairs);
    pass.sorted_keys.resize(pairs);
    pass.sorted_values.resize(pairs);
    tile_pairs_kernel<<<blocks_for(np, kThreads), kThreads>>>(np, pass.setups.data(),
                                                              pass.tile_offset.data(), pass.tiles_x,
                                                              pass.keys.data(), pass.values.data());
    check_launch("tile pairs kernel");
    int end_bit = 1;
    while ((size_t(1) << end_bit) < tiles) ++end_bit;
    size_t bytes = 0;
    check(cub::DeviceRadixSort::SortPairs(nullptr, bytes, pass.keys.data(), pass.sorted_keys.data(),
                                          pass.values.data(), pass.sorted_values.data(), pairs, 0,
                                          end_bit),
          "sort");
    pass.scratch.resize(bytes);
    check(cub::DeviceRadixSort::SortPairs(pass.scratch.data(), bytes, pass.keys.data(),
                                          pass.sorted_keys.data(), pass.values.data(),
                                          pass.sorted_values.data(), pairs, 0, end_bit),
          "sort");
    tile_ranges_kernel<<<blocks_for(pairs, kThreads), kThreads>>>(
        pairs, pass.sorted_keys.data(), pass.tile_begin.data(), pass.tile_end.data());
    check_launch("tile ranges kernel");
  }
  if (stats) stats->bin_ms = elapsed_ms(t);
  return pass.pieces;
}

void CudaRenderer::Impl::draw_shadow_maps(const std::vector<ShadowMap>& planned,
                                          const RenderOptions& options, FrameStats& stats) {
  shadow_plans.resize(planned.size());
  shadow_faces.resize(planned.size());
  std::vector<ShadowMapView> views(planned.size());
  const int size = options.shadow_map_size;
  for (size_t l = 0; l < planned.size(); ++l) {
    ShadowMap& plan = shadow_plans[l];
    plan = planned[l];
    shadow_faces[l].resize(plan.faces.size());
    for (size_t f = 0; f < plan.faces.size(); ++f) {
      ShadowFace& face = plan.faces[f];
      const FrameView view = shadow_face_view(plan, face);
      run_pass(view, shadow_pass, nullptr);
      const ShadingData alpha = shading_data(shadow_pass, view, options, FrameLighting{});
      DeviceShadowFace& target = shadow_faces[l][f];
      const size_t tiles = size_t(shadow_pass.tiles_x) * shadow_pass.tiles_y;
      target.depth.resize(tiles * kTilePixels);  // tile after tile, as ShadowFace::depth
      target.tile_drawn.resize(tiles);
      RasterInputs in{size,
                      size,
                      shadow_pass.tiles_x,
                      sample_pattern(1),
                      shadow_pass.tile_begin.data(),
                      shadow_pass.tile_end.data(),
                      shadow_pass.sorted_values.data(),
                      shadow_pass.setups.data(),
                      alpha};
      raster_kernel<false><<<unsigned(tiles), kRasterThreads>>>(in, nullptr, target.depth.data());
      check_launch("shadow raster kernel");
      tile_drawn_kernel<<<blocks_for(tiles, kThreads), kThreads>>>(
          tiles, shadow_pass.tile_begin.data(), shadow_pass.tile_end.data(),
          target.tile_drawn.data());
      check_launch("tile drawn kernel");
      face.tiles_x = shadow_pass.tiles_x;
    }
    views[l] = shadow_map_view(plan);  // host pointers of the plan (empty): replaced below
    for (size_t f = 0; f < plan.faces.size(); ++f) {
      views[l].faces[f].depth = shadow_faces[l][f].depth.data();
      views[l].faces[f].tile_drawn = shadow_faces[l][f].tile_drawn.data();
    }
    stats.shadow_faces_drawn += int(plan.faces.size());
  }
  shadow_views.upload(views);
}

void CudaRenderer::Impl::update_bvh(const SceneData& s, const RenderOptions& options) {
  ShadowMapKey key;
  shadow_map_key(s, {}, options, key);  // rays do not depend on the lights, only on the geometry
  if (bvh_valid && key == bvh_key) return;
  std::vector<glm::vec3> world;
  for (const Object& object : s.objects)
    for (const glm::vec3& p : object.geometry->positions)
      world.push_back(glm::vec3(object.model * glm::vec4(p, 1.0f)));
  bvh.build(world.data(), scene.host_indices.data(), scene.host_indices.size() / 3);
  bvh_nodes.upload(bvh.nodes);
  bvh_triangles.upload(bvh.triangles);
  bvh_ids.upload(bvh.triangle_ids);
  glm::vec3 lo, hi;
  s.world_bounds(lo, hi);
  ray_offset = shadow_ray_offset(lo, hi);
  bvh_key = std::move(key);
  bvh_valid = true;
}

CudaRenderer::CudaRenderer() {
  bool usable = false;
  const std::string status = cuda_device_status(usable);
  if (!usable) throw InputError("--backend cuda: " + status);
  impl_ = std::make_unique<Impl>();
  impl_->srgb.upload(&srgb_tables(), 1);
}

CudaRenderer::~CudaRenderer() = default;

FrameStats CudaRenderer::draw(const SceneData& s, const FramePlan& plan, Framebuffer& out) {
  using Clock = std::chrono::steady_clock;
  const RenderOptions& options = plan.options;
  Impl& d = *impl_;
  FrameStats stats = plan.stats;
  stats.threads = 1;  // one host thread drives the GPU
  const Clock::time_point frame_start = Clock::now();
  d.upload_scene(s);
  d.upload_frame_constants(s, plan);

  Clock::time_point t = Clock::now();
  if (plan.draw_shadow_maps)
    d.draw_shadow_maps(plan.shadow_maps, options, stats);
  else if (plan.shadows == ShadowMode::kRay)
    d.update_bvh(s, options);
  stats.shadow_ms = elapsed_ms(t);

  const FrameView& view = plan.view;
  PassBuffers& pass = d.image_pass;
  d.run_pass(view, pass, &stats);
  const ShadingData data = d.shading_data(pass, view, options, plan.lighting);

  t = Clock::now();
  const size_t samples = size_t(view.width) * view.height * view.samples;
  d.ids.resize(samples);
  d.depth.resize(samples);
  const size_t tiles = size_t(pass.tiles_x) * pass.tiles_y;
  const RasterInputs raster{view.width,
                            view.height,
                            pass.tiles_x,
                            sample_pattern(view.samples),
                            pass.tile_begin.data(),
                            pass.tile_end.data(),
                            pass.sorted_values.data(),
                            pass.setups.data(),
                            data};
  raster_kernel<true><<<unsigned(tiles), kRasterThreads>>>(raster, d.ids.data(), d.depth.data());
  check_launch("raster kernel");
  stats.raster_ms = elapsed_ms(t);

  t = Clock::now();
  const size_t grid_pixels = size_t(view.width) * view.height;
  d.linear.resize(grid_pixels);
  const glm::vec3 background = plan.background;
  ShadowSource shadow_source;
  shadow_source.mode = plan.shadows;
  shadow_source.maps = d.shadow_views.data();
  if (d.bvh_valid)
    shadow_source.bvh.bvh = {d.bvh_nodes.data(), d.bvh_triangles.data(), d.bvh_ids.data(),
                             uint32_t(d.bvh.nodes.size())};
  shadow_source.bvh.ray_offset = d.ray_offset;
  shadow_source.bvh.uvs = d.scene.uvs.data();
  shadow_source.bvh.indices = d.scene.indices.data();
  shadow_source.bvh.triangle_material = d.scene.triangle_material.data();
  if (pass.pieces == 0) {
    background_kernel<<<blocks_for(grid_pixels, kThreads), kThreads>>>(grid_pixels, background,
                                                                       d.linear.data());
  } else {
    const ShadeKernelInputs in{data,        pass.setups.data(), d.ids.data(), view.width,
                               view.height, view.samples,       background,   shadow_source};
    const dim3 block(16, 16), grid(blocks_for(view.width, 16), blocks_for(view.height, 16));
    shade_kernel<<<grid, block>>>(in, d.linear.data());
  }
  check_launch("shade kernel");
  stats.shade_ms = elapsed_ms(t);

  t = Clock::now();
  prepare_framebuffer(options, out);
  const size_t pixels = size_t(options.width) * options.height;
  d.rgba8.resize(pixels * 4);
  d.out_depth.resize(pixels);
  d.out_linear.resize(options.wants(Aov::kLinear) ? pixels * 3 : 0);
  ResolveTarget target{d.linear.data(),
                       d.depth.data(),
                       view.width,
                       view.samples,
                       options.ssaa,
                       options.width,
                       options.exposure,
                       d.srgb.data(),
                       d.rgba8.data(),
                       d.out_depth.data(),
                       options.wants(Aov::kLinear) ? d.out_linear.data() : nullptr};
  target.transparent = options.transparent_background;
  const dim3 block(16, 16), grid(blocks_for(options.width, 16), blocks_for(options.height, 16));
  resolve_kernel<<<grid, block>>>(target, options.height);
  check_launch("resolve kernel");
  d.rgba8.download(out.rgba8.data(), pixels * 4);
  d.out_depth.download(out.depth.data(), pixels);
  if (options.wants(Aov::kLinear)) d.out_linear.download(out.linear.data(), pixels * 3);
  stats.resolve_ms = elapsed_ms(t);
  stats.total_ms = elapsed_ms(frame_start);
  return stats;
}

std::unique_ptr<FrameBackend> make_cuda_backend() {
  return std::make_unique<CudaRenderer>();
}

std::string cuda_backend_status() {
  bool usable;
  const std::string device = cuda_device_status(usable);
  return usable ? "compiled in; GPU " + device : "compiled in; " + device;
}

std::string cuda_device_status(bool& usable) {
  usable = false;
  int count = 0;
  const cudaError_t error = cudaGetDeviceCount(&count);
  // Without libcuda (no NVIDIA driver installed) the runtime reports an insufficient driver.
  if (error == cudaErrorInsufficientDriver)
    return "no usable GPU: no NVIDIA driver, or one older than this build's CUDA " +
           std::to_string(CUDART_VERSION / 1000) + " runtime needs";
  if (error == cudaErrorNoDevice || (error == cudaSuccess && count == 0))
    return "no usable GPU: the driver reports no CUDA device";
  if (error != cudaSuccess) return std::string("no usable GPU: ") + cudaGetErrorString(error);
  cudaDeviceProp properties;
  if (cudaGetDeviceProperties(&properties, 0) != cudaSuccess) return "no usable GPU";
  if (properties.major < 9)
    return std::string(properties.name) + " is sm_" + std::to_string(properties.major) +
           std::to_string(properties.minor) + "; this build needs sm_90 or newer";
  usable = true;
  return std::string(properties.name) + " (sm_" + std::to_string(properties.major) +
         std::to_string(properties.minor) + ")";
}

}  // namespace facet
