// The frame plan: everything about a frame that does not depend on which backend draws it —
// the options validated, the image pass's view, the worker count, where the shadows' V_i comes
// from and whether the last frame's shadow maps can be kept — decided once here for the CPU
// (frame.cpp) and CUDA (cuda/cuda_renderer.cu) backends, which only draw it. A backend is a
// FrameBackend: FrameBackend::render plans the frame, has the backend draw it, and remembers
// what the shadow maps were drawn for.
#pragma once

#include "pipeline/shadow.h"

namespace facet {

struct FramePlan {
  RenderOptions options;       // validated: within SPEC's ranges and this build's abilities
  FrameView view;              // the image pass (camera_view)
  glm::vec3 background{0.0f};  // options.background
  int threads = 1;             // workers: options.threads, or every core for 0
  // Where V_i comes from: options.shadows, but off when the scene has no light.
  ShadowMode shadows = ShadowMode::kOff;
  // shadows == kMap and the maps of the backend's last frame were drawn for another key (or
  // options.cache_shadows is off): every face is drawn again this frame.
  bool draw_shadow_maps = false;
  // With draw_shadow_maps, the shadow passes: each light's map with its faces' matrices
  // (plan_shadow_maps), for the backend to draw.
  std::vector<ShadowMap> shadow_maps;
  // What every backend reports whatever it draws: threads and triangles_in set; the stage
  // times and counts are the backend's to fill.
  FrameStats stats;
};

class FrameBackend {
 public:
  virtual ~FrameBackend() = default;

  // Plans the frame (throws InputError for options or a camera out of range, LimitError for a
  // frame over the memory limit) and draws it into `out`.
  FrameStats render(const SceneData& scene, const Camera& camera, const RenderOptions& options,
                    Framebuffer& out);

 protected:
  // Draws `plan` of `scene` into `out`: shadow maps (when plan.draw_shadow_maps) and the image.
  virtual FrameStats draw(const SceneData& scene, const FramePlan& plan, Framebuffer& out) = 0;

 private:
  FramePlan plan_;
  ShadowMapKey drawn_key_;  // what the backend's shadow maps were drawn for
  ShadowMapKey frame_key_;  // this frame's, compared with it (kept: no allocation per frame)
};

// Checks the options against SPEC's ranges (scene/option_ranges.h) and this build's abilities
// (throws InputError), and the frame's estimated memory against limits.max_frame_bytes
// (LimitError), shadow maps included when the scene is given.
void validate_options(const RenderOptions& options, const Limits& limits,
                      const SceneData* scene = nullptr);

// The view of the image pass: the sample grid (image × ssaa), msaa, cull mode and matrices.
FrameView camera_view(const Camera& camera, const RenderOptions& options);

}  // namespace facet
