#include "atlas.hpp"

#include <algorithm>
#include <iterator>
#include <map>
#include <numeric>
#include <queue>

namespace ew::bake {

namespace {
constexpr float kConeCos = 0.7071f;  // 45 degrees from the chart's mean normal

struct Chart {
  std::vector<uint32_t> triangles;
  glm::vec3 u{1, 0, 0}, v{0, 1, 0};   // projection axes
  glm::vec2 lo{0.0f}, hi{0.0f};       // projected bounds (metres)
  glm::vec2 offset{0.0f};             // packed position (texels)
  bool turned = false;                // packed a quarter turn round
};

// The mean of the triangle's (smooth) vertex normals: steadier than the face normal on a
// reduced sculpt, whose faces follow the detail that was collapsed away.
glm::vec3 smoothNormal(const MeshData& m, uint32_t t) {
  const glm::vec3 n = m.vertices[m.indices[t * 3]].normal + m.vertices[m.indices[t * 3 + 1]].normal +
                      m.vertices[m.indices[t * 3 + 2]].normal;
  const float l = glm::length(n);
  return l > 0.0f ? n / l : glm::vec3(0, 0, 1);
}

glm::vec3 faceNormal(const MeshData& m, uint32_t t, float* area = nullptr) {
  const glm::vec3 a = m.vertices[m.indices[t * 3]].position, b = m.vertices[m.indices[t * 3 + 1]].position,
                  c = m.vertices[m.indices[t * 3 + 2]].position;
  const glm::vec3 n = glm::cross(b - a, c - a);
  const float l = glm::length(n);
  if (area) *area = 0.5f * l;
  return l > 0.0f ? n / l : glm::vec3(0, 0, 1);
}

// Projection axes for a chart: its area-weighted mean normal, with u along the principal axis
// of the projected points.
void project(const MeshData& m, Chart& c) {
  glm::vec3 n(0.0f);
  for (uint32_t t : c.triangles) {
    float area = 0;
    const glm::vec3 fn = faceNormal(m, t, &area);
    n += fn * area;
  }
  n = glm::length(n) > 0 ? glm::normalize(n) : glm::vec3(0, 0, 1);
  const glm::vec3 helper = std::abs(n.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
  glm::vec3 u = glm::normalize(glm::cross(helper, n)), v = glm::cross(n, u);
  // Principal direction of the projected points, so the packed rectangle is snug.
  glm::vec2 mean(0.0f);
  size_t count = 0;
  for (uint32_t t : c.triangles)
    for (int k = 0; k < 3; ++k, ++count) {
      const glm::vec3 p = m.vertices[m.indices[t * 3 + k]].position;
      mean += glm::vec2(glm::dot(p, u), glm::dot(p, v));
    }
  mean /= static_cast<float>(count);
  float sxx = 0, sxy = 0, syy = 0;
  for (uint32_t t : c.triangles)
    for (int k = 0; k < 3; ++k) {
      const glm::vec3 p = m.vertices[m.indices[t * 3 + k]].position;
      const glm::vec2 d = glm::vec2(glm::dot(p, u), glm::dot(p, v)) - mean;
      sxx += d.x * d.x, sxy += d.x * d.y, syy += d.y * d.y;
    }
  const float angle = 0.5f * std::atan2(2.0f * sxy, sxx - syy);
  const glm::vec3 u2 = u * std::cos(angle) + v * std::sin(angle);
  c.u = u2;
  c.v = glm::cross(n, u2);
  c.lo = glm::vec2(1e30f);
  c.hi = glm::vec2(-1e30f);
  for (uint32_t t : c.triangles)
    for (int k = 0; k < 3; ++k) {
      const glm::vec3 p = m.vertices[m.indices[t * 3 + k]].position;
      const glm::vec2 q(glm::dot(p, c.u), glm::dot(p, c.v));
      c.lo = glm::min(c.lo, q);
      c.hi = glm::max(c.hi, q);
    }
}

glm::vec2 uvOf(const Chart& c, glm::vec3 p, float scale) {
  glm::vec2 q = (glm::vec2(glm::dot(p, c.u), glm::dot(p, c.v)) - c.lo) * scale;
  if (c.turned) q = glm::vec2((c.hi.y - c.lo.y) * scale - q.y, q.x);  // a rotation: orientation kept
  return c.offset + q;
}

// Triangles that the chart's projection turns over (their face points away from the chart).
std::vector<uint32_t> flipped(const MeshData& m, const Chart& c) {
  std::vector<uint32_t> out;
  for (uint32_t t : c.triangles) {
    glm::vec2 q[3];
    for (int k = 0; k < 3; ++k) q[k] = uvOf(c, m.vertices[m.indices[t * 3 + k]].position, 1.0f);
    if ((q[1].x - q[0].x) * (q[2].y - q[0].y) - (q[2].x - q[0].x) * (q[1].y - q[0].y) <= 0.0f) out.push_back(t);
  }
  return out;
}

// The chart's triangles that cover a texel centre an earlier triangle of the chart already
// covers, at `scale` texels per metre with the chart at a whole-texel offset as pack() places it.
std::vector<uint32_t> folded(const MeshData& m, const Chart& c, float scale) {
  glm::ivec2 dim = glm::ivec2(glm::ceil((c.hi - c.lo) * scale)) + 2;
  if (c.turned) std::swap(dim.x, dim.y);
  std::vector<uint8_t> hit(static_cast<size_t>(dim.x) * static_cast<size_t>(dim.y), 0);
  Chart local = c;
  local.offset = glm::vec2(1.0f);
  std::vector<uint32_t> out;
  std::vector<size_t> mine;
  for (uint32_t t : c.triangles) {
    glm::vec2 q[3];
    for (int k = 0; k < 3; ++k) q[k] = uvOf(local, m.vertices[m.indices[t * 3 + k]].position, scale);
    bool clash = false;
    mine.clear();
    rasterise(q[0], q[1], q[2], std::max(dim.x, dim.y), 1e-4f, [&](int x, int y, glm::vec3) {
      if (x >= dim.x || y >= dim.y) return;
      const size_t i = static_cast<size_t>(y) * static_cast<size_t>(dim.x) + static_cast<size_t>(x);
      clash = clash || hit[i];
      mine.push_back(i);
    });
    if (clash)
      out.push_back(t);  // it leaves the chart, so it marks nothing
    else
      for (size_t i : mine) hit[i] = 1;
  }
  return out;
}

// Takes `out` (a sorted subset of the chart's triangles) out of the chart, each into a chart of
// its own appended to `into`.
void eject(const MeshData& m, Chart& c, const std::vector<uint32_t>& out, std::vector<Chart>& into) {
  if (out.empty()) return;
  std::vector<uint32_t> keep;
  std::set_difference(c.triangles.begin(), c.triangles.end(), out.begin(), out.end(), std::back_inserter(keep));
  c.triangles = std::move(keep);
  for (uint32_t t : out) {
    Chart single;
    single.triangles = {t};
    project(m, single);
    into.push_back(std::move(single));
  }
}

// Skyline packing (in `order`, longest first): each chart rests on the outline of what is
// packed, upright or turned, wherever its top edge ends lowest; returns the height used (or more
// than `size` when a chart does not fit across the square).
float pack(std::vector<Chart>& charts, const std::vector<size_t>& order, float scale, int size, int gutter) {
  std::vector<int> sky(static_cast<size_t>(size), 0);
  std::vector<int> window;  // indices of a monotone queue, for the sliding maximum
  int top = 0;
  for (size_t i : order) {
    Chart& c = charts[i];
    const glm::vec2 extent = glm::ceil((c.hi - c.lo) * scale) + static_cast<float>(2 * gutter + 1);
    // Longer than the square's side: it fits neither upright nor turned (and would overflow int).
    if (std::max(extent.x, extent.y) > static_cast<float>(size)) return static_cast<float>(size) * 2.0f;
    const glm::ivec2 box(extent);
    int bestTop = INT32_MAX, bestY = 0, bestX = 0;
    bool bestTurned = false;
    for (bool turned : {false, true}) {
      const int w = turned ? box.y : box.x, h = turned ? box.x : box.y;
      if (w > size) continue;
      // Sliding maximum of sky[x - w + 1, x]: where the chart's bottom would rest.
      window.clear();
      size_t head = 0;
      for (int x = 0; x < size; ++x) {
        while (window.size() > head && sky[static_cast<size_t>(window.back())] <= sky[static_cast<size_t>(x)]) window.pop_back();
        window.push_back(x);
        if (window[head] <= x - w) ++head;
        if (x < w - 1) continue;
        const int y = sky[static_cast<size_t>(window[head])];
        if (y + h < bestTop) {
          bestTop = y + h;
          bestY = y;
          bestX = x - w + 1;
          bestTurned = turned;
        }
      }
    }
    if (bestTop == INT32_MAX) return static_cast<float>(size) * 2.0f;
    c.turned = bestTurned;
    const int w = bestTurned ? box.y : box.x;
    for (int x = bestX; x < bestX + w; ++x) sky[static_cast<size_t>(x)] = bestTop;
    c.offset = glm::vec2(bestX + gutter, bestY + gutter);
    top = std::max(top, bestTop);
  }
  return static_cast<float>(top);
}
}  // namespace

Atlas buildAtlas(const MeshData& m, int size, int gutter) {
  const auto triangles = static_cast<uint32_t>(m.indices.size() / 3);
  // Triangle neighbours across shared edges.
  std::map<std::pair<uint32_t, uint32_t>, std::vector<uint32_t>> edges;
  for (uint32_t t = 0; t < triangles; ++t)
    for (int k = 0; k < 3; ++k) {
      uint32_t a = m.indices[t * 3 + k], b = m.indices[t * 3 + (k + 1) % 3];
      edges[{std::min(a, b), std::max(a, b)}].push_back(t);
    }
  std::vector<std::vector<uint32_t>> neighbours(triangles);
  for (const auto& [edge, ts] : edges)
    for (uint32_t a : ts)
      for (uint32_t b : ts)
        if (a != b) neighbours[a].push_back(b);

  // Grow charts in index order (deterministic).
  std::vector<int> chartOf(triangles, -1);
  std::vector<Chart> grown;
  float totalArea = 0.0f;  // of the whole mesh, metres^2
  for (uint32_t seed = 0; seed < triangles; ++seed) {
    if (chartOf[seed] >= 0) continue;
    Chart c;
    glm::vec3 sum(0.0f);
    std::queue<uint32_t> open;
    open.push(seed);
    chartOf[seed] = static_cast<int>(grown.size());
    while (!open.empty()) {
      const uint32_t t = open.front();
      open.pop();
      float area = 0;
      faceNormal(m, t, &area);
      sum += smoothNormal(m, t) * area;
      totalArea += area;
      c.triangles.push_back(t);
      const glm::vec3 mean = glm::length(sum) > 0 ? glm::normalize(sum) : smoothNormal(m, seed);
      for (uint32_t nb : neighbours[t])
        if (chartOf[nb] < 0 && glm::dot(smoothNormal(m, nb), mean) > kConeCos) {
          chartOf[nb] = static_cast<int>(grown.size());
          open.push(nb);
        }
    }
    std::sort(c.triangles.begin(), c.triangles.end());
    grown.push_back(std::move(c));
  }

  // Pack, test every chart where it landed, take out the triangles that fold, and pack again.
  const int grownCharts = static_cast<int>(grown.size());
  std::vector<Chart> charts = std::move(grown);
  float scale = 0.0f;
  for (;;) {
    // Triangles turned over by their chart's projection go to charts of their own.
    std::vector<Chart> next;
    for (Chart& c : charts) {
      project(m, c);
      if (c.triangles.size() > 1) {
        const std::vector<uint32_t> out = flipped(m, c);
        eject(m, c, out, next);
        if (!out.empty()) project(m, c);
      }
      // A chart of degenerate (zero-area) triangles loses them all: nothing is left to place.
      if (!c.triangles.empty()) next.push_back(std::move(c));
    }
    charts = std::move(next);
    std::vector<size_t> order(charts.size());
    std::iota(order.begin(), order.end(), 0);
    const auto longest = [&](size_t k) { return std::max(charts[k].hi.x - charts[k].lo.x, charts[k].hi.y - charts[k].lo.y); };
    std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return longest(a) > longest(b); });
    // The largest density at which the packing fits, by bisection.
    float lo = 0.0f, hi = std::sqrt(static_cast<float>(size) * static_cast<float>(size) / std::max(totalArea, 1e-12f));
    for (int i = 0; i < 20; ++i) {
      const float mid = 0.5f * (lo + hi);
      (pack(charts, order, mid, size, gutter) <= static_cast<float>(size) ? lo : hi) = mid;
    }
    scale = lo;
    pack(charts, order, scale, size, gutter);
    // Triangles that fold over others of their chart where it landed leave it, as above.
    size_t moved = 0;
    std::vector<Chart> placed;
    for (Chart& c : charts) {
      if (c.triangles.size() > 1) {
        const std::vector<uint32_t> out = folded(m, c, scale);
        moved += out.size();
        eject(m, c, out, placed);
      }
      placed.push_back(std::move(c));
    }
    charts = std::move(placed);
    if (moved == 0) break;
  }
  // The last pack placed the charts as they are now.

