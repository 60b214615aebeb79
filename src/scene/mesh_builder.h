// Turns loaded geometry (an OBJ's index triples, or a primitive's vertices) into MeshGeometry:
// unique vertices with a normal and a uv each, and the normals mode of SPEC §3.
#pragma once

#include <string>

#include "io/obj_loader.h"
#include "scene/scene.h"

namespace facet {

enum class NormalsMode { kFile, kFlat, kSmooth };
template <>
struct EnumNames<NormalsMode> {
  static constexpr std::array<std::string_view, 3> kNames = {"file", "flat", "smooth"};
};

// `file`: the file's normals, flat face normals on faces that have none; `flat`: face normals;
// `smooth`: area-weighted vertex normals over all faces sharing a position.
MeshGeometry build_mesh(const MeshFile& model, NormalsMode mode);

// Completes a mesh whose positions, normals, uvs and indices are set: bounds_min/bounds_max
// and per-vertex tangents.
void finish_mesh(MeshGeometry& mesh);

}  // namespace facet
