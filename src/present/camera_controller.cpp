// Camera motion for the viewer: fly (W/A/S/D/Q/E), turn (arrows), orbit (drag) and dolly
// (wheel), each a rotation or translation of the eye and look-at point in world space, with the
// camera's up vector as the vertical.
#include "present/camera_controller.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/trigonometric.hpp>
#include <glm/vec3.hpp>

#include "core/vec3_conversion.h"

namespace facet {
namespace {

// A tenth of the scene's diagonal per second: the demo's 40 m floor takes ten seconds to cross,
// a single model at its framing distance about two.
constexpr float kMoveFractionPerSecond = 0.1f;

// Any unit vector perpendicular to `v` (unit).
glm::vec3 perpendicular(const glm::vec3& v) {
  const glm::vec3 axis = std::abs(v.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
  return glm::normalize(glm::cross(v, axis));
}

// Turns unit vector `dir` by `yaw` about `up` and changes its elevation above the plane normal
// to `up` by `pitch` (radians), keeping the elevation within ±limit.
glm::vec3 turn(const glm::vec3& dir, const glm::vec3& up, float yaw, float pitch, float limit) {
  glm::vec3 d = glm::angleAxis(yaw, up) * dir;
  if (pitch == 0.0f) return glm::normalize(d);
  const float elevation = std::asin(std::clamp(glm::dot(d, up), -1.0f, 1.0f));
  glm::vec3 heading = d - up * glm::dot(d, up);
  heading = glm::length(heading) > 1e-6f ? glm::normalize(heading) : perpendicular(up);
  const float e = std::clamp(elevation + pitch, -limit, limit);
  return glm::normalize(heading * std::cos(e) + up * std::sin(e));
}

}  // namespace

CameraController::CameraController(float scene_size)
    : scene_size_(std::isfinite(scene_size) && scene_size > 0 ? scene_size : 1.0f),
      move_speed_(kMoveFractionPerSecond * scene_size_) {}

bool CameraController::update(const InputState& input, double seconds, Camera& camera) const {
  auto axis = [&](Key plus, Key minus) {
    return float(int(input.is_held(plus)) - int(input.is_held(minus)));
  };
  const float forward = axis(Key::kW, Key::kS), sideways = axis(Key::kD, Key::kA),
              vertical = axis(Key::kQ, Key::kE), yaw_keys = axis(Key::kLeft, Key::kRight),
              pitch_keys = axis(Key::kUp, Key::kDown);
  const bool moves = forward != 0 || sideways != 0 || vertical != 0;
  const bool turns = yaw_keys != 0 || pitch_keys != 0;
  const bool orbits = input.drag_dx != 0 || input.drag_dy != 0;
  const bool dollies = input.wheel != 0;
  if (!(moves || turns || orbits || dollies)) return false;

  const float fast = input.is_held(Key::kShift) ? kFastFactor : 1.0f;
  const float dt = float(seconds);
  const float limit = glm::radians(kMaxElevationDegrees);
  glm::vec3 up = to_glm_vec3(camera.up);
  up = glm::length(up) > 0 ? glm::normalize(up) : glm::vec3(0, 1, 0);
  glm::vec3 eye = to_glm_vec3(camera.position), target = to_glm_vec3(camera.look_at);
  const float min_distance = 1e-3f * scene_size_;
  float distance = std::max(glm::length(target - eye), min_distance);
  glm::vec3 view = glm::length(target - eye) > 0 ? glm::normalize(target - eye) : -up;

  if (moves) {
    glm::vec3 right = glm::cross(view, up);
    right = glm::length(right) > 1e-6f ? glm::normalize(right) : perpendicular(view);
    const glm::vec3 step =
        (view * forward + right * sideways + up * vertical) * (move_speed_ * fast * dt);
    eye += step;
    target += step;
  }
  if (turns) {
    const float rate = glm::radians(kTurnDegreesPerSecond) * std::sqrt(fast) * dt;
    view = turn(view, up, yaw_keys * rate, pitch_keys * rate, limit);
    target = eye + view * distance;
  }
  if (orbits) {
    // Dragging right carries the scene to the right, i.e. the eye goes left about the target;
    // dragging down tips the scene towards the viewer, i.e. the eye rises.
    const float rate = glm::radians(kOrbitDegreesPerPixel);
    const glm::vec3 offset = turn(-view, up, -input.drag_dx * rate, input.drag_dy * rate, limit);
    eye = target + offset * distance;
    view = -offset;
  }
  if (dollies) {
    distance = std::max(distance * std::pow(kDollyPerNotch, input.wheel * fast), min_distance);
    eye = target - view * distance;
  }
  camera.position = to_vec3_array(eye);
  camera.look_at = to_vec3_array(target);
  return true;
}

}  // namespace facet