  Atlas out;
  out.charts = static_cast<int>(charts.size());
  out.grownCharts = grownCharts;
  out.texelsPerMetre = scale;
  out.chartOfTriangle.assign(triangles, 0);
  // One vertex per (chart, original vertex); triangles keep their order.
  std::vector<std::map<uint32_t, uint32_t>> lookup(charts.size());
  for (size_t ci = 0; ci < charts.size(); ++ci) {
    std::map<uint32_t, uint32_t>& local = lookup[ci];
    std::vector<uint32_t> sorted = charts[ci].triangles;
    std::sort(sorted.begin(), sorted.end());
    for (uint32_t t : sorted) {
      out.chartOfTriangle[t] = static_cast<int>(ci);
      for (int k = 0; k < 3; ++k) {
        const uint32_t v = m.indices[t * 3 + k];
        auto [it, fresh] = local.try_emplace(v, static_cast<uint32_t>(out.mesh.vertices.size()));
        if (fresh) {
          Vertex vx = m.vertices[v];
          vx.uv = uvOf(charts[ci], vx.position, scale) / static_cast<float>(size);
          out.mesh.vertices.push_back(vx);
        }
      }
    }
  }
  out.mesh.indices.resize(m.indices.size());
  for (uint32_t t = 0; t < triangles; ++t)
    for (int k = 0; k < 3; ++k)
      out.mesh.indices[t * 3 + k] = lookup[static_cast<size_t>(out.chartOfTriangle[t])].at(m.indices[t * 3 + k]);
  computeTangents(out.mesh);
  return out;
}

