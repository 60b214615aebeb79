// The viewer's wireframe overlay: every triangle edge of the scene, projected with the same
// view-projection as the frame (pipeline/frame.cpp) and drawn into the finished RGBA image with
// Bresenham lines, hidden where the frame's depth buffer shows something nearer.
#pragma once

#include <glm/vec4.hpp>
#include <vector>

#include "facet/facet.h"
#include "scene/scene.h"

namespace facet {

class WireframeOverlay {
 public:
  // frame: as the renderer returned it for `camera` and `options` (depth included).
  void draw(const SceneData& scene, const Camera& camera, const RenderOptions& options,
            Framebuffer& frame);

 private:
  std::vector<glm::vec4> clip_;  // one object's vertices in clip space, reused per object
};

}  // namespace facet
