// What a frame draws: meshes placed with materials (instances of the same mesh and material are
// drawn together), the animated meshes' keyframes, one point light, the room or the scene's
// bounds, and a camera. Scenes come from a glTF file through SceneData (makeScene: the museum,
// or any user file) or are built in code (makeTestScene: the test room the pass tests use).
#pragma once
#include <glm/glm.hpp>

#include <memory>
#include <string>
#include <vector>

#include "animation.hpp"
#include "mesh.hpp"
#include "scene_data.hpp"
#include "shading.hpp"
#include "texture.hpp"

namespace ew {

struct Material {
  std::string name;
  glm::vec3 albedo{0.8f};   // linear RGB; multiplies the albedo map
  float specular = 0.2f;    // scales the specular term; multiplies the specular map
  float shininess = 32.0f;  // Blinn-Phong exponent, 1..255
  float checker = 0.0f;     // procedural checker cells per uv unit (the test room); 0 = plain
  // Maps; null where the material has none.
  const GpuTexture *albedoMap = nullptr, *normalMap = nullptr, *specularMap = nullptr, *heightMap = nullptr;
  bool normalIsDxt5nm = false;  // x in alpha, y in green, z rebuilt; else xyz in rgb
  float normalScale = 1.0f;     // scales the map's x and y
  float parallaxDepth = 0.0f;   // of the height map, in uv units; 0 = no parallax
};

struct DrawItem {
  const GpuMesh* mesh = nullptr;
  glm::mat4 model{1.0f};
  const Material* material = nullptr;
  // False for a closed room's own shell: seen from a light inside it, it shadows nothing of
  // itself, so it is neither drawn into the shadow map nor counted in the shadow frustum's fit.
  bool castsShadow = true;
};

// The mesh's bounding sphere placed by the item's model matrix (placeBounds).
BoundingSphere worldBounds(const DrawItem& item);

struct Camera {
  glm::vec3 position{0.0f, 1.7f, 5.0f};
  glm::vec3 target{0.0f};
  float fovY = glm::radians(60.0f);  // vertical, in a frame at least minAspect wide
  // The narrowest frame (width / height) that fovY is meant for. A narrower one gets a taller
  // field, so that its horizontal one stays what fovY gives at minAspect: what a view holds at
  // its sides stays in view in a square or portrait window (the overview's dragons, and the
  // tour's stops in a narrow window). Widened to at most 170 degrees. 0 keeps fovY at every aspect.
  float minAspect = 1.0f;
  float nearZ = 0.05f, farZ = 60.0f;
  float fovYAt(float aspect) const;
  glm::mat4 view() const;
  glm::mat4 proj(float aspect) const;
};

// A mesh whose vertices follow keyframes.
struct AnimatedMesh {
  const GpuMesh* mesh = nullptr;
  KeyframeTrack track;
  std::vector<KeyVertex> pose;  // scratch for the blended vertices
};

struct Scene {
  std::string name;
  std::vector<std::unique_ptr<GpuMesh>> meshes;
  std::vector<std::unique_ptr<GpuTexture>> textures;
  std::vector<std::unique_ptr<Material>> materials;
  std::vector<DrawItem> items;
  std::vector<AnimatedMesh> animated;
  PointLight light;
  glm::vec3 ambient{0.03f};
  Aabb room;  // the receivers: the room's box, or the scene's bounds
  Camera camera;  // the overview, `frame`'s camera without --eye/--look
  // The tour's field of view: its stops were framed at the camera's old 66 degrees; the overview
  // widened to 74 so that it holds both dragons at 16:9.
  float tourFovY = glm::radians(60.0f);
  std::vector<std::string> warnings;  // from the loader, one line each

  std::vector<BoundingSphere> shadowCasters() const;
  // The tour's camera at an eye and a target: the overview's, at tourFovY.
  Camera tourCamera(glm::vec3 eye, glm::vec3 look) const;
  // Poses every animated mesh at `seconds` (SSE, or the scalar reference) and uploads it.
  void animate(double seconds, bool sse = true);
  size_t textureBytes() const;       // on the GPU, as the driver reports it
  size_t textureRgba8Bytes() const;  // the same textures as uncompressed RGBA8
};

// The test room's meshes on the CPU, in the order of Scene::meshes: the room (inward box), the unit
// cube and the sphere of diameter 1. makeTestScene uploads these; tests ray-cast them.
std::vector<MeshData> testSceneMeshes();

// A closed 20 x 6 x 14 m room with a gold sphere on a block in the middle, blocks, spheres and a
// pillar around it, and the light 1.5 m under the ceiling above the centre.
Scene makeTestScene();

// Uploads a loaded scene: a mesh per primitive, a texture per image, the materials, an item per
// primitive of every instance. The first light is the scene's (the renderer has one); the
// camera looks at the bounds' centre from outside them.
Scene makeScene(SceneData&& data, std::string name);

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
