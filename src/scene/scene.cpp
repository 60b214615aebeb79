#include "scene/scene.h"

#include <algorithm>
#include <glm/matrix.hpp>

namespace facet {

uint64_t SceneData::triangle_count() const {
  uint64_t count = 0;
  for (const Object& object : objects) count += object.geometry->indices.size() / 3;
  return count;
}

bool SceneData::has_normal_maps() const {
  for (const Material& material : materials)
    if (material.map_normal >= 0) return true;
  return false;
}

bool SceneData::has_vertex_colors() const {
  for (const Object& object : objects)
    if (!object.geometry->colors.empty()) return true;
  return false;
}

void SceneData::world_bounds(glm::vec3& lo, glm::vec3& hi) const {
  lo = glm::vec3(INFINITY);
  hi = glm::vec3(-INFINITY);
  for (const Object& object : objects) {
    if (object.geometry->positions.empty() || !object.visible) continue;
    // The eight corners of the object-space box, transformed: a box that holds the object.
    for (int corner = 0; corner < 8; ++corner) {
      glm::vec3 p{corner & 1 ? object.geometry->bounds_max.x : object.geometry->bounds_min.x,
                  corner & 2 ? object.geometry->bounds_max.y : object.geometry->bounds_min.y,
                  corner & 4 ? object.geometry->bounds_max.z : object.geometry->bounds_min.z};
      glm::vec3 world = glm::vec3(object.model * glm::vec4(p, 1.0f));
      lo = glm::min(lo, world);
      hi = glm::max(hi, world);
    }
  }
  if (lo.x > hi.x) lo = hi = glm::vec3(0.0f);
}

void build_mip_chain(Texture& texture) {
  texture.levels.resize(1);
  while (texture.levels.back().width > 1 || texture.levels.back().height > 1) {
    const TextureLevel& src = texture.levels.back();
    TextureLevel dst;
    dst.width = std::max(1, src.width / 2);
    dst.height = std::max(1, src.height / 2);
    dst.texels.resize(size_t(dst.width) * dst.height);
    // Output texel i covers source texels [2i, 2i+2), and the last one also takes the odd
    // source column/row left over; a side of 1 stays 1 and averages what is there.
    auto span = [](int i, int dst_size, int src_size, int& first, int& count) {
      first = std::min(2 * i, src_size - 1);
      count = (i == dst_size - 1) ? src_size - first : std::min(2, src_size - first);
    };
    for (int j = 0; j < dst.height; ++j) {
      int y0, ny;
      span(j, dst.height, src.height, y0, ny);
      for (int i = 0; i < dst.width; ++i) {
        int x0, nx;
        span(i, dst.width, src.width, x0, nx);
        glm::vec4 sum(0.0f);
        for (int y = y0; y < y0 + ny; ++y)
          for (int x = x0; x < x0 + nx; ++x) sum += src.texels[size_t(y) * src.width + x];
        dst.texels[size_t(j) * dst.width + i] = sum / float(nx * ny);
      }
    }
    texture.levels.push_back(std::move(dst));
  }
}

}  // namespace facet
