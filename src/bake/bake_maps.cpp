#include "bake_maps.hpp"

#include <atomic>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <thread>

#include "atlas.hpp"
#include "gltf_scene.hpp"
#include "raycast.hpp"

namespace ew::bake {

glm::vec3 toTangentSpace(glm::vec3 n, glm::vec3 normal, glm::vec4 tangent) {
  const TangentFrame f = tangentFrame(glm::normalize(normal), tangent);
  return glm::normalize(glm::vec3(glm::dot(n, f.t), glm::dot(n, f.b), glm::dot(n, f.n)));
}

namespace {
struct Texel {
  uint32_t index;     // y * size + x
  uint32_t triangle;  // of the reduced mesh
  glm::vec3 bary;
};

// The detailed surface nearest to P along P + sN, |s| <= r, among the triangles facing along N.
// The ray starts at the cage, not at P: a ray starting on a surface (the reduced mesh keeps
// some of the detailed vertices) may miss it. Every hit within the best distance so far is
// visited, nearest-first from the cage; those facing away are passed over.
bool nearestFacing(const RayScene& rays, const MeshData& hi, glm::vec3 P, glm::vec3 N, float r, RayHit& best) {
  const glm::vec3 cage = P + N * r;
  float nearest = std::numeric_limits<float>::infinity(), tmin = 0.0f, tmax = 2.0f * r;
  RayHit h;
  for (int step = 0; step < 64 && tmin <= tmax && rays.cast(cage, -N, tmax, h, tmin); ++step) {
    const glm::vec3 a = hi.vertices[hi.indices[h.triangle * 3]].position, b = hi.vertices[hi.indices[h.triangle * 3 + 1]].position,
                    c = hi.vertices[hi.indices[h.triangle * 3 + 2]].position;
    const float d = std::abs(r - h.t);
    if (glm::dot(glm::cross(b - a, c - a), N) > 0.0f && d < nearest) {
      best = h;
      nearest = d;
      tmax = r + d;  // a later hit beyond this lies farther from P
    }
    tmin = std::nextafter(h.t, std::numeric_limits<float>::infinity());
  }
  return nearest <= r;
}
}  // namespace

float specularScale(const std::vector<Material>& table, const std::string& where) {
  float scale = 1.0f;
  for (const Material& m : table) {
    if (!(m.specular >= 0.0f && m.specular <= kMaxSpecular))
      throw std::runtime_error(where + ": material '" + m.name + "' has specular " + std::to_string(m.specular) +
                               ", outside 0 to " + std::to_string(kMaxSpecular));
    scale = std::max(scale, m.specular);
  }
  return scale;
}

BakedMaps bakeMaps(const MeshData& low, const DetailSource& detail, int size, float reach, int threads) {
  BakedMaps out;
  out.size = size;
  const size_t n = static_cast<size_t>(size) * static_cast<size_t>(size);
  out.normal.assign(n, glm::vec3(0, 0, 1));
  out.albedo.assign(n, glm::vec3(0));
  out.specular.assign(n, 0.0f);
  out.covered.assign(n, 0);

  // Which triangle covers each texel centre (edges inclusive, so seams have no holes).
  std::vector<int64_t> owner(n, -1);
  std::vector<glm::vec3> bary(n);
  const float s = static_cast<float>(size);
  for (uint32_t t = 0; t < low.indices.size() / 3; ++t) {
    const glm::vec2 a = low.vertices[low.indices[t * 3]].uv * s, b = low.vertices[low.indices[t * 3 + 1]].uv * s,
                    c = low.vertices[low.indices[t * 3 + 2]].uv * s;
    rasterise(a, b, c, size, -1e-3f, [&](int x, int y, glm::vec3 w) {
      const size_t i = static_cast<size_t>(y) * static_cast<size_t>(size) + static_cast<size_t>(x);
      owner[i] = t;
      bary[i] = w;
    });
  }
  std::vector<Texel> texels;
  for (size_t i = 0; i < n; ++i)
    if (owner[i] >= 0) texels.push_back({static_cast<uint32_t>(i), static_cast<uint32_t>(owner[i]), bary[i]});

  const RayScene rays(*detail.mesh);
  const MeshData& hi = *detail.mesh;
  out.offset.assign(n, std::numeric_limits<float>::quiet_NaN());
  std::atomic<size_t> next{0};
  const auto work = [&] {
    constexpr size_t kChunk = 4096;
    for (size_t begin; (begin = next.fetch_add(kChunk)) < texels.size();)
      for (size_t k = begin; k < std::min(begin + kChunk, texels.size()); ++k) {
        const Texel& tx = texels[k];
        const Vertex &a = low.vertices[low.indices[tx.triangle * 3]], &b = low.vertices[low.indices[tx.triangle * 3 + 1]],
                     &c = low.vertices[low.indices[tx.triangle * 3 + 2]];
        const glm::vec3 w = tx.bary;
        const glm::vec3 P = a.position * w.x + b.position * w.y + c.position * w.z;
        const glm::vec3 N = glm::normalize(a.normal * w.x + b.normal * w.y + c.normal * w.z);
        const glm::vec4 T = a.tangent * w.x + b.tangent * w.y + c.tangent * w.z;
        int material = 0;
        glm::vec3 detailNormal = N;
        float offset = 0.0f;  // hit height above the reduced surface
        RayHit hit;
        if (nearestFacing(rays, hi, P, N, reach, hit)) {
          const Vertex &h0 = hi.vertices[hi.indices[hit.triangle * 3]], &h1 = hi.vertices[hi.indices[hit.triangle * 3 + 1]],
                       &h2 = hi.vertices[hi.indices[hit.triangle * 3 + 2]];
          detailNormal = glm::normalize(h0.normal * (1 - hit.u - hit.v) + h1.normal * hit.u + h2.normal * hit.v);
          if (detail.materials) {  // the material of the hit's nearest corner
            const float w0 = 1 - hit.u - hit.v;
            const uint32_t corner = w0 >= hit.u && w0 >= hit.v ? 0 : (hit.u >= hit.v ? 1 : 2);
            material = (*detail.materials)[hi.indices[hit.triangle * 3 + corner]];
          }
          offset = reach - hit.t;
          out.offset[tx.index] = offset;
        }
        const Material& mat = (*detail.table)[static_cast<size_t>(material)];
        // Crevices (hits below the reduced surface) are darker and duller.
        const float cavity = glm::smoothstep(-0.25f * reach, 0.25f * reach, offset);
        out.normal[tx.index] = toTangentSpace(detailNormal, N, T);
        out.albedo[tx.index] = mat.albedo * (0.7f + 0.3f * cavity);
        out.specular[tx.index] = mat.specular * (0.3f + 0.7f * cavity);
        out.covered[tx.index] = 1;
      }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < std::max(threads, 1); ++t) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();

  out.rays = texels.size();
  std::vector<float> distances;
  distances.reserve(texels.size());
  for (size_t k = 0; k < texels.size(); ++k) {
    const float d = out.offset[texels[k].index];
    if (std::isnan(d)) {
      ++out.missed;
      continue;
    }
    distances.push_back(std::abs(d));
    out.atLimit += std::abs(d) >= kAtLimit * reach;
    out.beyondHalfReach += std::abs(d) > 0.5f * reach;
    out.below += d < 0.0f;
  }
  out.distance = spreadOf(std::move(distances));

  // Fill the gutters outwards from the charts, a ring a pass, and the texels that found no
  // detailed surface from their neighbours the same way.
  std::vector<uint8_t> filled(n, 0);
  for (const Texel& tx : texels) filled[tx.index] = !std::isnan(out.offset[tx.index]);
  for (int pass = 0; pass < 16; ++pass) {
    std::vector<uint8_t> now = filled;
    for (int y = 0; y < size; ++y)
      for (int x = 0; x < size; ++x) {
        const size_t i = static_cast<size_t>(y) * static_cast<size_t>(size) + static_cast<size_t>(x);
        if (filled[i]) continue;
        glm::vec3 nrm(0), alb(0);
        float spec = 0;
        int count = 0;
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const int xx = x + dx, yy = y + dy;
            if (xx < 0 || yy < 0 || xx >= size || yy >= size) continue;
            const size_t j = static_cast<size_t>(yy) * static_cast<size_t>(size) + static_cast<size_t>(xx);
            if (!filled[j]) continue;
            nrm += out.normal[j], alb += out.albedo[j], spec += out.specular[j], ++count;
          }
        if (!count) continue;
        out.normal[i] = glm::normalize(nrm);
        out.albedo[i] = alb / static_cast<float>(count);
        out.specular[i] = spec / static_cast<float>(count);
        now[i] = 1;
      }
    filled = std::move(now);
  }
  for (const Texel& tx : texels) out.missedUnfilled += !filled[tx.index], out.mirrored += out.normal[tx.index].z < 0.0f;
  return out;
}

}  // namespace ew::bake
