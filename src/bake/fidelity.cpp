#include "fidelity.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "raycast.hpp"
#include "textures.hpp"

namespace ew::bake {

namespace {
double angleDegrees(glm::vec3 a, glm::vec3 b) { return glm::degrees(std::acos(std::clamp(glm::dot(a, b), -1.0f, 1.0f))); }
}  // namespace

Fidelity measureFidelity(const MeshData& detailed, const MeshData& reduced, const DdsImage& normalMap, int size) {
  const RayScene hi(detailed), lo(reduced);
  const std::vector<uint8_t> map = decompressLevel(normalMap, 0);
  const int mw = normalMap.width, mh = normalMap.height;
  const auto sample = [&](glm::vec2 uv) {  // bilinear, clamped, of the decoded normals
    const glm::vec2 p = uv * glm::vec2(mw, mh) - 0.5f;
    const glm::ivec2 i(glm::floor(p));
    const glm::vec2 f = p - glm::floor(p);
    glm::vec3 n(0.0f);
    for (int dy = 0; dy < 2; ++dy)
      for (int dx = 0; dx < 2; ++dx) {
        const int x = std::clamp(i.x + dx, 0, mw - 1), y = std::clamp(i.y + dy, 0, mh - 1);
        const float w = (dx ? f.x : 1 - f.x) * (dy ? f.y : 1 - f.y);
        n += w * decodeNormal(&map[(static_cast<size_t>(y) * static_cast<size_t>(mw) + static_cast<size_t>(x)) * 4]);
      }
    return glm::normalize(n);
  };
  const BoundingSphere b = computeBoundingSphere(reduced.vertices);
  const glm::vec3 eye = b.center + glm::normalize(glm::vec3(0.9f, 0.35f, 1.0f)) * (b.radius * 2.2f);
  const glm::vec3 fwd = glm::normalize(b.center - eye), right = glm::normalize(glm::cross(fwd, glm::vec3(0, 1, 0))),
                  up = glm::cross(right, fwd);
  const float tanHalf = std::tan(glm::radians(30.0f));
  Fidelity f;
  f.width = size * 3;
  f.height = size;
  f.rgba.assign(static_cast<size_t>(f.width) * static_cast<size_t>(f.height) * 4, 0);
  double sumWith = 0, sumWithout = 0;
  const auto put = [&](int panel, int x, int y, glm::vec3 n) {
    uint8_t* p = &f.rgba[(static_cast<size_t>(y) * static_cast<size_t>(f.width) + static_cast<size_t>(panel * size + x)) * 4];
    for (int c = 0; c < 3; ++c) p[c] = static_cast<uint8_t>(std::lround((n[c] * 0.5f + 0.5f) * 255.0f));
    p[3] = 255;
  };
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      const glm::vec2 ndc((x + 0.5f) / size * 2 - 1, 1 - (y + 0.5f) / size * 2);
      const glm::vec3 dir = glm::normalize(fwd + right * (ndc.x * tanHalf) + up * (ndc.y * tanHalf));
      RayHit h, l;
      const bool hitHi = hi.cast(eye, dir, 1e30f, h), hitLo = lo.cast(eye, dir, 1e30f, l);
      const uint32_t th = h.triangle, tl = l.triangle;
      const float uh = h.u, vh = h.v, ul = l.u, vl = l.v;
      glm::vec3 nHi(0), nMap(0), nLow(0);
      if (hitHi) {
        const Vertex *v = &detailed.vertices[0];
        const uint32_t* i = &detailed.indices[th * 3];
        nHi = glm::normalize(v[i[0]].normal * (1 - uh - vh) + v[i[1]].normal * uh + v[i[2]].normal * vh);
        put(0, x, y, nHi);
      }
      if (hitLo) {
        const Vertex *v = &reduced.vertices[0];
        const uint32_t* i = &reduced.indices[tl * 3];
        const glm::vec3 w(1 - ul - vl, ul, vl);
        nLow = glm::normalize(v[i[0]].normal * w.x + v[i[1]].normal * w.y + v[i[2]].normal * w.z);
        const glm::vec4 t4 = v[i[0]].tangent * w.x + v[i[1]].tangent * w.y + v[i[2]].tangent * w.z;
        const glm::vec2 uv = v[i[0]].uv * w.x + v[i[1]].uv * w.y + v[i[2]].uv * w.z;
        const glm::vec3 T = glm::normalize(glm::vec3(t4) - nLow * glm::dot(nLow, glm::vec3(t4)));
        const glm::vec3 B = (t4.w < 0 ? -1.0f : 1.0f) * glm::cross(nLow, T);
        const glm::vec3 ts = sample(uv);
        nMap = glm::normalize(T * ts.x + B * ts.y + nLow * ts.z);
        put(1, x, y, nMap);
        put(2, x, y, nLow);
      }
      if (hitHi && hitLo) {
        sumWith += angleDegrees(nMap, nHi);
        sumWithout += angleDegrees(nLow, nHi);
        ++f.pixels;
      }
    }
  if (f.pixels) {
    f.meanAngleWithMap = sumWith / static_cast<double>(f.pixels);
    f.meanAngleWithoutMap = sumWithout / static_cast<double>(f.pixels);
  }
  return f;
}

}  // namespace ew::bake
