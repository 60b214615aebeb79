// The shade stage's SIMD path: fragments of one tile — a pixel centre and the triangle it is shaded
// for, once per distinct triangle of the pixel's samples — shaded a vector of lanes at a time (16
// on AVX-512) with Google Highway, compiled for every x86 target it has and chosen at run time like
// the raster's blocks (raster_simd.h).
//
// It evaluates SPEC §4–5 as shade_triangle_at (shade_pixel.h) does — perspective-correct
// barycentrics (and their derivatives, for the LOD), interpolated position, normal and uv, the
// material's diffuse map, normalised Blinn-Phong over every light and the 3×3 PCF shadow-map
// lookup — step for step, but in float where the scalar path interpolates in double,
// multiplying by a reciprocal where it divides each component (a vector division costs a dozen
// multiplies), and with exp(e·log x) for pow and Highway's log2 for the LOD, so a pixel may
// differ from it in the last bits of its linear colour. The scalar path stays the
// reference: it shades what this path does not take (simd_shades false, one lane's texel coordinate
// or shadow tap outside the cases below), and it is what the CUDA backend runs.
#pragma once

#include <cstdint>

#include "pipeline/shade_pixel.h"
#include "shading/shadow_map.h"

namespace facet {

// Whether fragments of `material` can take the SIMD path: no normal, specular or emission map,
// a nearest, bilinear or trilinear filter (not anisotropic), and a diffuse map and a frame's
// vertices few enough for 32-bit lane indices.
bool simd_shades(const ShadingData& d, const Material& material);

// Shades `count` fragments of the tile whose first pixel is (x0, y0), all of material
// `material` (simd_shades true), each at its pixel centre: fragment f is pixel pixels[f] of the
// tile (y · kTileSize + x), sees triangle ids[f], and its colour goes to out[outputs[f]].
// `maps`: each light's shadow map, or null when shadows are off.
void shade_fragments_simd(const ShadingData& d, const TriangleSetup* triangles,
                          const ShadowMapView* maps, int material, const uint16_t* pixels,
                          const uint32_t* ids, const uint32_t* outputs, int count, int x0, int y0,
                          glm::vec3* out);

}  // namespace facet
