// Camera poses and intrinsics of include/facet/facet.h (SPEC §10), in double precision: the
// OpenGL pose (camera to world; x right, y up, looking down -z), OpenCV's extrinsics (world to
// camera; x right, y down, z forward) and K (pixel centres at integers).
#include <cmath>
#include <string>

#include "facet/facet.h"

namespace facet {
namespace {

double dot(const Vec3d& a, const Vec3d& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
Vec3d cross(const Vec3d& a, const Vec3d& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
Vec3d scaled(const Vec3d& v, double s) {
  return {v[0] * s, v[1] * s, v[2] * s};
}
Vec3d column(const Mat4d& m, int c) {
  return {m[c], m[4 + c], m[8 + c]};
}
Vec3d to_double(const Vec3& v) {
  return {v[0], v[1], v[2]};
}
Vec3 to_float(const Vec3d& v) {
  return {float(v[0]), float(v[1]), float(v[2])};
}

}  // namespace

Mat4d look_at_pose(const Vec3d& position, const Vec3d& target, const Vec3d& up) {
  for (const Vec3d* v : {&position, &target, &up})
    for (double x : *v)
      if (!std::isfinite(x))
        throw InputError("the camera's position, target and up must be finite");
  const Vec3d view = {target[0] - position[0], target[1] - position[1], target[2] - position[2]};
  const double view_length = std::sqrt(dot(view, view));
  if (view_length == 0) throw InputError("the camera's position and target are the same point");
  const Vec3d forward = scaled(view, 1 / view_length);
  const Vec3d side = cross(forward, up);
  const double side_length = std::sqrt(dot(side, side));
  // As check_camera judges an up parallel to the view (see fix_parallel_up).
  if (!(side_length >= 1e-6 * std::sqrt(dot(up, up))))
    throw InputError("the camera's up is zero or parallel to its view direction");
  const Vec3d x = scaled(side, 1 / side_length), y = cross(x, forward);
  return {x[0], y[0], -forward[0], position[0],  //
          x[1], y[1], -forward[1], position[1],  //
          x[2], y[2], -forward[2], position[2],  //
          0,    0,    0,           1};
}

Mat4d pose_from_opencv(const Mat3d& R, const Vec3d& t) {
  // Camera to world in OpenCV's axes is R^T with the centre -R^T·t; OpenGL's axes are OpenCV's
  // with y and z negated, which negates the pose's second and third columns.
  Mat4d pose{};
  for (int r = 0; r < 3; ++r) {
    pose[r * 4 + 0] = R[0 * 3 + r];
    pose[r * 4 + 1] = -R[1 * 3 + r];
    pose[r * 4 + 2] = -R[2 * 3 + r];
    pose[r * 4 + 3] = -(R[0 * 3 + r] * t[0] + R[1 * 3 + r] * t[1] + R[2 * 3 + r] * t[2]);
  }
  pose[15] = 1;
  return pose;
}

void opencv_from_pose(const Mat4d& pose, Mat3d& R, Vec3d& t) {
  for (int r = 0; r < 3; ++r) {
    R[0 * 3 + r] = pose[r * 4 + 0];
    R[1 * 3 + r] = -pose[r * 4 + 1];
    R[2 * 3 + r] = -pose[r * 4 + 2];
  }
  const Vec3d centre = column(pose, 3);
  for (int r = 0; r < 3; ++r)
    t[r] = -(R[r * 3] * centre[0] + R[r * 3 + 1] * centre[1] + R[r * 3 + 2] * centre[2]);
}

Camera camera_from_pose(const Mat4d& pose, const Camera& base, const char* what) {
  for (double v : pose)
    if (!std::isfinite(v)) throw InputError(std::string(what) + " must be finite");
  if (pose[12] != 0 || pose[13] != 0 || pose[14] != 0 || pose[15] != 1)
    throw InputError(std::string(what) + ": the last row must be 0 0 0 1");
  const Vec3d x = column(pose, 0), y = column(pose, 1), z = column(pose, 2);
  constexpr double kTolerance = 1e-5;
  const bool orthonormal =
      std::abs(dot(x, x) - 1) < kTolerance && std::abs(dot(y, y) - 1) < kTolerance &&
      std::abs(dot(z, z) - 1) < kTolerance && std::abs(dot(x, y)) < kTolerance &&
      std::abs(dot(x, z)) < kTolerance && std::abs(dot(y, z)) < kTolerance;
  if (!orthonormal || dot(cross(x, y), z) < 0)
    throw InputError(std::string(what) +
                     ": the upper 3×3 must be a rotation (orthonormal, determinant +1)");
  Camera camera = base;
  const Vec3d position = column(pose, 3);
  camera.position = to_float(position);
  camera.look_at = to_float({position[0] - z[0], position[1] - z[1], position[2] - z[2]});
  camera.up = to_float(y);
  return camera;
}

Mat4d camera_pose(const Camera& camera) {
  return look_at_pose(to_double(camera.position), to_double(camera.look_at), to_double(camera.up));
}

Mat3d camera_intrinsics(const Camera& camera, int width, int height) {
  if (camera.projection == Projection::kOrthographic)
    throw InputError("an orthographic camera has no pinhole intrinsics K");
  if (camera.fx > 0) return {camera.fx, 0, camera.cx, 0, camera.fy, camera.cy, 0, 0, 1};
  // glm::perspective: the focal length in pixels of the picture's height, square pixels, and
  // the principal point at the image centre, (W - 1)/2 with OpenCV's pixel centres.
  const double pi = 3.14159265358979323846;
  const double f = 0.5 * height / std::tan(0.5 * double(camera.fov_y_degrees) * pi / 180.0);
  return {f, 0, 0.5 * (width - 1), 0, f, 0.5 * (height - 1), 0, 0, 1};
}

void set_intrinsics(Camera& camera, const Mat3d& K, const char* what) {
  for (double v : K)
    if (!std::isfinite(v)) throw InputError(std::string(what) + " must be finite");
  if (K[1] != 0 || K[3] != 0 || K[6] != 0 || K[7] != 0 || K[8] != 1)
    throw InputError(std::string(what) + " must be [[fx, 0, cx], [0, fy, cy], [0, 0, 1]]");
  if (!(K[0] > 0 && K[4] > 0)) throw InputError(std::string(what) + ": fx and fy must be > 0");
  camera.projection = Projection::kPerspective;
  camera.fx = K[0];
  camera.fy = K[4];
  camera.cx = K[2];
  camera.cy = K[5];
}

}  // namespace facet
