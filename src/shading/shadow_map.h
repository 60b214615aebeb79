// Shadow maps (SPEC §5, `shadows: map`): per light, one or six depth images drawn from the
// light by the pipeline's own stages (pipeline/shadow.cpp), and the 3×3 percentage-closer
// lookup that turns them into the visibility V_i of a shaded point. Point lights use a cube of
// six 90° faces whose PCF taps continue onto the neighbouring face; spot lights one perspective
// face; directional lights one orthographic face fitted to the scene bounds.
#pragma once

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <vector>

#include "scene/scene.h"

namespace facet {

// Where the visibility V_i of SPEC §5 comes from: shadow maps (below) or rays (ray_shadows.h).
class ShadowSource {
 public:
  virtual ~ShadowSource() = default;
  // V ∈ [0, 1] of light `light` (index into SceneData::lights) at world point p with normal n.
  virtual float visibility(size_t light, glm::vec3 p, glm::vec3 n) const = 0;
};

struct ShadowFace {
  glm::mat4 view_projection{1.0f};
  glm::vec3 forward{0.0f}, right{0.0f}, up{0.0f};  // cube faces: the face's axes, for taps
  std::vector<float> depth;  // size × size window depths, rows top first, 1 = nothing
  // One flag per kShadowTile × kShadowTile tile: whether anything was drawn there. Tiles no
  // triangle touches are neither cleared nor drawn, and read as "nothing" (depth 1).
  std::vector<uint8_t> tile_drawn;
  int tiles_x = 0;
};
constexpr int kShadowTile = 64;  // = the raster's tile size (pipeline/frame_data.h kTileSize)

struct ShadowMap {
  LightType type = LightType::kPoint;
  int size = 0;
  glm::vec3 light_position{0.0f};
  // The world size of one texel: for a directional light's orthographic map, in metres; for
  // perspective maps, per metre of distance from the light.
  float texel_size = 0.0f;
  std::vector<ShadowFace> faces;  // 6 for a point light (+X −X +Y −Y +Z −Z), else 1
};

// The faces (matrices, no depth yet) of one light's map, fitted to the scene's world bounds.
ShadowMap plan_shadow_map(const Light& light, int size, glm::vec3 bounds_min, glm::vec3 bounds_max);

// Slope-scaled bias the shadow passes rasterize with: constant + slope · max depth slope per
// texel, in window depth. Two texels of slope keep a lit surface from shadowing itself at
// grazing light; the constant covers the rounding of depth itself.
constexpr float kShadowBiasSlope = 2.0f;
constexpr float kShadowBiasConstantPerspective = 2e-5f;
constexpr float kShadowBiasConstantOrthographic = 2e-4f;

// Visibility in [0, 1] of world point p: the fraction of 3×3 taps around its texel whose stored
// depth is not nearer the light than p.
float shadow_visibility(const ShadowMap& map, glm::vec3 p);

// Where a surface point with unit normal n is looked up: moved along n by kShadowNormalOffset
// texels (half a texel) scaled by sin(angle between n and l). Slope-scaled depth bias alone leaves
// speckled acne on curved surfaces near the terminator, where one texel spans a large depth range;
// moving the point off the surface by a texel's width, most where the light grazes, removes it
// without detaching contact shadows.
constexpr float kShadowNormalOffset = 0.5f;
glm::vec3 shadow_lookup_point(const ShadowMap& map, glm::vec3 p, glm::vec3 n);

// One map per light of the scene, as a ShadowSource.
class ShadowMapSet : public ShadowSource {
 public:
  std::vector<ShadowMap> maps;
  float visibility(size_t light, glm::vec3 p, glm::vec3 n) const override {
    return shadow_visibility(maps[light], shadow_lookup_point(maps[light], p, n));
  }
};

}  // namespace facet
