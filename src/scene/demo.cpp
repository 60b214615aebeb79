// The built-in demo scene: generated in code, so `facet render` works with no files at all.
// It shows every feature the renderer has: a textured floor, lit glossy and matte objects, an
// emissive one, a point light and a directional light.
#include <glm/gtc/matrix_transform.hpp>

#include "scene/primitives.h"
#include "scene/scene_loader.h"

namespace facet {

std::unique_ptr<SceneData> make_demo_scene(const LoadOptions& options) {
  auto scene = std::make_unique<SceneData>();
  scene->limits = options.limits;
  scene->source = "demo";
  scene->camera.position = {0.0f, 2.4f, 6.5f};
  scene->camera.look_at = {0.0f, 0.6f, 0.0f};
  scene->camera.fov_y_degrees = 50.0f;
  scene->camera.far_plane = 60.0f;
  scene->options.background = {0.02f, 0.025f, 0.04f};
  scene->options.filter = TextureFilter::kTrilinear;
  scene->options.shadows = ShadowMode::kMap;
  scene->options.shadow_map_size = 2048;
  scene->options.msaa = 4;
  scene->ambient = glm::vec3(0.03f, 0.03f, 0.035f);

  scene->textures.push_back(make_checker_texture());
  auto add = [&](MeshGeometry geometry, glm::vec3 position, Material material,
                 glm::vec3 rotate_degrees = glm::vec3(0.0f)) {
    Object object;
    object.geometry = std::make_shared<MeshGeometry>(std::move(geometry));
    glm::mat4 m = glm::translate(glm::mat4(1.0f), position);
    m = glm::rotate(m, glm::radians(rotate_degrees.y), glm::vec3(0, 1, 0));
    m = glm::rotate(m, glm::radians(rotate_degrees.x), glm::vec3(1, 0, 0));
    object.model = m;
    scene->materials.push_back(material);
    object.materials.push_back(int(scene->materials.size()) - 1);
    scene->objects.push_back(std::move(object));
  };

  Material floor;
  floor.kd = glm::vec3(0.8f);
  floor.ks = glm::vec3(0.04f);
  floor.ns = 32.0f;
  floor.map_kd = 0;
  add(make_plane({40.0f, 40.0f}, {10.0f, 10.0f}), {0.0f, 0.0f, 0.0f}, floor);

  Material red;
  red.kd = {0.8f, 0.12f, 0.1f};
  red.ks = glm::vec3(0.5f);
  red.ns = 96.0f;
  add(make_sphere(0.7f, 64, 32), {-1.6f, 0.7f, 0.2f}, red);

  Material gold;
  gold.kd = {0.6f, 0.42f, 0.12f};
  gold.ks = {0.7f, 0.55f, 0.3f};
  gold.ns = 48.0f;
  add(make_torus(0.6f, 0.22f, 64, 32), {0.2f, 0.85f, -0.6f}, gold, {60.0f, 20.0f, 0.0f});

  Material blue;
  blue.kd = {0.15f, 0.3f, 0.75f};
  blue.ks = glm::vec3(0.1f);
  blue.ns = 16.0f;
  add(make_cube(glm::vec3(1.0f)), {1.8f, 0.5f, 0.6f}, blue, {0.0f, 30.0f, 0.0f});

  Material lamp;
  lamp.kd = glm::vec3(0.1f);
  lamp.ke = {1.6f, 0.9f, 0.3f};
  add(make_sphere(0.15f, 24, 12), {0.9f, 0.15f, 1.6f}, lamp);

  Light point;
  point.type = LightType::kPoint;
  point.position = {2.5f, 4.0f, 3.0f};
  point.color = {1.0f, 0.92f, 0.8f};
  point.power = 700.0f;
  scene->lights.push_back(point);

  Light sky;
  sky.type = LightType::kDirectional;
  sky.direction = glm::normalize(glm::vec3(-0.5f, -1.0f, -0.3f));
  sky.color = {0.55f, 0.65f, 0.9f};
  sky.irradiance = 1.2f;
  scene->lights.push_back(sky);
  check_triangle_limit(scene->triangle_count(), "demo", options.limits);
  return scene;
}

}  // namespace facet
