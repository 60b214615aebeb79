// What facet's own code reads of a public Scene: its SceneData, which include/facet/ keeps
// opaque (Scene names this class its friend).
#pragma once

#include "facet/facet.h"
#include "scene/scene.h"

namespace facet {

class SceneAccess {
 public:
  static const SceneData& data(const Scene& scene) { return *scene.data_; }
};

}  // namespace facet
