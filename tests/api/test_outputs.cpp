// The per-pixel outputs of SPEC §10 and the cameras that make them, through the public API,
// against answers the tests compute themselves: ray-plane distances, the sphere's own normals,
// each object's depth alone, a brute-force raster of every triangle at every pixel centre, and
// the pinhole projection K·[R|t].
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>

#include "facet/facet.h"
#include "support/test_support.h"

namespace facet {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct MeshData {
  std::vector<float> positions, normals;
  std::vector<uint32_t> indices;
  MeshArrays arrays(bool with_normals = false) const {
    MeshArrays a;
    a.positions = positions.data();
    a.vertex_count = positions.size() / 3;
    a.indices = indices.data();
    a.triangle_count = indices.size() / 3;
    if (with_normals) a.normals = normals.data();
    return a;
  }
};

// A quad in the plane through `centre` spanned by the unit vectors u and v, 2·half wide.
MeshData quad(Vec3d centre, Vec3d u, Vec3d v, double half) {
  MeshData m;
  for (auto [su, sv] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}})
    for (int k = 0; k < 3; ++k)
      m.positions.push_back(float(centre[k] + half * (su * u[k] + sv * v[k])));
  m.indices = {0, 1, 2, 0, 2, 3};
  return m;
}

// A UV sphere of `segments` × `rings` with its exact normals.
MeshData sphere(Vec3d centre, double radius, int segments, int rings) {
  MeshData m;
  for (int r = 0; r <= rings; ++r)
    for (int s = 0; s <= segments; ++s) {
      const double theta = kPi * r / rings, phi = 2 * kPi * s / segments;
      const Vec3d n = {std::sin(theta) * std::cos(phi), std::cos(theta),
                       -std::sin(theta) * std::sin(phi)};
      for (int k = 0; k < 3; ++k) {
        m.positions.push_back(float(centre[k] + radius * n[k]));
        m.normals.push_back(float(n[k]));
      }
    }
  for (int r = 0; r < rings; ++r)
    for (int s = 0; s < segments; ++s) {
      const uint32_t a = r * (segments + 1) + s, b = a + segments + 1;
      m.indices.insert(m.indices.end(), {a, b, a + 1, a + 1, b, b + 1});
    }
  return m;
}

Scene lit_scene(int width, int height) {
  Scene scene;
  scene.options().width = width;
  scene.options().height = height;
  scene.options().aovs = aov_bit(Aov::kDepth) | aov_bit(Aov::kNormal) | aov_bit(Aov::kObjectId) |
                         aov_bit(Aov::kMaterialId) | aov_bit(Aov::kTriangleId) | aov_bit(Aov::kUv);
  scene.options().cull = CullMode::kNone;
  LightParams light;
  light.kind = LightKind::kDirectional;
  light.direction = {-1, -2, -1};
  scene.add_light(light);
  return scene;
}

// The unit-z ray of pixel (x, y) in the camera's frame (OpenGL axes; z = -1), for a centred
// perspective camera of vertical field of view fov_y.
Vec3d pixel_ray(int x, int y, int width, int height, double fov_y_degrees) {
  const double f = 0.5 * height / std::tan(0.5 * fov_y_degrees * kPi / 180);
  return {(x + 0.5 - 0.5 * width) / f, -(y + 0.5 - 0.5 * height) / f, -1.0};
}

