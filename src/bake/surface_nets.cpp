#include "surface_nets.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <thread>
#include <unordered_map>

namespace ew::bake {

namespace {
constexpr int B = 8;  // cells per block edge

struct CellVertex {
  uint64_t cell;
  glm::vec3 position, normal;
  int material;
};

struct EdgeCrossing {
  uint64_t corner;  // the edge's lower corner
  uint8_t axis;
  bool insideFirst;  // the lower corner is inside
};

struct BlockOut {
  std::vector<CellVertex> vertices;
  std::vector<EdgeCrossing> edges;
  bool meshed = false;
};
}  // namespace

DetailedMesh meshSculpt(const Sculpt& s, int threads) {
  const float h = s.cell;
  const float pad = 2.0f * h + s.maxDisplacement;
  const glm::vec3 origin = s.boundsMin - glm::vec3(pad);
  const glm::ivec3 cells = glm::ivec3(glm::ceil((s.boundsMax + glm::vec3(pad) - origin) / h));
  const glm::ivec3 blocks = (cells + B - 1) / B;
  const auto cellKey = [&](int x, int y, int z) {
    return static_cast<uint64_t>(x) + static_cast<uint64_t>(cells.x) * (static_cast<uint64_t>(y) + static_cast<uint64_t>(cells.y) * static_cast<uint64_t>(z));
  };
  const size_t blockCount = static_cast<size_t>(blocks.x) * blocks.y * blocks.z;
  std::vector<BlockOut> out(blockCount);
  std::atomic<size_t> next{0};

  const auto work = [&] {
    std::vector<int> parts;
    std::vector<float> d(static_cast<size_t>((B + 1) * (B + 1) * (B + 1)));
    for (size_t bi; (bi = next.fetch_add(1)) < blockCount;) {
      const glm::ivec3 b(static_cast<int>(bi % blocks.x), static_cast<int>((bi / blocks.x) % blocks.y),
                         static_cast<int>(bi / (static_cast<size_t>(blocks.x) * blocks.y)));
      const glm::ivec3 c0 = b * B;
      const glm::vec3 centre = origin + (glm::vec3(c0) + B * 0.5f) * h;
      const float radius = B * h * 0.8660254f;
      partsNear(s, centre, radius + s.maxDisplacement + h, parts);
      if (parts.empty()) continue;
      // Conservative: the SDF changes at most ~1 per metre, so a block whose centre is further
      // than its half-diagonal (with a margin for the approximate primitives) holds no surface.
      if (std::abs(evaluate(s, centre, &parts).distance) > 1.5f * radius + s.maxDisplacement) continue;
      BlockOut& o = out[bi];
      o.meshed = true;
      const auto at = [](int x, int y, int z) { return static_cast<size_t>(x + (B + 1) * (y + (B + 1) * z)); };
      for (int z = 0; z <= B; ++z)
        for (int y = 0; y <= B; ++y)
          for (int x = 0; x <= B; ++x)
            d[at(x, y, z)] = evaluate(s, origin + glm::vec3(c0 + glm::ivec3(x, y, z)) * h, &parts).distance;
      for (int z = 0; z < B; ++z)
        for (int y = 0; y < B; ++y)
          for (int x = 0; x < B; ++x) {
            const glm::ivec3 g = c0 + glm::ivec3(x, y, z);
            if (g.x >= cells.x || g.y >= cells.y || g.z >= cells.z) continue;
            // Edges owned by this cell: from its lower corner along +x, +y, +z.
            const float d0 = d[at(x, y, z)];
            const float ends[3] = {d[at(x + 1, y, z)], d[at(x, y + 1, z)], d[at(x, y, z + 1)]};
            for (uint8_t axis = 0; axis < 3; ++axis)
              if ((d0 < 0.0f) != (ends[axis] < 0.0f)) o.edges.push_back({cellKey(g.x, g.y, g.z), axis, d0 < 0.0f});
            // The cell's vertex: mean of the crossings on its 12 edges.
            std::array<float, 8> corner;
            for (int i = 0; i < 8; ++i) corner[static_cast<size_t>(i)] = d[at(x + (i & 1), y + ((i >> 1) & 1), z + ((i >> 2) & 1))];
            glm::vec3 sum(0.0f);
            int n = 0;
            for (int i = 0; i < 8; ++i)
              for (int bit = 1; bit < 8; bit <<= 1) {
                const int jdx = i | bit;
                if (jdx == i) continue;
                const float a = corner[static_cast<size_t>(i)], e = corner[static_cast<size_t>(jdx)];
                if ((a < 0.0f) == (e < 0.0f)) continue;
                const float t = a / (a - e);
                const glm::vec3 pa(i & 1, (i >> 1) & 1, (i >> 2) & 1), pb(jdx & 1, (jdx >> 1) & 1, (jdx >> 2) & 1);
                sum += pa + (pb - pa) * t;
                ++n;
              }
            if (n == 0) continue;
            glm::vec3 p = origin + (glm::vec3(g) + sum / static_cast<float>(n)) * h;
            const glm::vec3 cellMin = origin + glm::vec3(g) * h;
            // Two Newton steps onto the surface, kept inside the cell so quads cannot fold.
            glm::vec3 grad(0.0f);
            for (int it = 0; it < 2; ++it) {
              grad = gradient(s, p, &parts, h * 0.25f);
              const float g2 = glm::dot(grad, grad);
              if (g2 < 1e-20f) break;
              // gradient() returns 4 h' times the true gradient; undo the scale.
              const glm::vec3 trueGrad = grad / (4.0f * h * 0.25f);
              p -= evaluate(s, p, &parts).distance * trueGrad / glm::dot(trueGrad, trueGrad);
              p = glm::clamp(p, cellMin, cellMin + glm::vec3(h));
            }
            grad = gradient(s, p, &parts, h * 0.25f);
            const float len = glm::length(grad);
            o.vertices.push_back({cellKey(g.x, g.y, g.z), p, len > 0.0f ? grad / len : glm::vec3(0, 1, 0),
                                  evaluate(s, p, &parts).material});
          }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < std::max(threads, 1); ++t) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();

  DetailedMesh result;
  std::unordered_map<uint64_t, uint32_t> vertexOf;
  for (const BlockOut& o : out) {
    if (!o.meshed) continue;
    for (const CellVertex& v : o.vertices) {
      vertexOf.emplace(v.cell, static_cast<uint32_t>(result.mesh.vertices.size()));
      result.mesh.vertices.push_back({v.position, v.normal, glm::vec4(0), glm::vec2(0)});
      result.materials.push_back(v.material);
    }
  }
  const auto decode = [&](uint64_t key) {
    return glm::ivec3(static_cast<int>(key % static_cast<uint64_t>(cells.x)),
                      static_cast<int>((key / static_cast<uint64_t>(cells.x)) % static_cast<uint64_t>(cells.y)),
                      static_cast<int>(key / (static_cast<uint64_t>(cells.x) * static_cast<uint64_t>(cells.y))));
  };
  for (const BlockOut& o : out)
    for (const EdgeCrossing& e : o.edges) {
      // The four cells around the edge, in counter-clockwise order seen along +axis.
      const glm::ivec3 c = decode(e.corner);
      const int u = (e.axis + 1) % 3, v = (e.axis + 2) % 3;
      glm::ivec3 q[4] = {c, c, c, c};
      q[1][u] -= 1;
      q[2][u] -= 1;
      q[2][v] -= 1;
      q[3][v] -= 1;
      uint32_t idx[4];
      bool ok = true;
      for (int i = 0; i < 4 && ok; ++i) {
        if (glm::any(glm::lessThan(q[i], glm::ivec3(0)))) {
          ok = false;
          break;
        }
        const auto it = vertexOf.find(cellKey(q[i].x, q[i].y, q[i].z));
        ok = it != vertexOf.end();
        if (ok) idx[i] = it->second;
      }
      if (!ok) continue;
      // Inside to outside along +axis: the surface faces +axis, so wind the quad around +axis.
      if (!e.insideFirst) std::swap(idx[1], idx[3]);
      const auto& P = result.mesh.vertices;
      // Split along the shorter diagonal.
      const bool diag02 = glm::distance(P[idx[0]].position, P[idx[2]].position) <= glm::distance(P[idx[1]].position, P[idx[3]].position);
      auto& I = result.mesh.indices;
      if (diag02)
        I.insert(I.end(), {idx[0], idx[1], idx[2], idx[0], idx[2], idx[3]});
      else
        I.insert(I.end(), {idx[0], idx[1], idx[3], idx[1], idx[2], idx[3]});
    }
  return result;
}

}  // namespace ew::bake
