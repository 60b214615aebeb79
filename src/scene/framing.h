// Automatic cameras (SPEC §2): where a camera stands to show the whole scene, the depth range
// that holds the scene as a camera sees it, and the turn that stands a model on its up axis.
#pragma once

#include <glm/mat4x4.hpp>

#include "scene/scene.h"

namespace facet {

// Scene::frame: the camera on `orbit` about the centre of the scene's bounding sphere, upright,
// at orbit.distance or else the nearest distance at which the sphere fits the narrower field of
// view of scene.options' aspect (perspective); an orthographic camera's height is fitted to the
// sphere whatever the distance. A camera that fits its depth range gets near_plane and
// far_plane set to frame_camera's fit from there; another keeps its own.
void frame_scene(SceneData& scene, const Orbit& orbit);

// The camera a frame is drawn with: `camera`, with near and far fitted to the scene's bounds
// when camera.fit_depth_range is set (its depth range as seen along the view, a little more,
// and near at least far / 1000, so float depth still separates the surfaces).
Camera frame_camera(const SceneData& scene, const Camera& camera);

// The rotation that turns `axis` onto +Y (a right-handed turn, so nothing is mirrored): for +Z,
// -90° about X, which brings a Z-up file's front (-Y) to +Z, where the default camera stands.
glm::mat4 up_axis_rotation(Axis axis);

}  // namespace facet