TEST(Outputs, MetricDepthOfPlanesMatchesTheRayDistanceAtEveryPixel) {
  // Planes at 1, 10 and 90 with near 0.1 and far 100, face-on and tilted by 50°: depth along the
  // camera axis is the ray's parameter where it meets the plane, t = (n·p0)/(n·d) with d_z = -1.
  const int width = 160, height = 120;
  for (double distance : {1.0, 10.0, 90.0})
    for (double tilt_degrees : {0.0, 50.0}) {
      Scene scene = lit_scene(width, height);
      Camera& camera = scene.camera();
      camera.position = {0, 0, 0};
      camera.look_at = {0, 0, -1};
      camera.near_plane = 0.1f;
      camera.far_plane = 100;
      const double tilt = tilt_degrees * kPi / 180;
      const Vec3d normal = {0, std::sin(tilt), std::cos(tilt)};  // faces the camera
      const Vec3d u = {1, 0, 0}, v = {0, std::cos(tilt), -std::sin(tilt)};
      // Wide enough to fill the view; the tilted plane's far side stays short of the far plane.
      const double half = tilt_degrees == 0 ? distance * 2 : distance * 0.6;
      scene.add_mesh(quad({0, 0, -distance}, u, v, half).arrays());
      Renderer renderer;
      Framebuffer frame;
      renderer.render(scene, frame);
      int checked = 0;
      double worst = 0;
      for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
          const Vec3d d = pixel_ray(x, y, width, height, camera.fov_y_degrees);
          const double nd = normal[0] * d[0] + normal[1] * d[1] + normal[2] * d[2];
          const double t = (normal[2] * -distance) / nd;
          const float depth = frame.camera_depth[size_t(y) * width + x];
          if (std::isinf(depth)) continue;  // off the tilted quad
          // Facet rasterizes the plane through its vertices snapped to 1/256 pixel (SPEC §4),
          // which a tilted plane's depth feels: ln t changes by |n_xy|/(f·|n·d|) per pixel, so
          // a shift of up to √2/512 pixel moves it by that much (twice, for margin).
          const double f = 0.5 * height / std::tan(0.5 * camera.fov_y_degrees * kPi / 180);
          const double gradient = std::hypot(normal[0], normal[1]) / (f * std::abs(nd));
          const double bound = 1e-5 + 2 * std::sqrt(2.0) / 512 * gradient;
          worst = std::max(worst, std::abs(depth - t) / t / bound * 1e-5);
          ++checked;
        }
      EXPECT_GT(checked, width * height / 2) << distance << " " << tilt_degrees;
      // `worst` in units of 1e-5 relative: exactly that for the face-on planes (SPEC §10's
      // acceptance), the snapping bound above for the tilted ones.
      EXPECT_LT(worst, 1e-5) << "plane at " << distance << " tilted " << tilt_degrees;
    }
}

TEST(Outputs, NormalsOfATessellatedSphereMatchItsTrueNormalsWithinTheTessellationBound) {
  const int width = 200, height = 200, segments = 48, rings = 24;
  const Vec3d centre = {0.2, -0.1, -4};
  Scene scene = lit_scene(width, height);
  Camera& camera = scene.camera();
  camera.position = {0, 0, 0};
  camera.look_at = {0, 0, -1};
  camera.fov_y_degrees = 40;
  scene.add_mesh(sphere(centre, 1.0, segments, rings).arrays(true));
  Renderer renderer;
  Framebuffer frame;
  renderer.render(scene, frame);
  // A point of a flat triangle is a convex combination of its corners, and so is the
  // interpolated normal of their normals: both directions lie in the spherical triangle of the
  // corners, whose diameter bounds the angle between them. The largest is a cell's diagonal.
  const double cell_theta = kPi / rings, cell_phi = 2 * kPi / segments;
  const double bound = std::sqrt(cell_theta * cell_theta + cell_phi * cell_phi);
  double worst = 0;
  int checked = 0;
  for (int y = 1; y < height - 1; ++y)
    for (int x = 1; x < width - 1; ++x) {
      // The silhouette (a neighbour sees nothing) is left out: its centre may be clamped.
      bool interior = true;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
          interior = interior && frame.object_id[size_t(y + dy) * width + x + dx] == 0;
      if (!interior) continue;
      const size_t p = size_t(y) * width + x;
      const Vec3d d = pixel_ray(x, y, width, height, camera.fov_y_degrees);
      const double depth = frame.camera_depth[p];
      const Vec3d point = {d[0] * depth, d[1] * depth, d[2] * depth};
      Vec3d truth = {point[0] - centre[0], point[1] - centre[1], point[2] - centre[2]};
      const double length =
          std::sqrt(truth[0] * truth[0] + truth[1] * truth[1] + truth[2] * truth[2]);
      double cosine = 0;
      for (int k = 0; k < 3; ++k) cosine += truth[k] / length * frame.normal[p * 3 + k];
      worst = std::max(worst, std::acos(std::min(1.0, cosine)));
      ++checked;
    }
  EXPECT_GT(checked, 10000);
  EXPECT_LT(worst, bound) << "bound " << bound;
  EXPECT_GT(worst, 0.0);  // the normals are interpolated, not the test's own
}

