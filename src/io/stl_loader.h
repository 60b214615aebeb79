// STL (binary and ASCII), parsed by facet itself, strictly: every malformed line of an ASCII file
// is an InputError with its line number, every bad facet of a binary one names the facet
// (0-based: `error: x.stl: facet 17: …`).
//
// A file is binary when its size is exactly 84 + 50 × N bytes, N being the facet count at byte
// 80; that is how binary files whose 80-byte header begins with "solid" (SolidWorks and others)
// are told from ASCII ones. Otherwise a file that begins with "solid" is ASCII: `solid name`,
// `facet normal nx ny nz`, `outer loop`, `vertex x y z` ×3, `endloop`, `endfacet`, `endsolid`,
// several solids one after another allowed, LF or CRLF, keywords in any case.
//
// Facet normals are read but not used: many files hold zeros (or stale normals), and the
// winding, counter-clockwise seen from outside as STL requires, defines the front. Corners are
// welded by the exact bit pattern of their three floats, so the mesh comes out indexed (shared
// positions, which `normals: smooth` needs, in a fraction of the memory of the soup).
#pragma once

#include <string>
#include <string_view>

#include "core/diagnostics.h"
#include "core/limits.h"
#include "io/mesh_file.h"

namespace facet {

// Throws InputError for: a file that is neither form (no "solid", and a size that is not
// 84 + 50 × N), a malformed ASCII statement or one out of order (a loop without 3 vertices, a
// missing endloop/endfacet/endsolid), a NaN/inf or beyond-float vertex coordinate; LimitError
// for more facets than limits.max_triangles (binary: from the count, before anything is
// allocated; ASCII: counted while parsing, before the mesh grows past the limit).
MeshFile load_stl(const std::string& path, const Limits& limits, Diagnostics& diagnostics);

// The same on a file already in memory; `path` names it in messages.
MeshFile parse_stl(std::string_view bytes, const std::string& path, const Limits& limits,
                   Diagnostics& diagnostics);

}  // namespace facet
