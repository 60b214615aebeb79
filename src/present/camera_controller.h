// Turns held keys and mouse motion into camera motion for the viewer (SPEC §8). Motion is
// time-based: speeds are in scene units (or degrees) per second, so the camera moves the same
// distance whatever the frame rate. Speeds scale with the scene's size, so a 10 cm model and a
// 100 m city take about as long to cross.
#pragma once

#include "facet/facet.h"
#include "present/presenter.h"

namespace facet {

class CameraController {
 public:
  // scene_size: the diagonal of the scene's bounding box (anything not finite or <= 0 counts
  // as 1 unit).
  explicit CameraController(float scene_size);

  // Moves `camera` by what `input` holds over `seconds`: W/S along the view, A/D sideways, Q/E
  // along the camera's up vector, arrows turn about the eye, a left-button drag orbits the eye
  // about the look-at point, the wheel moves it towards or away from that point; Shift speeds
  // all of it up. Returns whether the camera changed (it is left bit for bit as it was if not).
  bool update(const InputState& input, double seconds, Camera& camera) const;

  float move_speed() const { return move_speed_; }  // units per second, without Shift

  static constexpr float kFastFactor = 4;  // Shift
  static constexpr float kTurnDegreesPerSecond = 90;
  static constexpr float kOrbitDegreesPerPixel = 0.3f;
  static constexpr float kDollyPerNotch = 0.85f;     // distance factor per wheel notch towards
  static constexpr float kMaxElevationDegrees = 85;  // keeps the view off the up axis, where
                                                     // lookAt's basis degenerates

 private:
  float scene_size_;
  float move_speed_;
};

}  // namespace facet
