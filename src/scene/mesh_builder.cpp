#include "scene/mesh_builder.h"

#include <glm/geometric.hpp>
#include <vector>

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

// Deduplicates vertices by their (position, uv, normal) indices in the file. A corner with a
// per-triangle flat normal can merge with no other triangle's, so it is appended without a
// lookup; the rest go through an open-addressed table of (key, vertex) slots, at most half
// full, which costs one cache miss a corner where a node-based map cost several and an
// allocation (it was 44% of `facet info` on the bunny).
class VertexWelder {
 public:
  // A file's colours are per position, so the position key picks the colour too.
  // `expected_vertices` sizes the table once for the usual case (about one vertex a position).
  VertexWelder(MeshGeometry& mesh, const std::vector<glm::vec3>& colors, size_t expected_vertices)
      : mesh_(mesh), colors_(colors) {
    size_t size = 64;
    while (size < 2 * expected_vertices) size *= 2;
    slots_.resize(size);
  }
  uint32_t add(int position_key, int uv_key, int normal_key, glm::vec3 position, glm::vec2 uv,
               glm::vec3 normal) {
    const Key key{position_key, uv_key, normal_key};
    for (size_t at = hash(key) & (slots_.size() - 1);; at = (at + 1) & (slots_.size() - 1)) {
      Slot& slot = slots_[at];
      if (slot.vertex_plus_one == 0) {
        slot = {key, append(position_key, position, uv, normal) + 1};
        if (2 * ++used_ > slots_.size()) grow();
        return uint32_t(mesh_.positions.size() - 1);
      }
      if (slot.key == key) return slot.vertex_plus_one - 1;
    }
  }
  uint32_t append(int position_key, glm::vec3 position, glm::vec2 uv, glm::vec3 normal) {
    mesh_.positions.push_back(position);
    mesh_.uvs.push_back(uv);
    mesh_.normals.push_back(normal);
    if (!colors_.empty()) mesh_.colors.push_back(colors_[size_t(position_key)]);
    return uint32_t(mesh_.positions.size() - 1);
  }

 private:
  struct Key {
    int p, t, n;
    bool operator==(const Key&) const = default;
  };
  struct Slot {
    Key key{};
    uint32_t vertex_plus_one = 0;  // 0: empty
  };
  static size_t hash(const Key& k) {
    uint64_t h = uint64_t(uint32_t(k.p)) * 0x9E3779B97F4A7C15ull;
    h ^= uint64_t(uint32_t(k.t)) + 0x7F4A7C159E3779B9ull + (h << 6) + (h >> 2);
    h ^= uint64_t(uint32_t(k.n)) + 0x94D049BB133111EBull + (h << 6) + (h >> 2);
    return size_t(h ^ (h >> 29));
  }
  void grow() {
    std::vector<Slot> old = std::move(slots_);
    slots_.assign(old.size() * 2, Slot{});
    for (const Slot& slot : old) {
      if (slot.vertex_plus_one == 0) continue;
      size_t at = hash(slot.key) & (slots_.size() - 1);
      while (slots_[at].vertex_plus_one != 0) at = (at + 1) & (slots_.size() - 1);
      slots_[at] = slot;
    }
  }

  MeshGeometry& mesh_;
  const std::vector<glm::vec3>& colors_;
  std::vector<Slot> slots_;  // a power of two long
  size_t used_ = 0;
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

  VertexWelder welder(mesh, model.colors, mode == NormalsMode::kFlat ? 0 : model.positions.size());
  mesh.positions.reserve(model.positions.size());
  mesh.uvs.reserve(model.positions.size());
  mesh.normals.reserve(model.positions.size());
  for (size_t t = 0; t < triangles; ++t) {
    const MeshCorner* c = &model.corners[t * 3];
    bool file_normals =
        mode == NormalsMode::kFile && c[0].normal >= 0 && c[1].normal >= 0 && c[2].normal >= 0;
    glm::vec3 flat = safe_normalize(face_cross(model, t));
    for (int k = 0; k < 3; ++k) {
      glm::vec2 uv = c[k].uv >= 0 ? model.uvs[c[k].uv] : glm::vec2(0.0f);
      const glm::vec3 position = model.positions[c[k].position];
      if (mode == NormalsMode::kSmooth)
        mesh.indices.push_back(
            welder.add(c[k].position, c[k].uv, 0, position, uv, smooth[c[k].position]));
      else if (file_normals)
        mesh.indices.push_back(welder.add(c[k].position, c[k].uv, c[k].normal, position, uv,
                                          safe_normalize(model.normals[c[k].normal])));
      else
        mesh.indices.push_back(welder.append(c[k].position, position, uv, flat));
    }
    int material = model.triangle_material.empty() ? -1 : model.triangle_material[t];
    // Slot 0 is the default material; MTL material m is slot m + 1.
    mesh.triangle_material.push_back(uint32_t(material + 1));
  }
  finish_mesh(mesh);
  return mesh;
}

}  // namespace facet
