#include "scene.hpp"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>

namespace ew {

glm::mat4 Camera::view() const { return glm::lookAt(position, target, glm::vec3(0, 1, 0)); }
glm::mat4 Camera::proj(float aspect) const { return glm::perspective(fovY, aspect, nearZ, farZ); }

BoundingSphere worldBounds(const DrawItem& item) {
  return placeBounds(item.mesh->bounds(), item.mesh->box(), item.model);
}

std::vector<BoundingSphere> Scene::shadowCasters() const {
  std::vector<BoundingSphere> out;
  for (const DrawItem& item : items)
    if (item.castsShadow) out.push_back(worldBounds(item));
  return out;
}

std::vector<MeshData> testSceneMeshes() {
  return {makeBox({10.0f, 3.0f, 7.0f}, true), makeBox({0.5f, 0.5f, 0.5f}), makeSphere(0.5f, 48, 24)};
}

Scene makeTestScene() {
  Scene s;
  s.name = "test room";
  s.room = {{-10.0f, 0.0f, -7.0f}, {10.0f, 6.0f, 7.0f}};
  const std::vector<MeshData> cpu = testSceneMeshes();
  const char* names[] = {"Mesh.Room", "Mesh.Cube", "Mesh.Sphere"};
  for (size_t i = 0; i < cpu.size(); ++i) s.meshes.push_back(std::make_unique<GpuMesh>(cpu[i], names[i]));
  const GpuMesh *room = s.meshes[0].get(), *cube = s.meshes[1].get(), *sphere = s.meshes[2].get();

  const Material stone{{0.62f, 0.58f, 0.52f}, 0.15f, 24.0f, 1.0f};
  const Material plaster{{0.55f, 0.55f, 0.58f}, 0.1f, 16.0f, 0.0f};
  const Material gold{{1.0f, 0.71f, 0.29f}, 1.0f, 96.0f, 0.0f};
  const Material bronze{{0.55f, 0.33f, 0.18f}, 0.8f, 64.0f, 0.0f};
  const auto at = [](glm::vec3 p, glm::vec3 size) { return glm::scale(glm::translate(glm::mat4(1), p), size); };

  s.items.push_back({room, at({0, 3, 0}, glm::vec3(1)), stone, false});
  s.items.push_back({cube, at({0, 0.5f, 0}, glm::vec3(1)), plaster});        // plinth
  s.items.push_back({sphere, at({0, 1.5f, 0}, glm::vec3(1)), gold});         // on it
  s.items.push_back({cube, at({4, 0.6f, 3}, {0.8f, 1.2f, 0.8f}), plaster});  // blocks
  s.items.push_back({cube, at({-4, 0.6f, -3}, {0.8f, 1.2f, 0.8f}), plaster});
  s.items.push_back({sphere, at({-4, 0.6f, 3}, glm::vec3(1.2f)), bronze});   // spheres
  s.items.push_back({sphere, at({4, 0.6f, -3}, glm::vec3(1.2f)), bronze});
  s.items.push_back({cube, at({-7, 1.5f, 0}, {0.6f, 3.0f, 0.6f}), plaster});  // pillar

  s.light = {{0.0f, 4.5f, 0.0f}, {1.0f, 0.93f, 0.82f}, 6.0f, {1.0f, 0.09f, 0.032f}};
  s.ambient = glm::vec3(0.06f);
  s.camera.position = {7.5f, 3.2f, 5.5f};
  s.camera.target = {0.0f, 0.8f, 0.0f};
  return s;
}

FrameInputs makeFrameInputs(const Scene& scene, const Camera& camera, int width, int height) {
  FrameInputs f;
  f.width = width;
  f.height = height;
  f.cameraPos = camera.position;
  f.view = camera.view();
  f.proj = camera.proj(height > 0 ? static_cast<float>(width) / static_cast<float>(height) : 1.0f);
  f.viewProj = f.proj * f.view;
  f.invViewProj = glm::inverse(f.viewProj);
  f.light = scene.light;
  f.ambient = scene.ambient;
  f.lightView = fitShadowFrustum(scene.light, scene.shadowCasters(), scene.room);
  return f;
}

}  // namespace ew
