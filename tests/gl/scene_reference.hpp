// A CPU ray caster over a scene's own triangles: what the geometry and shadow passes must produce,
// computed without GL. The test scene's boxes are its analytic shapes exactly; its spheres are the
// same tessellation the GPU draws, so normals and uvs interpolate the same way.
#pragma once
#include <glm/glm.hpp>

#include <array>
#include <cmath>
#include <optional>
#include <vector>

#include "scene.hpp"

namespace ew::test {

struct SurfaceHit {
  float t = 0.0f;
  size_t item = 0;
  size_t triangle = 0;
  glm::vec3 position{0.0f};
  glm::vec3 normal{0.0f};      // interpolated from the vertices, through the normal matrix, unit
  glm::vec3 faceNormal{0.0f};  // the triangle's own, unit
  glm::vec2 uv{0.0f};
};

class SceneReference {
public:
  // `meshes` holds the CPU copy of each of scene.meshes, in the same order.
  SceneReference(const Scene& scene, const std::vector<MeshData>& meshes) {
    for (const DrawItem& it : scene.items) {
      size_t m = 0;
      while (scene.meshes[m].get() != it.mesh) ++m;
      Item item;
      item.material = *it.material;
      item.castsShadow = it.castsShadow;
      item.bounds = worldBounds(it);
      const glm::mat3 normalMatrix = glm::transpose(glm::inverse(glm::mat3(it.model)));
      for (const Vertex& v : meshes[m].vertices) {
        item.positions.push_back(glm::vec3(it.model * glm::vec4(v.position, 1.0f)));
        item.normals.push_back(normalMatrix * v.normal);
        item.uvs.push_back(v.uv);
      }
      item.indices = meshes[m].indices;
      items_.push_back(std::move(item));
    }
  }

  // The nearest triangle along the ray: front faces only (as the geometry pass culls back faces),
  // or both sides and casters only (as the shadow pass draws).
  std::optional<SurfaceHit> cast(glm::vec3 origin, glm::vec3 dir, float tMax, bool shadowPass) const {
    std::optional<SurfaceHit> best;
    for (size_t i = 0; i < items_.size(); ++i) {
      const Item& it = items_[i];
      if (shadowPass && !it.castsShadow) continue;
      if (!raySphere(origin, dir, it.bounds, tMax)) continue;
      for (size_t k = 0; k + 2 < it.indices.size(); k += 3) {
        const uint32_t a = it.indices[k], b = it.indices[k + 1], c = it.indices[k + 2];
        float t, u, v;
        if (!rayTriangle(origin, dir, it.positions[a], it.positions[b], it.positions[c], t, u, v)) continue;
        if (t <= 1e-5f || t >= tMax || (best && t >= best->t)) continue;
        const glm::vec3 face = glm::normalize(glm::cross(it.positions[b] - it.positions[a], it.positions[c] - it.positions[a]));
        if (!shadowPass && glm::dot(face, dir) >= 0.0f) continue;  // a back face: culled
        SurfaceHit h;
        h.t = t;
        h.item = i;
        h.triangle = k / 3;
        h.position = origin + dir * t;
        const float w = 1.0f - u - v;
        h.normal = glm::normalize(it.normals[a] * w + it.normals[b] * u + it.normals[c] * v);
        h.faceNormal = face;
        h.uv = it.uvs[a] * w + it.uvs[b] * u + it.uvs[c] * v;
        best = h;
      }
    }
    return best;
  }

  // Whether a caster lies between p and the light (the segment, both sides of every triangle).
  bool occluded(glm::vec3 p, glm::vec3 light) const {
    const glm::vec3 d = light - p;
    const float len = glm::length(d);
    return cast(p, d / len, len, true).has_value();
  }

  // The geometry pass's colour rule: the material's albedo, darkened on odd checker cells.
  glm::vec3 albedo(const SurfaceHit& h) const {
    const Material& m = items_[h.item].material;
    if (m.checker <= 0.0f) return m.albedo;
    const glm::ivec2 cell(glm::floor(h.uv * m.checker));
    return ((cell.x + cell.y) & 1) == 0 ? m.albedo : m.albedo * 0.55f;
  }
  glm::ivec2 checkerCell(const SurfaceHit& h) const {
    const Material& m = items_[h.item].material;
    return m.checker > 0.0f ? glm::ivec2(glm::floor(h.uv * m.checker)) : glm::ivec2(0);
  }
  const Material& material(const SurfaceHit& h) const { return items_[h.item].material; }
  // The hit triangle's corners in world space.
  std::array<glm::vec3, 3> triangle(const SurfaceHit& h) const {
    const Item& it = items_[h.item];
    return {it.positions[it.indices[h.triangle * 3]], it.positions[it.indices[h.triangle * 3 + 1]],
            it.positions[it.indices[h.triangle * 3 + 2]]};
  }

private:
  struct Item {
    Material material;
    bool castsShadow = true;
    BoundingSphere bounds;
    std::vector<glm::vec3> positions, normals;
    std::vector<glm::vec2> uvs;
    std::vector<uint32_t> indices;
  };

  static bool raySphere(glm::vec3 o, glm::vec3 d, const BoundingSphere& s, float tMax) {
    const glm::vec3 oc = o - s.center;
    const float b = glm::dot(oc, d), c = glm::dot(oc, oc) - s.radius * s.radius * 1.0001f - 1e-6f;
    const float disc = b * b - c;
    if (disc < 0.0f) return false;
    const float root = std::sqrt(disc);
    return -b + root >= 0.0f && -b - root <= tMax;
  }

  // Moeller-Trumbore in double precision: the reference should not be the noisier side.
  static bool rayTriangle(glm::vec3 o, glm::vec3 d, glm::vec3 a, glm::vec3 b, glm::vec3 c, float& t, float& u, float& v) {
    const glm::dvec3 e1 = glm::dvec3(b) - glm::dvec3(a), e2 = glm::dvec3(c) - glm::dvec3(a), dd(d);
    const glm::dvec3 p = glm::cross(dd, e2);
    const double det = glm::dot(e1, p);
    if (std::abs(det) < 1e-14) return false;
    const double inv = 1.0 / det;
    const glm::dvec3 s = glm::dvec3(o) - glm::dvec3(a);
    const double uu = glm::dot(s, p) * inv;
    if (uu < 0.0 || uu > 1.0) return false;
    const glm::dvec3 q = glm::cross(s, e1);
    const double vv = glm::dot(dd, q) * inv;
    if (vv < 0.0 || uu + vv > 1.0) return false;
    t = static_cast<float>(glm::dot(e2, q) * inv);
    u = static_cast<float>(uu);
    v = static_cast<float>(vv);
    return true;
  }

  std::vector<Item> items_;
};

}  // namespace ew::test
