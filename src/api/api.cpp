// The public API of include/facet/facet.h, over the scene and pipeline layers.
#include <filesystem>

#include "core/vec3_conversion.h"
#include "facet/facet.h"
#include "pipeline/depth_span.h"
#include "pipeline/frame.h"
#include "scene/scene_loader.h"
#if FACET_HAVE_CUDA
#include "cuda/cuda_renderer.h"
#endif

namespace facet {

Scene::Scene(std::unique_ptr<SceneData> data) : data_(std::move(data)) {}
Scene::Scene(Scene&&) noexcept = default;
Scene& Scene::operator=(Scene&&) noexcept = default;
Scene::~Scene() = default;

Scene Scene::load(const std::string& path, const LoadOptions& options) {
  std::string extension = std::filesystem::path(path).extension().string();
  for (char& c : extension) c = char(std::tolower(static_cast<unsigned char>(c)));
  if (extension == ".json") return Scene(load_scene_file(path, options));
  if (extension == ".obj") return Scene(load_bare_model(path, options));
  throw InputError(path, 0, "unknown input type (expected a .json scene or an .obj model)");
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
  return info;
}

class RendererState {
 public:
  FrameRenderer frame;
#if FACET_HAVE_CUDA
  std::unique_ptr<CudaRenderer> cuda;  // made on the first frame that asks for it
#endif
};

Renderer::Renderer() : state_(std::make_unique<RendererState>()) {}
Renderer::~Renderer() = default;

FrameStats Renderer::render(const Scene& scene, Framebuffer& out) {
  if (scene.options().backend == Backend::kCuda) {
#if FACET_HAVE_CUDA
    if (!state_->cuda) state_->cuda = std::make_unique<CudaRenderer>();
    return state_->cuda->render(scene.data(), scene.camera(), scene.options(), out);
#else
    throw InputError("--backend cuda: the CUDA backend is not compiled into this build");
#endif
  }
  return state_->frame.render(scene.data(), scene.camera(), scene.options(), out);
}

std::string cuda_status() {
#if FACET_HAVE_CUDA
  bool usable;
  const std::string device = cuda_device_status(usable);
  return usable ? "compiled in; GPU " + device : "compiled in; " + device;
#else
  return "not compiled in";
#endif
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
