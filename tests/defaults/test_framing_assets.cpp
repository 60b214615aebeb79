// Acceptance 1 and 2 of issue 16 on the shared models (skipped without ../shared/assets, failed
// under FACET_REQUIRE_ASSETS=1): every view of a turntable is lit (the rig turns with the
// camera), and a camera anywhere from 1.5 to 50 bounding radii away always shows the model
// (near and far follow it), closer ones show it or say why not.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <glm/geometric.hpp>
#include <glm/vec3.hpp>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "facet/facet.h"
#include "support/test_support.h"

namespace facet {
namespace {

namespace fs = std::filesystem;

// Mean Rec. 709 luminance of the linear colour over the pixels of alpha 255.
double mean_luminance(const Framebuffer& frame) {
  double sum = 0;
  size_t count = 0;
  for (size_t p = 0; p < size_t(frame.width) * frame.height; ++p) {
    if (frame.rgba8[p * 4 + 3] != 255) continue;
    const float* rgb = &frame.linear[p * 3];
    sum += 0.2126 * rgb[0] + 0.7152 * rgb[1] + 0.0722 * rgb[2];
    ++count;
  }
  return count ? sum / double(count) : 0;
}

TEST(Turntable, EveryViewIsLit) {
  FACET_REQUIRE_ASSETS_OR_SKIP();
  // Fewer views under the sanitizers, which run many times slower (the acceptance is 36).
  const int views = test::kSanitizerBuild ? 6 : 36;
  for (const char* model :
       {"stanford_bunny/stanford-bunny.obj", "spot/spot_triangulated.obj",
        "stanford_dragon_100k/dragon.obj", "tinyrenderer_diablo3_pose/diablo3_pose.obj"}) {
    SCOPED_TRACE(model);
    Scene scene = Scene::load(test::shared_path(std::string("assets/") + model));
    scene.options().width = 200;
    scene.options().height = 150;
    scene.options().transparent_background = true;
    scene.options().aovs |= facet::aov_bit(facet::Aov::kLinear);
    Renderer renderer;
    Framebuffer frame;
    double dimmest = INFINITY, brightest = 0;
    int dimmest_view = -1;
    for (int view = 0; view < views; ++view) {
      scene.frame(Orbit{360.0f * float(view) / float(views), 20, 0});
      const FrameStats stats = renderer.render(scene, frame);
      for (const std::string& warning : stats.warnings) ADD_FAILURE() << warning;
      const double luminance = mean_luminance(frame);
      if (luminance < dimmest) {
        dimmest = luminance;
        dimmest_view = view;
      }
      brightest = std::max(brightest, luminance);
    }
    std::printf("  %s: mean luminance %.4f..%.4f over %d views (ratio %.3f, dimmest at %d°)\n",
                model, dimmest, brightest, views, dimmest / brightest, dimmest_view * 360 / views);
    EXPECT_GE(dimmest, 0.6 * brightest) << "view " << dimmest_view;
  }
}

// The unit normal of the plane all of an OBJ's vertices lie in, or nullopt when they do not (the
// test's own reading of its `v` lines).
std::optional<glm::dvec3> plane_normal(const fs::path& path, double radius) {
  std::ifstream obj(path);
  std::vector<glm::dvec3> points;
  for (std::string line; std::getline(obj, line);) {
    glm::dvec3 p;
    if (std::sscanf(line.c_str(), "v %lf %lf %lf", &p.x, &p.y, &p.z) == 3) points.push_back(p);
  }
  glm::dvec3 normal(0);
  for (size_t i = 2; i < points.size() && glm::length(normal) < 1e-9; ++i)
    normal = glm::cross(points[1] - points[0], points[i] - points[0]);
  if (glm::length(normal) < 1e-12) return std::nullopt;
  normal = glm::normalize(normal);
  for (const glm::dvec3& p : points)
    if (std::abs(glm::dot(p - points[0], normal)) > 1e-6 * radius) return std::nullopt;
  return normal;
}

TEST(RandomCameras, AlwaysShowTheModelOrSayWhy) {
  FACET_REQUIRE_ASSETS_OR_SKIP();
  std::vector<fs::path> models;
  for (const auto& entry : fs::recursive_directory_iterator(test::shared_path("assets")))
    if (entry.path().extension() == ".obj") models.push_back(entry.path());
  std::sort(models.begin(), models.end());
  ASSERT_GT(models.size(), 20u);
  const int cameras = test::kSanitizerBuild ? 10 : 100;
  std::mt19937 random(16);
  int loaded = 0;
  for (const fs::path& path : models) {
    std::optional<Scene> scene;
    try {
      scene.emplace(Scene::load(path.string()));
    } catch (const InputError& e) {
      // The tinyobjloader corpus holds broken files on purpose (tests/io checks each).
      std::printf("  %s: not loaded (%s)\n", path.filename().c_str(), e.what());
      continue;
    }
    ++loaded;
    SCOPED_TRACE(path.string());
    // SPEC's default picture is 1280×720; half of it still shows a model 50 radii away as a
    // disc some 20 pixels across.
    scene->options().width = 640;
    scene->options().height = 360;
    const SceneInfo info = scene->info();
    double centre[3], radius = 0;
    for (int k = 0; k < 3; ++k) {
      centre[k] = 0.5 * (info.bounds_min[k] + info.bounds_max[k]);
      radius += std::pow(info.bounds_max[k] - info.bounds_min[k], 2);
    }
    radius = 0.5 * std::sqrt(radius);
    // A flat model (a quad, a lone triangle) has no area seen edge-on from any distance: there
    // the warning is what must come.
    const std::optional<glm::dvec3> flat = plane_normal(path, radius);
    Renderer renderer;
    Framebuffer frame;
    int hidden_close = 0, hidden_edge_on = 0;
    for (int c = 0; c < cameras; ++c) {
      // A direction uniform on the sphere; a distance log-uniform in 0.5..50 radii.
      std::normal_distribution<double> normal;
      double direction[3] = {normal(random), normal(random), normal(random)};
      const double length = std::sqrt(direction[0] * direction[0] + direction[1] * direction[1] +
                                      direction[2] * direction[2]);
      const double radii = 0.5 * std::pow(100.0, std::uniform_real_distribution<>(0, 1)(random));
      Camera& camera = scene->camera();
      for (int k = 0; k < 3; ++k) {
        camera.position[k] = float(centre[k] + direction[k] / length * radii * radius);
        camera.look_at[k] = float(centre[k]);
      }
      camera.up = {0, 1, 0};
      const FrameStats stats = renderer.render(*scene, frame);
      const bool shows =
          std::any_of(frame.depth.begin(), frame.depth.end(), [](float d) { return d < 1.0f; });
      bool warned = false;
      for (const std::string& w : stats.warnings)
        warned |= w.find("no triangle is visible") != std::string::npos;
      EXPECT_NE(shows, warned) << "camera " << c << " at " << radii << " radii";
      if (shows) continue;
      const double grazing =
          flat ? std::abs(
                     glm::dot(glm::dvec3(direction[0], direction[1], direction[2]) / length, *flat))
               : 1.0;
      if (radii < 1.5) {
        ++hidden_close;
      } else if (grazing < 0.05) {  // within 3° of edge-on
        ++hidden_edge_on;
      } else {
        ADD_FAILURE() << "camera " << c << " at " << radii << " radii shows nothing";
      }
    }
    if (hidden_close || hidden_edge_on)
      std::printf(
          "  %s: hidden, with the warning, from %d camera(s) inside 1.5 radii and %d "
          "seeing the flat model within 3° of edge-on\n",
          path.filename().c_str(), hidden_close, hidden_edge_on);
  }
  EXPECT_GT(loaded, 15);
}

}  // namespace
}  // namespace facet
