// Wavefront OBJ + MTL, parsed by facet itself (strict: every malformed line is an error with its
// line number, which tinyobjloader does not give; see PITFALLS). Produces the file's data as it
// is — positions, uvs, normals and triangulated faces of index triples — for scene/ to turn into
// render meshes. Texture paths are resolved relative to the MTL file; images are not loaded here.
#pragma once

#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "core/diagnostics.h"
#include "core/limits.h"
#include "io/mesh_file.h"

namespace facet {

// Throws InputError (FILE:LINE) for: missing/unreadable file, over-limit size or triangle count
// (found by a pre-scan before anything large is allocated), a non-numeric/NaN/inf number, a
// vertex index of 0 or out of range, a face with < 3 corners. Warns (Diagnostics) for: a missing
// MTL file, an unknown material in usemtl, a uv or normal index out of range (dropped), `l`/`p`
// elements (ignored), unknown statements.
MeshFile load_obj(const std::string& path, const Limits& limits, Diagnostics& diagnostics);

// The same on OBJ text already in memory; `path` names it in messages and is where its MTL
// libraries are looked for.
MeshFile parse_obj(std::string_view text, const std::string& path, const Limits& limits,
                   Diagnostics& diagnostics);

// The first of each name among a list of materials (a name defined again is a warning, and its
// first definition is used), kept beside the list while libraries are appended to it, so that
// every lookup by name takes constant time.
using MaterialNames = std::unordered_map<std::string, size_t>;

// Appends the materials of one MTL library (text in memory, named `path`, texture paths
// resolved against its folder) to `materials`, and their new names to `names`; a LimitError
// where `materials` would grow past max_materials (Limits::max_materials).
void parse_mtl(std::string_view text, const std::string& path, Diagnostics& diagnostics,
               std::vector<ObjMaterial>& materials, MaterialNames& names,
               uint64_t max_materials = Limits{}.max_materials);

}  // namespace facet
