#include <cctype>
#include <cmath>
#include <filesystem>

#include "core/srgb.h"
#include "io/image_io.h"
#include "io/ply_loader.h"
#include "io/stl_loader.h"
#include "scene/primitives.h"
#include "scene/scene_loader.h"

namespace facet {
namespace {

Texture texture_from_image(const Image8& image, const std::string& path, bool srgb) {
  const std::array<float, 256>& to_linear = srgb_decode_table();
  Texture texture;
  texture.path = path;
  texture.has_alpha = image.channels == 2 || image.channels == 4;
  TextureLevel base;
  base.width = image.width;
  base.height = image.height;
  base.texels.resize(size_t(image.width) * image.height);
  auto colour = [&](uint8_t v) { return srgb ? to_linear[v] : v / 255.0f; };
  for (int y = 0; y < image.height; ++y) {
    // Image rows are top first; texture rows bottom first (UV origin at the bottom left).
    const uint8_t* row = &image.pixels[size_t(image.height - 1 - y) * image.width * image.channels];
    glm::vec4* out = &base.texels[size_t(y) * image.width];
    for (int x = 0; x < image.width; ++x) {
      const uint8_t* p = row + size_t(x) * image.channels;
      switch (image.channels) {
        case 1:
          out[x] = glm::vec4(glm::vec3(colour(p[0])), 1.0f);
          break;
        case 2:
          out[x] = glm::vec4(glm::vec3(colour(p[0])), p[1] / 255.0f);
          break;
        case 3:
          out[x] = glm::vec4(colour(p[0]), colour(p[1]), colour(p[2]), 1.0f);
          break;
        default:
          out[x] = glm::vec4(colour(p[0]), colour(p[1]), colour(p[2]), p[3] / 255.0f);
      }
    }
  }
  texture.levels.push_back(std::move(base));
  build_mip_chain(texture);
  return texture;
}

}  // namespace

int SceneBuilder::texture(const std::string& path, bool srgb) {
  auto key = std::make_pair(path, srgb);
  if (auto it = textures_.find(key); it != textures_.end()) return it->second;
  int index = -1;
  if (path == "checker") {
    scene_.textures.push_back(make_checker_texture());
    index = int(scene_.textures.size()) - 1;
  } else {
    scene_.input_files.push_back(path);
    try {
      // Textures are kept as float RGBA, and the mip chain adds a third to the base level: the
      // decoder refuses, from the header, an image that would not fit what is left.
      constexpr uint64_t kBytesPerTexelNumerator = sizeof(glm::vec4) * 4, kDenominator = 3;
      const uint64_t left = options_.limits.max_texture_bytes_total - texture_bytes_;
      Image8 image =
          load_image(path, options_.limits, left / kBytesPerTexelNumerator * kDenominator);
      uint64_t bytes =
          uint64_t(image.width) * image.height * kBytesPerTexelNumerator / kDenominator;
      if (bytes > left)
        throw LimitError(path, 0,
                         "decoded textures would exceed the limit of " +
                             std::to_string(options_.limits.max_texture_bytes_total) + " bytes");
      texture_bytes_ += bytes;
      scene_.textures.push_back(texture_from_image(image, path, srgb));
      index = int(scene_.textures.size()) - 1;
    } catch (const LimitError&) {
      throw;  // over a limit or outside the sandbox: an error, never a texture left out
    } catch (const InputError& error) {
      // SPEC §5: a missing or corrupt texture is a warning and the neutral default (no map).
      diagnostics_.warn("", 0, std::string(error.what()) + " (texture ignored)");
    }
  }
  textures_[key] = index;
  return index;
}

std::shared_ptr<const MeshGeometry> SceneBuilder::primitive(
    const std::string& key, const std::function<MeshGeometry()>& make) {
  std::shared_ptr<const MeshGeometry>& geometry = primitives_[key];
  if (!geometry) geometry = std::make_shared<MeshGeometry>(make());
  return geometry;
}

const SceneBuilder::LoadedModel& SceneBuilder::model(const std::string& path, NormalsMode mode) {
  auto key = std::make_pair(path, int(mode));
  if (auto it = models_.find(key); it != models_.end()) return it->second;
  // The loader goes by the extension; anything else (a scene naming itself as its mesh, an
  // image) is refused by name rather than parsed as a model and read as nonsense.
  std::string extension = std::filesystem::path(path).extension().string();
  for (char& c : extension) c = char(std::tolower(static_cast<unsigned char>(c)));
  MeshFile file;
  if (extension == ".obj") {
    file = load_obj(path, options_.limits, diagnostics_);
  } else if (extension == ".ply") {
    file = load_ply(path, options_.limits, diagnostics_);
  } else if (extension == ".stl") {
    file = load_stl(path, options_.limits, diagnostics_);
  } else {
    throw InputError(path, 0,
                     "unknown model type \"" + extension + "\" (expected .obj, .ply or .stl)");
  }
  scene_.input_files.push_back(path);
  scene_.input_files.insert(scene_.input_files.end(), file.material_libraries.begin(),
                            file.material_libraries.end());
  LoadedModel loaded;
  loaded.geometry = std::make_shared<MeshGeometry>(build_mesh(file, mode));
  loaded.materials = std::move(file.materials);
  ++scene_.mesh_files;
  return models_[key] = std::move(loaded);
}

Material SceneBuilder::from_mtl(const ObjMaterial* mtl) {
  Material material;
  if (!mtl) return material;
  material.kd = mtl->kd;
  material.ks = mtl->ks;
  material.ke = mtl->ke;
  material.ns = mtl->ns;
  material.d = mtl->d;
  if (!mtl->map_kd.empty()) material.map_kd = texture(mtl->map_kd, true);
  if (!mtl->map_ks.empty()) material.map_ks = texture(mtl->map_ks, true);
  if (!mtl->map_ke.empty()) material.map_ke = texture(mtl->map_ke, true);
  if (!mtl->map_d.empty()) material.map_d = texture(mtl->map_d, false);
  if (!mtl->map_bump.empty()) material.map_normal = texture(mtl->map_bump, false);
  material.bump_multiplier = mtl->bump_multiplier;
  return material;
}

}  // namespace facet