AtlasCheck checkAtlas(const Atlas& atlas, int size, int gutter) {
  AtlasCheck r;
  const size_t n = static_cast<size_t>(size) * static_cast<size_t>(size);
  std::vector<int> owner(n, -1);
  std::vector<uint8_t> count(n, 0);
  const MeshData& m = atlas.mesh;
  for (size_t t = 0; t < m.indices.size() / 3; ++t) {
    const glm::vec2 a = m.vertices[m.indices[t * 3]].uv * static_cast<float>(size);
    const glm::vec2 b = m.vertices[m.indices[t * 3 + 1]].uv * static_cast<float>(size);
    const glm::vec2 c = m.vertices[m.indices[t * 3 + 2]].uv * static_cast<float>(size);
    rasterise(a, b, c, size, 1e-4f, [&](int x, int y, glm::vec3) {
      const size_t i = static_cast<size_t>(y) * static_cast<size_t>(size) + static_cast<size_t>(x);
      if (count[i] < 255) ++count[i];
      owner[i] = atlas.chartOfTriangle[t];
    });
  }
  for (size_t i = 0; i < n; ++i) {
    r.coveredTexels += count[i] > 0;
    r.overlappingTexels += count[i] > 1;
  }
  // Every covered texel's neighbourhood of radius `gutter` must hold no other chart's texel.
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      const int c = owner[static_cast<size_t>(y) * static_cast<size_t>(size) + static_cast<size_t>(x)];
      if (c < 0) continue;
      for (int dy = 0; dy <= gutter; ++dy)  // half the window: each pair is seen once
        for (int dx = -gutter; dx <= gutter; ++dx) {
          if (dy == 0 && dx <= 0) continue;
          const int xx = x + dx, yy = y + dy;
          if (xx < 0 || yy < 0 || xx >= size || yy >= size) continue;
          const int o = owner[static_cast<size_t>(yy) * static_cast<size_t>(size) + static_cast<size_t>(xx)];
          if (o >= 0 && o != c) ++r.gutterViolations;
        }
    }
  r.utilisation = static_cast<float>(r.coveredTexels) / static_cast<float>(n);
  return r;
}

}  // namespace ew::bake
