// Stanford PLY (ascii 1.0, binary_little_endian 1.0, binary_big_endian 1.0), parsed by facet
// itself, strictly: every malformed header line or record is an InputError naming the file and,
// in the ASCII form, the line; in the binary forms the element and record index, 0-based
// (`error: x.ply: face 17: vertex index 5000 out of range (4000 vertices)`).
//
// Read: the `vertex` element's x, y, z (required), nx ny nz, a UV pair (u v, s t, texture_u
// texture_v or texture_s texture_t) and a colour (red green blue, r g b or diffuse_red
// diffuse_green diffuse_blue; 8-bit codes are sRGB and decoded to linear, float ones are taken
// as linear 0..1); the `face` element's `vertex_indices` (or `vertex_index`) list, each polygon
// fan-triangulated from its first corner. Every other element and property is skipped, lists
// included. Properties may be of any PLY type (char … double, int8 … float64).
#pragma once

#include <string>
#include <string_view>

#include "core/diagnostics.h"
#include "core/limits.h"
#include "io/mesh_file.h"

namespace facet {

// Throws InputError for: a missing `ply` magic or format line, an unknown format, keyword or
// type, a header over 64 KiB or without end_header, no vertex element or no x/y/z, element counts
// that need more bytes than the file has (checked before anything is allocated), a truncated
// record, a number that is malformed or out of its type's range, a NaN/inf value, a negative
// list count, a face with fewer than 3 corners, a vertex index out of range; LimitError for more
// triangles than limits.max_triangles (binary: counted by a pass over the list counts before
// the mesh is allocated; ASCII: counted while parsing, before the corners grow past the limit).
// Warns for data after the last element, partial normal/UV/colour groups, float colours
// outside 0..1, and elements facet cannot draw (triangle strips, per-face texcoord lists).
MeshFile load_ply(const std::string& path, const Limits& limits, Diagnostics& diagnostics);

// The same on a file already in memory; `path` names it in messages.
MeshFile parse_ply(std::string_view bytes, const std::string& path, const Limits& limits,
                   Diagnostics& diagnostics);

}  // namespace facet
