// Ray-traced shadows: SceneData → an Embree 3 scene with one triangle geometry per object, its
// vertices moved to world space → V_i ∈ {0, 1} per (light, point) from one rtcOccluded1 ray.
// One geometry per object (not one merged mesh) so that the alpha-test filter is installed only
// on the objects whose materials need it, and so that a filter can find its triangle's uvs and
// material from (object, primID) without an extra remapping table.
#include "shading/ray_shadows.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "shading/lighting.h"
#include "shading/shadow_ray.h"

#if FACET_HAVE_EMBREE
#include <embree3/rtcore.h>
#endif

namespace facet {

#if FACET_HAVE_EMBREE

struct RayShadows::Impl {
  // What the BVH was built from; update() rebuilds when any of it differs.
  struct ObjectKey {
    const MeshGeometry* geometry;
    glm::mat4 model;
    bool alpha_tested;
    size_t triangles;
    bool visible;
    bool operator==(const ObjectKey&) const = default;
  };
  const SceneData* built_from = nullptr;
  int threads = 0;
  std::vector<ObjectKey> keys, next_keys;

  const SceneData* scene = nullptr;        // bound by update(); the filter reads it
  std::vector<TextureView> texture_views;  // of scene->textures
  RTCDevice device = nullptr;
  RTCScene rtc_scene = nullptr;
  // The filters' user data, one per alpha-tested object; reserved before the geometries take
  // pointers into it, so it never moves while they live.
  struct FilterData {
    const Impl* impl;
    size_t object;
  };
  std::vector<FilterData> filter_data;
  float offset = 0.0f;

  ~Impl() { release(); }
  void release() {
    if (rtc_scene) rtcReleaseScene(rtc_scene);
    if (device) rtcReleaseDevice(device);
    rtc_scene = nullptr;
    device = nullptr;
  }
};

namespace {

// Occlusion filter on alpha-tested objects: interpolates the hit's uv with Embree's barycentrics
// (p = (1−u−v)·v0 + u·v1 + v·v2) and rejects hits where the material's alpha is below the cutoff,
// so the ray goes on through the cut-out part.
void alpha_filter(const RTCFilterFunctionNArguments* args) {
  const auto* data = static_cast<const RayShadows::Impl::FilterData*>(args->geometryUserPtr);
  const SceneData& scene = *data->impl->scene;
  const Object& object = scene.objects[data->object];
  const MeshGeometry& mesh = *object.geometry;
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] != -1) continue;
    unsigned prim = RTCHitN_primID(args->hit, args->N, i);
    const Material& material = scene.materials[object.materials[mesh.triangle_material[prim]]];
    const uint32_t* corner = &mesh.indices[size_t(prim) * 3];
    if (!shadow_hit_opaque(material, data->impl->texture_views.data(), mesh.uvs[corner[0]],
                           mesh.uvs[corner[1]], mesh.uvs[corner[2]],
                           RTCHitN_u(args->hit, args->N, i), RTCHitN_v(args->hit, args->N, i)))
      args->valid[i] = 0;
  }
}

std::string device_error_text(RTCDevice device) {
  switch (rtcGetDeviceError(device)) {
    case RTC_ERROR_NONE:
      return "no error";
    case RTC_ERROR_OUT_OF_MEMORY:
      return "out of memory";
    case RTC_ERROR_UNSUPPORTED_CPU:
      return "unsupported CPU";
    default:
      return "error " + std::to_string(int(rtcGetDeviceError(device)));
  }
}

}  // namespace

RayShadows::RayShadows() : impl_(std::make_unique<Impl>()) {}
RayShadows::~RayShadows() = default;

