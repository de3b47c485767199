// What a frame draws: meshes placed with materials, one point light, the room's bounds and a
// camera. makeTestScene() builds the foundation's test room until the museum assets exist.
#pragma once
#include <glm/glm.hpp>

#include <memory>
#include <string>
#include <vector>

#include "mesh.hpp"
#include "shading.hpp"

namespace ew {

struct Material {
  glm::vec3 albedo{0.8f};  // linear RGB
  float specular = 0.2f;   // scales the specular term
  float shininess = 32.0f;  // Blinn-Phong exponent, 1..255
  float checker = 0.0f;     // procedural checker cells per uv unit (metres); 0 = plain
};

struct DrawItem {
  const GpuMesh* mesh = nullptr;
  glm::mat4 model{1.0f};
  Material material;
  // False for a closed room's own shell: seen from a light inside it, it shadows nothing of
  // itself, so it is neither drawn into the shadow map nor counted in the shadow frustum's fit.
  bool castsShadow = true;
};

// The mesh's bounding sphere placed by the item's model matrix (radius scaled by its largest axis).
BoundingSphere worldBounds(const DrawItem& item);

struct Camera {
  glm::vec3 position{0.0f, 1.7f, 5.0f};
  glm::vec3 target{0.0f};
  float fovY = glm::radians(60.0f);
  float nearZ = 0.05f, farZ = 60.0f;
  glm::mat4 view() const;
  glm::mat4 proj(float aspect) const;
};

struct Scene {
  std::string name;
  std::vector<std::unique_ptr<GpuMesh>> meshes;
  std::vector<DrawItem> items;
  PointLight light;
  glm::vec3 ambient{0.03f};
  Aabb room;
  Camera camera;
  std::vector<BoundingSphere> shadowCasters() const;
};

// The test room's meshes on the CPU, in the order of Scene::meshes: the room (inward box), the unit
// cube and the sphere of diameter 1. makeTestScene uploads these; tests ray-cast them.
std::vector<MeshData> testSceneMeshes();

// A closed 20 x 6 x 14 m room with a gold sphere on a block in the middle, blocks, spheres and a
// pillar around it, and the light 1.5 m under the ceiling above the centre.
Scene makeTestScene();

// Everything one frame's passes read besides the draw list.
struct FrameInputs {
  int width = 0, height = 0;
  glm::vec3 cameraPos{0.0f};
  glm::mat4 view{1.0f}, proj{1.0f}, viewProj{1.0f}, invViewProj{1.0f};
  PointLight light;
  glm::vec3 ambient{0.0f};
  LightView lightView;
};

FrameInputs makeFrameInputs(const Scene& scene, const Camera& camera, int width, int height);

}  // namespace ew