TEST(Outputs, ObjectIdsAreTheArgminOfEachObjectsSoloDepth) {
  const int width = 160, height = 120;
  Scene scene = lit_scene(width, height);
  Camera& camera = scene.camera();
  camera.position = {0, 0.5, 6};
  camera.look_at = {0, 0, 0};
  const std::vector<Vec3d> centres = {{-1, 0, 0},
                                      {0, 0, -1.5},
                                      {1.1, 0.3, 0.5},
                                      {0.2, -0.6, 1.2},
                                      {9, 0, 0}};  // the last is outside the view
  for (const Vec3d& c : centres) scene.add_mesh(sphere(c, 0.8, 32, 16).arrays(true));
  Renderer renderer;
  Framebuffer all;
  renderer.render(scene, all);
  const size_t pixels = size_t(width) * height;
  std::vector<float> best(pixels, INFINITY);
  std::vector<int> argmin(pixels, -1);
  for (int o = 0; o < int(centres.size()); ++o) {
    for (int k = 0; k < int(centres.size()); ++k) scene.set_visible(k, k == o);
    Framebuffer solo;
    renderer.render(scene, solo);
    for (size_t p = 0; p < pixels; ++p)
      if (solo.camera_depth[p] < best[p]) {
        best[p] = solo.camera_depth[p];
        argmin[p] = o;
      }
  }
  std::vector<int> count_facet(centres.size() + 1), count_truth(centres.size() + 1);
  std::set<int> visible;
  int wrong = 0;
  for (size_t p = 0; p < pixels; ++p) {
    wrong += all.object_id[p] != argmin[p];
    ++count_facet[size_t(all.object_id[p] + 1)];
    ++count_truth[size_t(argmin[p] + 1)];
    if (all.object_id[p] >= 0) visible.insert(all.object_id[p]);
  }
  EXPECT_EQ(wrong, 0);
  EXPECT_EQ(count_facet, count_truth);
  EXPECT_EQ(visible, (std::set<int>{0, 1, 2, 3}));
  EXPECT_EQ(all.material_id[size_t(height / 2) * width + width / 2] >= 0, true);
}

