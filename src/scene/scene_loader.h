// Builds a SceneData: from a scene file (SPEC §3, every key checked, errors with their line),
// from a bare model (framed by an automatic camera and lit by the studio light rig, SPEC §2), or
// from code (demo.cpp). Textures are decoded once per (file, colour space) and shared.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <unordered_map>

#include "core/diagnostics.h"
#include "io/obj_loader.h"
#include "scene/mesh_builder.h"
#include "scene/scene.h"

namespace facet {

std::unique_ptr<SceneData> load_scene_file(const std::string& path, const LoadOptions& options);
// The same on the text of a scene file already in memory; `path` names it in messages and is
// what its relative paths are relative to.
std::unique_ptr<SceneData> load_scene_text(const std::string& text, const std::string& path,
                                           const LoadOptions& options);
std::unique_ptr<SceneData> load_bare_model(const std::string& path, const LoadOptions& options);
std::unique_ptr<SceneData> make_demo_scene(const LoadOptions& options);

// Throws LimitError when a scene of `triangles` is over limits.max_triangles.
void check_triangle_limit(uint64_t triangles, const std::string& file, const Limits& limits);

// Adds textures and materials to a SceneData under construction, decoding each image once.
class SceneBuilder {
 public:
  SceneBuilder(SceneData& scene, const LoadOptions& options, Diagnostics& diagnostics)
      : scene_(scene), options_(options), diagnostics_(diagnostics) {}

  // Index into scene.textures, or -1 (after a warning) when the image cannot be read.
  // "checker" is the generated checkerboard. Colour maps are sRGB-decoded (SPEC §4).
  int texture(const std::string& path, bool srgb);

  // Loads (once per path and normals mode) an OBJ's geometry and its MTL materials.
  struct LoadedModel {
    std::shared_ptr<const MeshGeometry> geometry;
    std::vector<ObjMaterial> materials;
  };
  const LoadedModel& model(const std::string& path, NormalsMode mode);

  // Adds a material built from an MTL entry (or the defaults, when null).
  Material from_mtl(const ObjMaterial* mtl);

  // A primitive's geometry, made once per `key` (its type and every parameter): objects that
  // are the same primitive share it, so that a scene of many cubes builds one.
  std::shared_ptr<const MeshGeometry> primitive(const std::string& key,
                                                const std::function<MeshGeometry()>& make);

 private:
  SceneData& scene_;
  const LoadOptions& options_;
  Diagnostics& diagnostics_;
  std::map<std::pair<std::string, bool>, int> textures_;
  std::map<std::pair<std::string, int>, LoadedModel> models_;
  std::unordered_map<std::string, std::shared_ptr<const MeshGeometry>> primitives_;
  uint64_t texture_bytes_ = 0;
};

}  // namespace facet