bool RayShadows::update(const SceneData& scene, int threads) {
  Impl& d = *impl_;
  d.scene = &scene;
  make_texture_views(scene.textures, d.texture_views);
  std::vector<Impl::ObjectKey>& keys = d.next_keys;  // scratch: no allocation per frame
  keys.clear();
  for (const Object& object : scene.objects) {
    bool alpha_tested = false;
    for (int slot : object.materials) alpha_tested |= scene.materials[slot].alpha_tested();
    keys.push_back({object.geometry.get(), object.model, alpha_tested,
                    object.geometry->indices.size() / 3, object.visible});
  }
  if (d.rtc_scene && d.built_from == &scene && d.threads == threads && d.keys == keys) return false;

  d.release();
  d.filter_data.clear();
  d.filter_data.reserve(scene.objects.size());
  // The device's TBB pool builds the BVH; cap it at the frame's thread count (PITFALLS: Embree
  // otherwise starts a thread per core). Queries run on facet's own workers.
  std::string config = "threads=" + std::to_string(std::max(1, threads));
  d.device = rtcNewDevice(config.c_str());
  if (!d.device) throw std::runtime_error("Embree: cannot create a device (" + config + ")");
  d.rtc_scene = rtcNewScene(d.device);
  // Robust traversal is watertight at shared edges, so no light leaks between the triangles of
  // a closed occluder. High quality (spatial splits): the BVH is kept across frames and each
  // frame traces up to a ray per pixel per light through it.
  rtcSetSceneFlags(d.rtc_scene, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(d.rtc_scene, RTC_BUILD_QUALITY_HIGH);

  for (size_t o = 0; o < scene.objects.size(); ++o) {
    const Object& object = scene.objects[o];
    const MeshGeometry& mesh = *object.geometry;
    size_t triangles = mesh.indices.size() / 3;
    if (triangles == 0 || mesh.positions.empty() || !object.visible) continue;
    RTCGeometry geometry = rtcNewGeometry(d.device, RTC_GEOMETRY_TYPE_TRIANGLE);
    // Embree-owned copies, so the BVH never points into a SceneData that may be freed.
    auto* vertices = static_cast<float*>(
        rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                3 * sizeof(float), mesh.positions.size()));
    for (size_t i = 0; i < mesh.positions.size(); ++i) {
      glm::vec3 p = glm::vec3(object.model * glm::vec4(mesh.positions[i], 1.0f));
      vertices[3 * i] = p.x;
      vertices[3 * i + 1] = p.y;
      vertices[3 * i + 2] = p.z;
    }
    auto* indices = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(
        geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(uint32_t), triangles));
    std::copy(mesh.indices.begin(), mesh.indices.begin() + triangles * 3, indices);
    if (keys[o].alpha_tested) {
      d.filter_data.push_back({&d, o});
      rtcSetGeometryUserData(geometry, &d.filter_data.back());
      rtcSetGeometryOccludedFilterFunction(geometry, alpha_filter);
    }
    rtcCommitGeometry(geometry);
    rtcAttachGeometry(d.rtc_scene, geometry);
    rtcReleaseGeometry(geometry);  // the scene keeps its own reference
  }
  rtcCommitScene(d.rtc_scene);
  if (rtcGetDeviceError(d.device) != RTC_ERROR_NONE) {
    std::string what = device_error_text(d.device);
    d.release();
    throw std::runtime_error("Embree: building the shadow BVH failed: " + what);
  }

  glm::vec3 lo, hi;
  scene.world_bounds(lo, hi);
  d.offset = shadow_ray_offset(lo, hi);
  d.built_from = &scene;
  d.threads = threads;
  std::swap(d.keys, keys);
  return true;
}

float RayShadows::visibility(const Light& light, glm::vec3 p, glm::vec3 n) const {
  const Impl& d = *impl_;
  ShadowRay shadow;
  if (!shadow_ray(light, p, n, d.offset, shadow)) return 1.0f;
  const glm::vec3 origin = shadow.origin, direction = shadow.direction;
  // Embree asserts that a ray's origin and direction lie within ±1.844e18 (FLT_LARGE in its
  // rtcore_ray.h), NaN excluded; a point out there (a huge or broken coordinate in a model)
  // cannot be traced, and is taken as lit.
  constexpr float kEmbreeLargest = 1.844e18f;
  for (int i = 0; i < 3; ++i)
    if (!(std::abs(origin[i]) <= kEmbreeLargest && std::abs(direction[i]) <= kEmbreeLargest))
      return 1.0f;
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRay ray{};
  ray.org_x = origin.x;
  ray.org_y = origin.y;
  ray.org_z = origin.z;
  ray.dir_x = direction.x;
  ray.dir_y = direction.y;
  ray.dir_z = direction.z;
  ray.tnear = 0.0f;
  ray.tfar = shadow.t_max;
  ray.mask = ~0u;
  ray.flags = 0;
  rtcOccluded1(d.rtc_scene, &context, &ray);
  // Embree marks an occluded ray by setting tfar to −∞.
  return ray.tfar < 0.0f ? 0.0f : 1.0f;
}

float RayShadows::origin_offset() const {
  return impl_->offset;
}

#else  // !FACET_HAVE_EMBREE

struct RayShadows::Impl {};

RayShadows::RayShadows() : impl_(std::make_unique<Impl>()) {}
RayShadows::~RayShadows() = default;

bool RayShadows::update(const SceneData&, int) {
  throw InputError("ray shadows need Embree, which this build lacks");
}
float RayShadows::visibility(const Light&, glm::vec3, glm::vec3) const {
  return 1.0f;
}
float RayShadows::origin_offset() const {
  return 0.0f;
}

#endif

}  // namespace facet
