#include "scene/mesh_builder.h"

#include <glm/geometric.hpp>
#include <unordered_map>

namespace facet {
namespace {

glm::vec3 face_cross(const MeshFile& model, size_t triangle) {
  const MeshCorner* c = &model.corners[triangle * 3];
  glm::vec3 p0 = model.positions[c[0].position], p1 = model.positions[c[1].position],
            p2 = model.positions[c[2].position];
  return glm::cross(p1 - p0, p2 - p0);  // length = twice the area: the weight for smooth normals
}

glm::vec3 safe_normalize(glm::vec3 v) {
  float length = glm::length(v);
  return length > 0.0f ? v / length : glm::vec3(0.0f, 1.0f, 0.0f);
}

// Deduplicates vertices by (position, uv, normal) key; a key's normal slot of -1 - t marks a
// per-triangle flat normal, so flat corners of different faces never merge.
class VertexWelder {
 public:
  // A file's colours are per position, so the position key picks the colour too.
  VertexWelder(MeshGeometry& mesh, const std::vector<glm::vec3>& colors)
      : mesh_(mesh), colors_(colors) {}
  uint32_t add(int64_t position_key, int64_t uv_key, int64_t normal_key, glm::vec3 position,
               glm::vec2 uv, glm::vec3 normal) {
    Key key{position_key, uv_key, normal_key};
    auto [it, inserted] = index_.try_emplace(key, uint32_t(mesh_.positions.size()));
    if (inserted) {
      mesh_.positions.push_back(position);
      mesh_.uvs.push_back(uv);
      mesh_.normals.push_back(normal);
      if (!colors_.empty()) mesh_.colors.push_back(colors_[size_t(position_key)]);
    }
    return it->second;
  }

 private:
  struct Key {
    int64_t p, t, n;
    bool operator==(const Key&) const = default;
  };
  struct KeyHash {
    size_t operator()(const Key& k) const {
      uint64_t h = uint64_t(k.p) * 0x9E3779B97F4A7C15ull;
      h ^= uint64_t(k.t) + 0x7F4A7C159E3779B9ull + (h << 6) + (h >> 2);
      h ^= uint64_t(k.n) + 0x94D049BB133111EBull + (h << 6) + (h >> 2);
      return size_t(h);
    }
  };
  MeshGeometry& mesh_;
  const std::vector<glm::vec3>& colors_;
  std::unordered_map<Key, uint32_t, KeyHash> index_;
};

}  // namespace

void finish_mesh(MeshGeometry& mesh) {
  if (mesh.positions.empty()) return;
  mesh.bounds_min = mesh.bounds_max = mesh.positions[0];
  for (const glm::vec3& p : mesh.positions) {
    mesh.bounds_min = glm::min(mesh.bounds_min, p);
    mesh.bounds_max = glm::max(mesh.bounds_max, p);
  }
  // Tangents (Lengyel): per triangle solve dP = T·du + B·dv over two edges, accumulate
  // area-weighted per vertex, then Gram-Schmidt against the normal; the handedness records
  // whether B agrees with cross(N, T) (it does not on mirrored UV islands).
  std::vector<glm::vec3> t_sum(mesh.positions.size(), glm::vec3(0.0f));
  std::vector<glm::vec3> b_sum(mesh.positions.size(), glm::vec3(0.0f));
  for (size_t i = 0; i + 2 < mesh.indices.size(); i += 3) {
    uint32_t a = mesh.indices[i], b = mesh.indices[i + 1], c = mesh.indices[i + 2];
    glm::vec3 e1 = mesh.positions[b] - mesh.positions[a],
              e2 = mesh.positions[c] - mesh.positions[a];
    glm::vec2 d1 = mesh.uvs[b] - mesh.uvs[a], d2 = mesh.uvs[c] - mesh.uvs[a];
    float det = d1.x * d2.y - d2.x * d1.y;
    if (det == 0.0f) continue;  // no UV parameterisation here
    glm::vec3 t = (e1 * d2.y - e2 * d1.y) / det, bt = (e2 * d1.x - e1 * d2.x) / det;
    for (uint32_t v : {a, b, c}) {
      t_sum[v] += t;
      b_sum[v] += bt;
    }
  }
  mesh.tangents.resize(mesh.positions.size());
  for (size_t v = 0; v < mesh.positions.size(); ++v) {
    glm::vec3 n = mesh.normals[v];
    glm::vec3 t = t_sum[v] - n * glm::dot(n, t_sum[v]);
    float length = glm::length(t);
    if (!(length > 0.0f)) {
      mesh.tangents[v] = glm::vec4(0.0f);  // no tangent frame: normal maps are ignored here
      continue;
    }
    t /= length;
    float handedness = glm::dot(glm::cross(n, t), b_sum[v]) < 0.0f ? -1.0f : 1.0f;
    mesh.tangents[v] = glm::vec4(t, handedness);
  }
}

MeshGeometry build_mesh(const MeshFile& model, NormalsMode mode) {
  MeshGeometry mesh;
  size_t triangles = model.corners.size() / 3;
  mesh.indices.reserve(triangles * 3);
  mesh.triangle_material.reserve(triangles);

  std::vector<glm::vec3> smooth;
  if (mode == NormalsMode::kSmooth) {
    smooth.assign(model.positions.size(), glm::vec3(0.0f));
    for (size_t t = 0; t < triangles; ++t) {
      glm::vec3 n = face_cross(model, t);
      for (int k = 0; k < 3; ++k) smooth[model.corners[t * 3 + k].position] += n;
    }
    for (glm::vec3& n : smooth) n = safe_normalize(n);
  }

  VertexWelder welder(mesh, model.colors);
  for (size_t t = 0; t < triangles; ++t) {
    const MeshCorner* c = &model.corners[t * 3];
    bool file_normals =
        mode == NormalsMode::kFile && c[0].normal >= 0 && c[1].normal >= 0 && c[2].normal >= 0;
    glm::vec3 flat = safe_normalize(face_cross(model, t));
    for (int k = 0; k < 3; ++k) {
      glm::vec2 uv = c[k].uv >= 0 ? model.uvs[c[k].uv] : glm::vec2(0.0f);
      glm::vec3 normal;
      int64_t normal_key;
      if (mode == NormalsMode::kSmooth) {
        normal = smooth[c[k].position];
        normal_key = 0;
      } else if (file_normals) {
        normal = safe_normalize(model.normals[c[k].normal]);
        normal_key = c[k].normal;
      } else {
        normal = flat;
        normal_key = -1 - int64_t(t);
      }
      mesh.indices.push_back(welder.add(c[k].position, c[k].uv, normal_key,
                                        model.positions[c[k].position], uv, normal));
    }
    int material = model.triangle_material.empty() ? -1 : model.triangle_material[t];
    // Slot 0 is the default material; MTL material m is slot m + 1.
    mesh.triangle_material.push_back(uint32_t(material + 1));
  }
  finish_mesh(mesh);
  return mesh;
}

}  // namespace facet
