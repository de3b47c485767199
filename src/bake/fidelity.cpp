#include "fidelity.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <thread>

#include "raycast.hpp"
#include "textures.hpp"

namespace ew::bake {

namespace {
// atan2 rather than acos of the dot: exact near 0 degrees, where most pixels are.
float angleDegrees(glm::vec3 a, glm::vec3 b) { return glm::degrees(std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b))); }

glm::vec3 interpolated(const MeshData& m, const RayHit& h) {
  const uint32_t* i = &m.indices[static_cast<size_t>(h.triangle) * 3];
  return glm::normalize(m.vertices[i[0]].normal * (1 - h.u - h.v) + m.vertices[i[1]].normal * h.u + m.vertices[i[2]].normal * h.v);
}
}  // namespace

std::vector<glm::vec3> fidelityViews() {
  std::vector<glm::vec3> views;
  const float up = glm::radians(20.0f);
  for (int k = 0; k < 6; ++k) {
    const float around = glm::radians(60.0f * static_cast<float>(k));
    views.emplace_back(std::cos(up) * std::sin(around), std::sin(up), std::cos(up) * std::cos(around));
  }
  views.emplace_back(0.0f, 1.0f, 0.0f);
  return views;
}

Fidelity measureFidelity(const MeshData& detailed, const MeshData& reduced, const DdsImage& normalMap, int size, int threads) {
  const RayScene hiScene(detailed), loScene(reduced);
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
  const std::vector<glm::vec3> directions = fidelityViews();
  Fidelity f;
  f.width = size * 3;
  f.height = size * static_cast<int>(directions.size());
  f.rgba.assign(static_cast<size_t>(f.width) * static_cast<size_t>(f.height) * 4, 0);
  const size_t pixels = static_cast<size_t>(size) * static_cast<size_t>(size);
  std::vector<float> allWith, allWithout;
  for (size_t view = 0; view < directions.size(); ++view) {
    // Parallel rays from outside the bounding sphere, the square of pixels fitted round the
    // reduced mesh's outline in this view, so the model fills the panel whatever its shape.
    const glm::vec3 dir = directions[view], fwd = -dir;
    const glm::vec3 right = glm::normalize(glm::cross(fwd, std::abs(dir.y) > 0.99f ? glm::vec3(0, 0, -1) : glm::vec3(0, 1, 0))),
                    up = glm::cross(right, fwd);
    glm::vec2 outlineMin(1e30f), outlineMax(-1e30f);
    for (const Vertex& v : reduced.vertices) {
      const glm::vec2 p(glm::dot(v.position - b.center, right), glm::dot(v.position - b.center, up));
      outlineMin = glm::min(outlineMin, p), outlineMax = glm::max(outlineMax, p);
    }
    const glm::vec2 mid = (outlineMin + outlineMax) * 0.5f, extent = outlineMax - outlineMin;
    const float half = std::max(extent.x, extent.y) * 0.5f * 1.05f, pitch = 2.0f * half / static_cast<float>(size);
    const glm::vec3 corner = b.center + dir * (b.radius * 2.0f) + right * (mid.x - half) + up * (mid.y + half);
    // Per pixel, so the figures do not depend on which thread took which row: NaN where the
    // pixel has no angle; 1 and 2 in `only` for detailed-only and reduced-only.
    const float none = std::numeric_limits<float>::quiet_NaN();
    std::vector<float> with(pixels, none), without(pixels, none);
    std::vector<uint8_t> only(pixels, 0);
    const auto put = [&](int panel, int x, int y, glm::vec3 n) {
      const size_t row = view * static_cast<size_t>(size) + static_cast<size_t>(y);
      uint8_t* p = &f.rgba[(row * static_cast<size_t>(f.width) + static_cast<size_t>(panel * size + x)) * 4];
      for (int c = 0; c < 3; ++c) p[c] = static_cast<uint8_t>(std::lround((n[c] * 0.5f + 0.5f) * 255.0f));
      p[3] = 255;
    };
    std::atomic<int> nextRow{0};
    const auto work = [&] {
      for (int y; (y = nextRow.fetch_add(1)) < size;)
        for (int x = 0; x < size; ++x) {
          const glm::vec3 origin = corner + right * ((static_cast<float>(x) + 0.5f) * pitch) - up * ((static_cast<float>(y) + 0.5f) * pitch);
          RayHit h, l;
          const bool hitHi = hiScene.cast(origin, fwd, 1e30f, h), hitLo = loScene.cast(origin, fwd, 1e30f, l);
          const size_t i = static_cast<size_t>(y) * static_cast<size_t>(size) + static_cast<size_t>(x);
          glm::vec3 nHi(0), nMap(0), nLow(0);
          if (hitHi) {
            nHi = interpolated(detailed, h);
            put(0, x, y, nHi);
          }
          if (hitLo) {
            const Vertex* v = &reduced.vertices[0];
            const uint32_t* t = &reduced.indices[static_cast<size_t>(l.triangle) * 3];
            const glm::vec3 w(1 - l.u - l.v, l.u, l.v);
            nLow = interpolated(reduced, l);
            const glm::vec4 t4 = v[t[0]].tangent * w.x + v[t[1]].tangent * w.y + v[t[2]].tangent * w.z;
            const glm::vec2 uv = v[t[0]].uv * w.x + v[t[1]].uv * w.y + v[t[2]].uv * w.z;
            const TangentFrame frame = tangentFrame(nLow, t4);
            const glm::vec3 ts = sample(uv);
            nMap = glm::normalize(frame.t * ts.x + frame.b * ts.y + frame.n * ts.z);
            put(1, x, y, nMap);
            put(2, x, y, nLow);
          }
          if (hitHi && hitLo) {
            with[i] = angleDegrees(nMap, nHi);
            without[i] = angleDegrees(nLow, nHi);
          } else if (hitHi != hitLo) {
            only[i] = hitHi ? 1 : 2;
          }
        }
    };
    std::vector<std::thread> pool;
    for (int t = 1; t < std::max(threads, 1); ++t) pool.emplace_back(work);
    work();
    for (auto& t : pool) t.join();

    ViewFidelity v;
    v.direction = dir;
    std::vector<float> w, wo;
    for (size_t i = 0; i < pixels; ++i) {
      if (!std::isnan(with[i])) w.push_back(with[i]), wo.push_back(without[i]);
      v.onlyDetailed += only[i] == 1;
      v.onlyReduced += only[i] == 2;
    }
    allWith.insert(allWith.end(), w.begin(), w.end());
    allWithout.insert(allWithout.end(), wo.begin(), wo.end());
    v.withMap = spreadOf(std::move(w));
    v.withoutMap = spreadOf(std::move(wo));
    f.overall.onlyDetailed += v.onlyDetailed;
    f.overall.onlyReduced += v.onlyReduced;
    f.views.push_back(v);
  }
  f.overall.withMap = spreadOf(std::move(allWith));
  f.overall.withoutMap = spreadOf(std::move(allWithout));
  return f;
}

}  // namespace ew::bake
