// Wireframe overlay: clip-space edges clipped against the view frustum (Liang-Barsky in
// homogeneous coordinates, so nothing behind the eye is ever divided by w), mapped to pixels as
// setup.cpp does, and stepped with Bresenham. Window depth is affine in screen space, so it is
// interpolated linearly along each line and compared with the frame's depth.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <glm/mat4x4.hpp>
#include <vector>

#include "api/scene_access.h"
#include "facet/facet.h"
#include "pipeline/frame_plan.h"
#include "scene/framing.h"

namespace facet {
namespace {

// An edge pixel is drawn where its depth is at most the surface's plus this: edges lie on the
// surfaces they bound, and window depth crowds towards 1 with distance, so a fixed slack that
// shows the edges of a 2 m object at 10 m (depth steps of ~1e-5) would also let far edges
// through near surfaces; a relative slack of the remaining range does neither.
constexpr float kDepthSlack = 0.002f;

constexpr uint8_t kEdgeColour[3] = {120, 255, 140};

// Clips segment a→b in clip space to -w <= x, y, z <= w; false when nothing is left.
bool clip_segment(glm::vec4& a, glm::vec4& b) {
  float t0 = 0, t1 = 1;
  const glm::vec4 d = b - a;
  // Each plane as a dot product that is >= 0 inside: w ± x, w ± y, w ± z.
  for (int plane = 0; plane < 6; ++plane) {
    const int axis = plane / 2;
    const float sign = plane % 2 ? -1.0f : 1.0f;
    const float fa = a.w + sign * a[axis];
    const float fd = d.w + sign * d[axis];
    if (fd == 0) {
      if (fa < 0) return false;
      continue;
    }
    const float t = -fa / fd;
    if (fd > 0) {
      t0 = std::max(t0, t);
    } else {
      t1 = std::min(t1, t);
    }
    if (t0 > t1) return false;
  }
  const glm::vec4 start = a + d * t0, end = a + d * t1;
  a = start;
  b = end;
  return true;
}

void draw_line(Framebuffer& frame, glm::vec3 p, glm::vec3 q) {
  int x0 = int(std::floor(p.x)), y0 = int(std::floor(p.y));
  const int x1 = int(std::floor(q.x)), y1 = int(std::floor(q.y));
  const int dx = std::abs(x1 - x0), dy = -std::abs(y1 - y0);
  const int sx = x0 < x1 ? 1 : -1, sy = y0 < y1 ? 1 : -1;
  const int steps = std::max(dx, -dy);
  int err = dx + dy;
  for (int i = 0;; ++i) {
    if (x0 >= 0 && y0 >= 0 && x0 < frame.width && y0 < frame.height) {
      const size_t at = size_t(y0) * frame.width + x0;
      const float z = steps ? p.z + (q.z - p.z) * float(i) / float(steps) : p.z;
      const float surface = frame.depth.empty() ? 1.0f : frame.depth[at];
      if (z <= surface + kDepthSlack * (1.0f - surface) + 1e-6f) {
        uint8_t* pixel = frame.rgba8.data() + at * 4;
        for (int c = 0; c < 3; ++c) pixel[c] = kEdgeColour[c];
      }
    }
    if (x0 == x1 && y0 == y1) break;
    const int e2 = 2 * err;
    if (e2 >= dy) err += dy, x0 += sx;
    if (e2 <= dx) err += dx, y0 += sy;
  }
}

}  // namespace

void draw_wireframe(const Scene& scene, Framebuffer& frame) {
  // The image pass's own matrices; the frame is options.width × options.height (after the SSAA
  // resolve), so pixels map from NDC to that size.
  const Camera camera = frame_camera(SceneAccess::data(scene), scene.camera());
  const glm::mat4 view_projection = camera_view(camera, scene.options()).view_projection;
  const float width = float(frame.width), height = float(frame.height);
  auto to_window = [&](const glm::vec4& c) {
    const float inv_w = 1.0f / c.w;
    return glm::vec3((c.x * inv_w * 0.5f + 0.5f) * width, (0.5f - c.y * inv_w * 0.5f) * height,
                     c.z * inv_w * 0.5f + 0.5f);
  };

  std::vector<glm::vec4> clip;  // one object's vertices in clip space
  for (const Object& object : SceneAccess::data(scene).objects) {
    const MeshGeometry& mesh = *object.geometry;
    const glm::mat4 mvp = view_projection * object.model;
    clip.resize(mesh.positions.size());
    for (size_t i = 0; i < mesh.positions.size(); ++i)
      clip[i] = mvp * glm::vec4(mesh.positions[i], 1);
    for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
      for (int e = 0; e < 3; ++e) {
        glm::vec4 a = clip[mesh.indices[t + e]], b = clip[mesh.indices[t + (e + 1) % 3]];
        if (clip_segment(a, b)) draw_line(frame, to_window(a), to_window(b));
      }
    }
  }
}

}  // namespace facet
