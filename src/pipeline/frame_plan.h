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
  RenderOptions options;   // validated: within SPEC's ranges and this build's abilities
  Camera camera;           // the scene's, validated, with its fitted depth range (frame_camera)
  FrameView view;          // the image pass (camera_view)
  FrameLighting lighting;  // the scene's lights and the rig's, placed for `camera`
  // options.background, or black where it is transparent: the resolve then divides the covered
  // samples' colour by their share, and black samples add nothing to it.
  glm::vec3 background{0.0f};
  int threads = 1;  // workers: options.threads, or every core for 0
  // Where V_i comes from: options.shadows, but off when the frame has no light.
  ShadowMode shadows = ShadowMode::kOff;
  // shadows == kMap and the maps of the backend's last frame were drawn for another key (or
  // options.cache_shadows is off): every face is drawn again this frame.
  bool draw_shadow_maps = false;
  // With draw_shadow_maps, the shadow passes: each light's map with its faces' matrices
  // (plan_shadow_maps), for the backend to draw.
  std::vector<ShadowMap> shadow_maps;
  // What every backend reports whatever it draws: threads, triangles_in and the warnings known
  // before drawing set; the stage times and counts are the backend's to fill.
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
// (LimitError), shadow maps included when the frame's lights are given.
void validate_options(const RenderOptions& options, const Limits& limits,
                      const std::vector<Light>* lights = nullptr);

// What Scene::check and FrameBackend::render refuse before drawing: the camera (camera_error),
// then the options for the lights the frame would have. Returns the frame's camera, its depth
// range fitted and an up parallel to the view replaced (the warning saying so added to
// `warnings`, where given).
Camera check_frame(const SceneData& scene, const Camera& camera, const RenderOptions& options,
                   FrameLighting& lighting, std::vector<std::string>* warnings = nullptr);

// The view of the image pass: the sample grid (image × ssaa), msaa, cull mode and matrices.
FrameView camera_view(const Camera& camera, const RenderOptions& options);

}  // namespace facet