TEST(Outputs, TriangleIdsMatchAnEveryPixelEveryTriangleRaster) {
  // Random triangles in front of a camera, drawn without culling; the reference tests every
  // pixel centre against every triangle with the camera's own projection, in double, and keeps
  // the nearest by window depth. Centres within 1/64 pixel of an edge (where snapping to 1/256
  // pixel decides) and near-ties in depth are left out.
  const int width = 96, height = 72;
  Scene scene = lit_scene(width, height);
  Camera& camera = scene.camera();
  camera.position = {0.3, 0.2, 3};
  camera.look_at = {0, 0, 0};
  camera.near_plane = 0.5f;
  camera.far_plane = 10;
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> coordinate(-1.2f, 1.2f);
  MeshData mesh;
  const int triangles = 40;
  for (int i = 0; i < triangles * 3; ++i) {
    for (int k = 0; k < 3; ++k) mesh.positions.push_back(coordinate(rng));
    mesh.indices.push_back(uint32_t(i));
  }
  scene.add_mesh(mesh.arrays());
  Renderer renderer;
  Framebuffer frame;
  renderer.render(scene, frame);

  // The projection facet uses: glm::lookAt and glm::perspective, written out in double.
  const Mat4d pose = camera_pose(camera);
  const Mat3d K = camera_intrinsics(camera, width, height);
  const double n = camera.near_plane, f = camera.far_plane;
  std::vector<std::array<double, 3>> screen(mesh.positions.size() / 3);
  for (size_t v = 0; v < screen.size(); ++v) {
    double local[3];  // camera frame: pose^T · (p - centre)
    for (int r = 0; r < 3; ++r) {
      local[r] = 0;
      for (int k = 0; k < 3; ++k)
        local[r] += pose[k * 4 + r] * (mesh.positions[v * 3 + k] - pose[k * 4 + 3]);
    }
    const double w = -local[2];
    const double z_ndc = (-(f + n) / (f - n) * local[2] - 2 * f * n / (f - n)) / w;
    // OpenCV pixel coordinates (centres at integers) plus 0.5: SPEC §4's.
    screen[v] = {K[0] * local[0] / w + K[2] + 0.5, K[4] * -local[1] / w + K[5] + 0.5,
                 z_ndc * 0.5 + 0.5};
  }
  int compared = 0, wrong = 0;
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const double px = x + 0.5, py = y + 0.5;
      double nearest = INFINITY, second = INFINITY;
      int id = -1;
      bool ambiguous = false;
      for (int t = 0; t < triangles; ++t) {
        const auto& a = screen[t * 3];
        const auto& b = screen[t * 3 + 1];
        const auto& c = screen[t * 3 + 2];
        auto edge = [&](const std::array<double, 3>& p, const std::array<double, 3>& q) {
          return (q[0] - p[0]) * (py - p[1]) - (q[1] - p[1]) * (px - p[0]);
        };
        const double area = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
        if (area == 0) continue;
        const double e0 = edge(b, c) / area, e1 = edge(c, a) / area, e2 = edge(a, b) / area;
        // Distance to the nearest edge in pixels, from the normalised edge function.
        auto distance = [&](const std::array<double, 3>& p, const std::array<double, 3>& q,
                            double e) {
          return std::abs(e * area) / std::hypot(q[0] - p[0], q[1] - p[1]);
        };
        const double margin =
            std::min({distance(b, c, e0), distance(c, a, e1), distance(a, b, e2)});
        const bool inside = e0 > 0 && e1 > 0 && e2 > 0;
        if (margin < 1.0 / 64) {
          ambiguous = true;
          continue;
        }
        if (!inside) continue;
        const double z = e0 * a[2] + e1 * b[2] + e2 * c[2];
        if (z < nearest) {
          second = nearest;
          nearest = z;
          id = t;
        } else {
          second = std::min(second, z);
        }
      }
      if (ambiguous || second - nearest < 1e-5) continue;
      ++compared;
      wrong += frame.triangle_id[size_t(y) * width + x] != id;
    }
  EXPECT_GT(compared, width * height / 2);
  EXPECT_EQ(wrong, 0);
}

