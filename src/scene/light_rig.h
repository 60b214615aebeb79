// The lights of a frame: the scene's own and those of the light rig (SPEC §2), which stand
// relative to the camera so that a model is lit from wherever it is seen.
#pragma once

#include <vector>

#include "scene/scene.h"

namespace facet {

struct FrameLighting {
  std::vector<Light> lights;  // the scene's, in order, then the rig's
  glm::vec3 ambient{0.0f};    // the scene's plus the rig's
};

// Fills `out` (reusing its storage) for `camera`, whose view direction and up must not be
// degenerate (option_ranges.h: camera_error, fix_parallel_up).
//   studio: a key light from the upper left in front, a fill from the right, a rim light from
//     behind and above, all directional, and ambient 0.05 — a photographer's three lights;
//   headlight: one directional light shining along the view;
//   none: only the scene's lights.
void frame_lighting(const SceneData& scene, const Camera& camera, LightRig rig, FrameLighting& out);

// Whether anything lights the frame: a light, ambient, or an emissive material.
bool has_any_light(const SceneData& scene, const FrameLighting& lighting);

}  // namespace facet
