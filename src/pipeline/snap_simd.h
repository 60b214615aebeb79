// snap_vertex (setup_triangle.h) over an array of clip-space vertices, with SIMD: bit for bit the
// scalar function's results, compiled for every x86 target Highway has and chosen at run time.
#pragma once

#include <cstddef>
#include <glm/vec4.hpp>

#include "pipeline/setup_triangle.h"

namespace facet {

void snap_vertices(const glm::vec4* clip, size_t count, const SetupParams& view,
                   SnappedVertex* out);

}  // namespace facet
