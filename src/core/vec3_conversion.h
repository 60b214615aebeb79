// The public API's points and colours (facet::Vec3, a std::array<float, 3>) and the glm::vec3
// that facet computes with inside, converted each way.
#pragma once

#include <glm/vec3.hpp>

#include "facet/facet.h"

namespace facet {

inline glm::vec3 to_glm_vec3(const Vec3& v) {
  return {v[0], v[1], v[2]};
}

inline Vec3 to_vec3_array(const glm::vec3& v) {
  return {v.x, v.y, v.z};
}

}  // namespace facet