TEST(Outputs, AnOpenCvCameraPutsADiscCentreWhereKRtProjectsIt) {
  const int width = 160, height = 120;
  // Off-centre principal point and non-square pixels.
  const Mat3d K = {150, 0, 70.25, 0, 140, 64.5, 0, 0, 1};
  // A camera turned 20° about y and 10° about x, 5 units from the origin.
  const double a = 20 * kPi / 180, b = 10 * kPi / 180;
  const Mat3d Ry = {std::cos(a), 0, std::sin(a), 0, 1, 0, -std::sin(a), 0, std::cos(a)};
  const Mat3d Rx = {1, 0, 0, 0, std::cos(b), -std::sin(b), 0, std::sin(b), std::cos(b)};
  Mat3d R{};
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      for (int k = 0; k < 3; ++k) R[r * 3 + c] += Rx[r * 3 + k] * Ry[k * 3 + c];
  const Vec3d t = {0.1, -0.2, 5};
  for (const Vec3d& offset :
       {Vec3d{0, 0, 0}, Vec3d{0.6, 0.3, 0}, Vec3d{-0.7, -0.4, 0.5}, Vec3d{0.9, -0.6, -0.8}}) {
    // The disc's centre 4 units ahead of the camera and `offset` beside it, in the world:
    // R^T·(c - t). Its plane faces the camera, so its picture is a circle about the centre's.
    const Vec3d centre = {offset[0], offset[1], 4 + offset[2]};
    Vec3d world{};
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 3; ++k) world[r] += R[k * 3 + r] * (centre[k] - t[k]);
    MeshData disc;
    const int segments = 128;
    const double radius = 0.3;  // about 11 pixels
    for (int k = 0; k < 3; ++k) disc.positions.push_back(float(world[k]));
    for (int s = 0; s < segments; ++s) {
      const double phi = 2 * kPi * s / segments;
      const Vec3d local = {radius * std::cos(phi), radius * std::sin(phi), 0};
      for (int r = 0; r < 3; ++r) {
        double v = world[r];
        for (int k = 0; k < 3; ++k) v += R[k * 3 + r] * local[k];
        disc.positions.push_back(float(v));
      }
      disc.indices.insert(disc.indices.end(),
                          {0, uint32_t(1 + s), uint32_t(1 + (s + 1) % segments)});
    }
    Scene scene = lit_scene(width, height);
    scene.options().ssaa = 4;
    scene.options().transparent_background = true;
    scene.add_mesh(disc.arrays());
    Camera camera = camera_from_pose(pose_from_opencv(R, t));
    set_intrinsics(camera, K);
    camera.near_plane = 0.1f;
    camera.far_plane = 50;
    scene.camera() = camera;
    Renderer renderer;
    Framebuffer frame;
    renderer.render(scene, frame);
    double sum = 0, sx = 0, sy = 0;
    for (int y = 0; y < height; ++y)
      for (int x = 0; x < width; ++x) {
        const double alpha = frame.rgba8[(size_t(y) * width + x) * 4 + 3] / 255.0;
        sum += alpha;
        sx += alpha * x;  // OpenCV's pixel centres are at integers
        sy += alpha * y;
      }
    ASSERT_GT(sum, 200);
    // K·[R|t]·world = K·offset' where offset' = R·world + t.
    Vec3d projected{};
    for (int r = 0; r < 3; ++r) {
      projected[r] = t[r];
      for (int k = 0; k < 3; ++k) projected[r] += R[r * 3 + k] * world[k];
    }
    const double expect_u = K[0] * projected[0] / projected[2] + K[2];
    const double expect_v = K[4] * projected[1] / projected[2] + K[5];
    EXPECT_NEAR(sx / sum, expect_u, 0.05) << offset[0] << "," << offset[1];
    EXPECT_NEAR(sy / sum, expect_v, 0.05) << offset[0] << "," << offset[1];
  }
}

TEST(Outputs, KAndPoseRoundTripBetweenOpenCvAndOpenGl) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> angle(-kPi, kPi), shift(-10, 10);
  for (int i = 0; i < 100; ++i) {
    // A random rotation from Euler angles.
    const double a = angle(rng), b = angle(rng), c = angle(rng);
    const Mat3d Rz = {std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1};
    const Mat3d Ry = {std::cos(b), 0, std::sin(b), 0, 1, 0, -std::sin(b), 0, std::cos(b)};
    const Mat3d Rx = {1, 0, 0, 0, std::cos(c), -std::sin(c), 0, std::sin(c), std::cos(c)};
    auto mul = [](const Mat3d& p, const Mat3d& q) {
      Mat3d m{};
      for (int r = 0; r < 3; ++r)
        for (int col = 0; col < 3; ++col)
          for (int k = 0; k < 3; ++k) m[r * 3 + col] += p[r * 3 + k] * q[k * 3 + col];
      return m;
    };
    const Mat3d R = mul(Rz, mul(Ry, Rx));
    const Vec3d t = {shift(rng), shift(rng), shift(rng)};
    Mat3d R2;
    Vec3d t2;
    opencv_from_pose(pose_from_opencv(R, t), R2, t2);
    for (int k = 0; k < 9; ++k) EXPECT_NEAR(R2[k], R[k], 1e-9);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(t2[k], t[k], 1e-9);
    const Mat3d K = {
        500 + shift(rng), 0, 320 + shift(rng), 0, 480 + shift(rng), 240 + shift(rng), 0, 0, 1};
    Camera camera;
    set_intrinsics(camera, K);
    const Mat3d K2 = camera_intrinsics(camera, 640, 480);
    for (int k = 0; k < 9; ++k) EXPECT_NEAR(K2[k], K[k], 1e-9);
  }
  // A look-at camera's K is glm::perspective's: square pixels, centred.
  Camera camera;
  camera.fov_y_degrees = 90;
  const Mat3d K = camera_intrinsics(camera, 200, 100);
  EXPECT_NEAR(K[0], 50, 1e-12);
  EXPECT_NEAR(K[4], 50, 1e-12);
  EXPECT_NEAR(K[2], 99.5, 1e-12);
  EXPECT_NEAR(K[5], 49.5, 1e-12);
}

