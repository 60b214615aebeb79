// The public API of include/facet/facet.h, over the scene and pipeline layers.
#include <filesystem>

#include "api/scene_access.h"
#include "core/vec3_conversion.h"
#include "cuda/cuda_renderer.h"
#include "facet/facet.h"
#include "pipeline/frame.h"
#include "pipeline/simd_targets.h"
#include "scene/framing.h"
#include "scene/option_ranges.h"
#include "scene/scene_loader.h"

namespace facet {

Scene::Scene(std::unique_ptr<SceneData> data) : data_(std::move(data)) {}
Scene::Scene(Scene&&) noexcept = default;
Scene& Scene::operator=(Scene&&) noexcept = default;
Scene::~Scene() = default;

Scene Scene::load(const std::string& path, const LoadOptions& options) {
  std::string extension = std::filesystem::path(path).extension().string();
  for (char& c : extension) c = char(std::tolower(static_cast<unsigned char>(c)));
  if (extension == ".json") return Scene(load_scene_file(path, options));
  if (extension == ".obj" || extension == ".ply" || extension == ".stl")
    return Scene(load_bare_model(path, options));
  throw InputError(path, 0,
                   "unknown input type (expected a .json scene or an .obj, .ply or .stl model)");
}

Scene Scene::demo(const LoadOptions& options) {
  return Scene(make_demo_scene(options));
}

Camera& Scene::camera() {
  return data_->camera;
}
const Camera& Scene::camera() const {
  return data_->camera;
}
RenderOptions& Scene::options() {
  return data_->options;
}
const RenderOptions& Scene::options() const {
  return data_->options;
}

void Scene::check() const {
  FrameLighting lighting;
  check_frame(*data_, data_->camera, data_->options, lighting);
}

std::string check_camera(Camera& camera, const CameraNames& names) {
  if (const auto error = camera_error(camera, names)) throw InputError(*error);
  return fix_parallel_up(camera, names).value_or("");
}

void Scene::frame(const Orbit& orbit) {
  frame_scene(*data_, orbit);
}

SceneInfo Scene::info() const {
  SceneInfo info;
  info.triangles = data_->triangle_count();
  for (const Object& object : data_->objects) info.vertices += object.geometry->positions.size();
  info.objects = int(data_->objects.size());
  info.materials = int(data_->materials.size());
  for (const Texture& texture : data_->textures)
    info.textures.push_back({texture.path, texture.width(), texture.height()});
  glm::vec3 lo, hi;
  data_->world_bounds(lo, hi);
  info.bounds_min = to_vec3_array(lo);
  info.bounds_max = to_vec3_array(hi);
  info.warnings = data_->warnings;
  info.files = data_->input_files;
  return info;
}

// One backend of each kind, made on the first frame that asks for it and kept, with its
// working memory and shadow maps, while frames go on asking for it.
class RendererState {
 public:
  FrameBackend& backend(Backend kind) {
    std::unique_ptr<FrameBackend>& slot = kind == Backend::kCuda ? cuda_ : cpu_;
    if (!slot)
      slot = kind == Backend::kCuda ? make_cuda_backend() : std::make_unique<FrameRenderer>();
    return *slot;
  }

 private:
  std::unique_ptr<FrameBackend> cpu_, cuda_;
};

Renderer::Renderer() : state_(std::make_unique<RendererState>()) {}
Renderer::~Renderer() = default;

FrameStats Renderer::render(const Scene& scene, Framebuffer& out) {
  return render(scene, scene.camera(), scene.options(), out);
}

FrameStats Renderer::render(const Scene& scene, const Camera& camera, const RenderOptions& options,
                            Framebuffer& out) {
  return state_->backend(options.backend).render(SceneAccess::data(scene), camera, options, out);
}

std::string cuda_status() {
  return cuda_backend_status();
}

const char* version() {
  return FACET_VERSION;
}
const char* simd_target() {
  return simd_target_name();
}
const char* simd_targets_compiled() {
  return simd_compiled_targets();
}
const char* build_type() {
  return FACET_BUILD_TYPE;
}

}  // namespace facet
