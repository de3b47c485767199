#include "scene.hpp"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>

namespace ew {

glm::mat4 Camera::view() const { return glm::lookAt(position, target, glm::vec3(0, 1, 0)); }
float Camera::fovYAt(float aspect) const {
  if (!(aspect > 0.0f) || aspect >= minAspect) return fovY;
  return std::max(fovY, std::min(2.0f * std::atan(std::tan(0.5f * fovY) * minAspect / aspect), glm::radians(170.0f)));
}
glm::mat4 Camera::proj(float aspect) const { return glm::perspective(fovYAt(aspect), aspect, nearZ, farZ); }

BoundingSphere worldBounds(const DrawItem& item) { return placeBounds(item.mesh->bounds(), item.mesh->box(), item.model); }

Camera Scene::tourCamera(glm::vec3 eye, glm::vec3 look) const {
  Camera c = camera;
  c.fovY = tourFovY;
  c.position = eye;
  c.target = look;
  return c;
}

std::vector<BoundingSphere> Scene::shadowCasters() const {
  std::vector<BoundingSphere> out;
  for (const DrawItem& item : items)
    if (item.castsShadow) out.push_back(worldBounds(item));
  return out;
}

void Scene::animate(double seconds, bool sse) {
  for (AnimatedMesh& a : animated) {
    a.pose.resize(a.track.vertexCount());
    sse ? a.track.evaluate(seconds, a.pose) : a.track.evaluateScalar(seconds, a.pose);
    a.mesh->update(a.pose);
  }
}

size_t Scene::textureBytes() const {
  size_t n = 0;
  for (const auto& t : textures) n += t->gpuBytes();
  return n;
}

size_t Scene::textureRgba8Bytes() const {
  size_t n = 0;
  for (const auto& t : textures) n += t->rgba8Bytes();
  return n;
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
  const auto material = [&s](Material m) {
    s.materials.push_back(std::make_unique<Material>(std::move(m)));
    return s.materials.back().get();
  };
  const Material* stone = material({"stone", {0.62f, 0.58f, 0.52f}, 0.15f, 24.0f, 1.0f});
  const Material* plaster = material({"plaster", {0.55f, 0.55f, 0.58f}, 0.1f, 16.0f, 0.0f});
  const Material* gold = material({"gold", {1.0f, 0.71f, 0.29f}, 1.0f, 96.0f, 0.0f});
  const Material* bronze = material({"bronze", {0.55f, 0.33f, 0.18f}, 0.8f, 64.0f, 0.0f});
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

namespace {
Aabb placedBox(const Aabb& b, const glm::mat4& m) {
  Aabb out{glm::vec3(1e30f), glm::vec3(-1e30f)};
  for (int i = 0; i < 8; ++i) {
    const glm::vec3 p(m * glm::vec4(i & 1 ? b.max.x : b.min.x, i & 2 ? b.max.y : b.min.y, i & 4 ? b.max.z : b.min.z, 1.0f));
    out.min = glm::min(out.min, p);
    out.max = glm::max(out.max, p);
  }
  return out;
}
}  // namespace

Scene makeScene(SceneData&& data, std::string name) {
  Scene s;
  s.name = std::move(name);
  s.warnings = std::move(data.warnings);
  for (const ImageData& img : data.images) s.textures.push_back(std::make_unique<GpuTexture>(img, "Texture." + img.name));
  const auto texture = [&s](int i) { return i < 0 ? nullptr : s.textures[static_cast<size_t>(i)].get(); };
  for (const MaterialData& m : data.materials) {
    auto mat = std::make_unique<Material>();
    mat->name = m.name;
    mat->albedo = glm::vec3(m.baseColor);
    mat->specular = m.specular;
    mat->shininess = m.shininess;
    mat->albedoMap = texture(m.albedoImage);
    mat->normalMap = texture(m.normalImage);
    mat->specularMap = texture(m.specularImage);
    mat->heightMap = texture(m.heightImage);
    mat->normalIsDxt5nm = m.normalIsDxt5nm;
    mat->normalScale = m.normalScale;
    mat->parallaxDepth = m.parallaxDepth;
    s.materials.push_back(std::move(mat));
  }
  std::vector<std::vector<const GpuMesh*>> meshes(data.meshes.size());
  for (size_t g = 0; g < data.meshes.size(); ++g)
    for (size_t p = 0; p < data.meshes[g].primitives.size(); ++p) {
      PrimitiveData& prim = data.meshes[g].primitives[p];
      const bool animated = prim.animated();
      const std::string label = "Mesh." + data.meshes[g].name + (data.meshes[g].primitives.size() > 1 ? "." + std::to_string(p) : "");
      s.meshes.push_back(std::make_unique<GpuMesh>(prim.view(), label, animated, prim.bounds, prim.box));
      meshes[g].push_back(s.meshes.back().get());
      if (animated) s.animated.push_back({s.meshes.back().get(), KeyframeTrack(prim.ewmesh), {}});
    }
  bool shell = false;
  Aabb room{glm::vec3(1e30f), glm::vec3(-1e30f)};
  for (const InstanceData& inst : data.instances) {
    const MeshGroupData& group = data.meshes[static_cast<size_t>(inst.mesh)];
    for (size_t p = 0; p < group.primitives.size(); ++p) {
      const PrimitiveData& prim = group.primitives[p];
      s.items.push_back({meshes[static_cast<size_t>(inst.mesh)][p], inst.world,
                         s.materials[static_cast<size_t>(prim.material)].get(), !group.roomShell});
      if (group.roomShell) {
        shell = true;
        const Aabb b = placedBox(prim.box, inst.world);
        room = {glm::min(room.min, b.min), glm::max(room.max, b.max)};
      }
    }
  }
  s.room = shell ? room : data.bounds;
  s.light = data.lights.front();
  s.ambient = data.ambient;
  if (data.lights.size() > 1)
    s.warnings.push_back(std::to_string(data.lights.size()) + " point lights: the renderer lights with the first only");
  // Framing: inside a room, from high up at the middle of a long wall, down across the hall (the
  // museum: all four statues, the raptor and both dragons); else from outside the bounds.
  const glm::vec3 centre = (s.room.min + s.room.max) * 0.5f, extent = s.room.max - s.room.min;
  if (shell) {
    s.camera.position = {centre.x, s.room.min.y + 0.87f * extent.y, s.room.max.z - 0.01f * extent.z};
    s.camera.target = {centre.x, s.room.min.y + 0.07f * extent.y, centre.z - 0.07f * extent.z};
    s.camera.fovY = glm::radians(74.0f);  // at 16:9, 66 cut the dragons' head and tail
    s.camera.minAspect = 16.0f / 9.0f;      // and narrower frames keep 16:9's sides
    s.tourFovY = glm::radians(66.0f);
    s.camera.farZ = 2.0f * glm::length(extent);
  } else {
    const float radius = std::max(0.5f * glm::length(extent), 1e-3f);
    s.camera.target = centre;
    s.camera.position = centre + glm::normalize(glm::vec3(0.8f, 0.5f, 1.0f)) * (radius / std::sin(0.5f * s.camera.fovY) * 1.05f);
    s.camera.nearZ = std::max(radius * 0.01f, 1e-4f);
    s.camera.farZ = radius * 6.0f;
  }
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