TEST(Outputs, ACubeFromArraysRendersAsTheSameCubeFromAnObj) {
  const std::string dir = test::scratch_dir("Outputs.CubeFromArrays");
  const std::vector<float> positions = {-1, -1, -1, 1, -1, -1, 1, 1, -1, -1, 1, -1,
                                        -1, -1, 1,  1, -1, 1,  1, 1, 1,  -1, 1, 1};
  const std::vector<uint32_t> indices = {0, 2, 1, 0, 3, 2, 4, 5, 6, 4, 6, 7, 0, 1, 5, 0, 5, 4,
                                         3, 6, 2, 3, 7, 6, 0, 4, 7, 0, 7, 3, 1, 2, 6, 1, 6, 5};
  {
    std::ofstream obj(dir + "/cube.obj");
    for (size_t v = 0; v < positions.size(); v += 3)
      obj << "v " << positions[v] << " " << positions[v + 1] << " " << positions[v + 2] << "\n";
    for (size_t i = 0; i < indices.size(); i += 3)
      obj << "f " << indices[i] + 1 << " " << indices[i + 1] + 1 << " " << indices[i + 2] + 1
          << "\n";
  }
  Scene loaded = Scene::load(dir + "/cube.obj");
  loaded.options().width = 128;
  loaded.options().height = 96;
  loaded.frame({30, 25, 0});
  Scene built;
  MeshArrays arrays;
  arrays.positions = positions.data();
  arrays.vertex_count = positions.size() / 3;
  arrays.indices = indices.data();
  arrays.triangle_count = indices.size() / 3;
  built.add_mesh(arrays);
  built.camera() = loaded.camera();
  built.options() = loaded.options();
  Renderer renderer;
  Framebuffer a, b;
  renderer.render(loaded, a);
  renderer.render(built, b);
  EXPECT_EQ(a.rgba8, b.rgba8);
  int covered = 0;
  for (float d : a.depth) covered += d < 1;
  EXPECT_GT(covered, 1000);
}

TEST(Outputs, BadArraysAreRefusedNamingTheArgument) {
  Scene scene;
  std::vector<float> positions = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  std::vector<uint32_t> indices = {0, 1, 3};
  MeshArrays a;
  a.positions = positions.data();
  a.vertex_count = 3;
  a.indices = indices.data();
  a.triangle_count = 1;
  auto message = [&](auto&& call) {
    try {
      call();
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message([&] { scene.add_mesh(a); }),
            "indices: triangle 0 uses vertex 3, but there are 3 vertices");
  indices[2] = 2;
  positions[4] = NAN;
  EXPECT_EQ(message([&] { scene.add_mesh(a); }), "positions: row 1 is not finite");
  positions[4] = 0;
  EXPECT_EQ(message([&] { scene.add_mesh(a, 5); }), "material: no material 5 (the scene has 0)");
  EXPECT_EQ(message([&] { scene.set_visible(2, false); }), "object 2 does not exist (there are 0)");
  EXPECT_EQ(scene.add_mesh(a), 0);
  Mat4d singular{};
  singular[15] = 1;
  EXPECT_EQ(message([&] { scene.set_transform(0, singular); }),
            "transform is singular: it flattens the mesh");
  EXPECT_EQ(message([&] {
              camera_from_pose({1, 0, 0, 0, 0, 2, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1});
            }),
            "pose: the upper 3×3 must be a rotation (orthonormal, determinant +1)");
}

}  // namespace
}  // namespace facet
