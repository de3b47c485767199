#include "atlas.hpp"

#include <array>
#include <bit>
#include <iterator>
#include <map>
#include <numeric>
#include <queue>
#include <stdexcept>

namespace ew::bake {

namespace {
constexpr float kGrowCos = 0.6428f;    // cos 50 degrees: how far a growing chart's faces may turn from its mean
constexpr float kMinStretch = 0.2588f; // cos 75 degrees: how far any face of a chart may turn from its normal
constexpr int kRotations = 8;          // packing tries every 45 degrees
constexpr int kFree = -1;

// Face normals, areas and neighbours across shared edges.
struct Faces {
  std::vector<glm::vec3> normal;
  std::vector<float> area;
  std::vector<std::vector<uint32_t>> neighbours;
};

Faces facesOf(const MeshData& m) {
  const size_t n = m.indices.size() / 3;
  Faces f;
  f.normal.resize(n);
  f.area.resize(n);
  f.neighbours.resize(n);
  std::map<std::pair<uint32_t, uint32_t>, std::vector<uint32_t>> edges;
  for (uint32_t t = 0; t < n; ++t) {
    const glm::vec3 a = m.vertices[m.indices[t * 3]].position, b = m.vertices[m.indices[t * 3 + 1]].position,
                    c = m.vertices[m.indices[t * 3 + 2]].position;
    const glm::vec3 cross = glm::cross(b - a, c - a);
    const float l = glm::length(cross);
    f.area[t] = 0.5f * l;
    f.normal[t] = l > 0.0f ? cross / l : glm::vec3(0, 0, 1);
    for (int k = 0; k < 3; ++k) {
      const uint32_t i = m.indices[t * 3 + k], j = m.indices[t * 3 + (k + 1) % 3];
      edges[{std::min(i, j), std::max(i, j)}].push_back(t);
    }
  }
  for (const auto& [edge, ts] : edges)
    for (uint32_t a : ts)
      for (uint32_t b : ts)
        if (a != b) f.neighbours[a].push_back(b);
  for (auto& nb : f.neighbours) {
    std::sort(nb.begin(), nb.end());
    nb.erase(std::unique(nb.begin(), nb.end()), nb.end());
  }
  return f;
}

struct Chart {
  std::vector<uint32_t> triangles;  // sorted
  glm::vec3 normal{0, 0, 1}, u{1, 0, 0}, v{0, 1, 0};
};

glm::vec3 meanNormal(const Faces& f, const std::vector<uint32_t>& triangles) {
  glm::vec3 n(0.0f);
  for (uint32_t t : triangles) n += f.normal[t] * f.area[t];
  return glm::length(n) > 0.0f ? glm::normalize(n) : glm::vec3(0, 0, 1);
}

// The convex hull of the points (Andrew's monotone chain), counter-clockwise.
std::vector<glm::vec2> convexHull(std::vector<glm::vec2> p) {
  std::sort(p.begin(), p.end(), [](glm::vec2 a, glm::vec2 b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  p.erase(std::unique(p.begin(), p.end()), p.end());
  if (p.size() < 3) return p;
  const auto turn = [](glm::vec2 o, glm::vec2 a, glm::vec2 b) { return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x); };
  std::vector<glm::vec2> h(2 * p.size());
  size_t k = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && turn(h[k - 2], h[k - 1], p[i]) <= 0.0f) --k;
    h[k++] = p[i];
  }
  for (size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && turn(h[k - 2], h[k - 1], p[i - 1]) <= 0.0f) --k;
    h[k++] = p[i - 1];
  }
  h.resize(k - 1);
  return h;
}

// Projection axes: the area-weighted mean face normal, u along an edge of the chart's smallest
// bounding rectangle in that plane (which has a side along an edge of its convex hull), so the
// rectangles the packer starts from are snug.
void project(const MeshData& m, const Faces& f, Chart& c) {
  c.normal = meanNormal(f, c.triangles);
  const glm::vec3 n = c.normal, helper = std::abs(n.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
  const glm::vec3 u = glm::normalize(glm::cross(helper, n)), v = glm::cross(n, u);
  std::vector<glm::vec2> points;
  for (uint32_t t : c.triangles)
    for (int k = 0; k < 3; ++k) {
      const glm::vec3 p = m.vertices[m.indices[t * 3 + k]].position;
      points.emplace_back(glm::dot(p, u), glm::dot(p, v));
    }
  const std::vector<glm::vec2> hull = convexHull(std::move(points));
  glm::vec2 axis(1, 0);
  float best = 1e30f;
  for (size_t i = 0; i < hull.size(); ++i) {
    const glm::vec2 e = hull[(i + 1) % hull.size()] - hull[i];
    if (glm::length(e) == 0.0f) continue;
    const glm::vec2 a = glm::normalize(e), b(-a.y, a.x);
    glm::vec2 lo(1e30f), hi(-1e30f);
    for (glm::vec2 q : hull) {
      const glm::vec2 r(glm::dot(q, a), glm::dot(q, b));
      lo = glm::min(lo, r), hi = glm::max(hi, r);
    }
    const float area = (hi.x - lo.x) * (hi.y - lo.y);
    if (area < best) best = area, axis = (hi.x - lo.x) >= (hi.y - lo.y) ? a : b;
  }
  c.u = glm::normalize(u * axis.x + v * axis.y);
  c.v = glm::cross(n, c.u);
}

glm::vec2 projected(const Chart& c, glm::vec3 p) { return {glm::dot(p, c.u), glm::dot(p, c.v)}; }

// Grows charts over the triangles still kFree in `chartOf`, seeded in index order. Each grows
// best-first: of its free neighbours, the one whose face normal is nearest the chart's mean
// joins next, while within kGrowCos of it. Triangles without area join wherever they touch.
std::vector<Chart> growCharts(const Faces& f, std::vector<int>& chartOf, int firstId) {
  std::vector<Chart> out;
  std::vector<int> queued(chartOf.size(), kFree);
  using Entry = std::pair<float, uint32_t>;  // nearer first, then the lower index
  const auto later = [](const Entry& a, const Entry& b) { return a.first < b.first || (a.first == b.first && a.second > b.second); };
  for (uint32_t seed = 0; seed < chartOf.size(); ++seed) {
    if (chartOf[seed] != kFree) continue;
    const int id = firstId + static_cast<int>(out.size());
    Chart c;
    glm::vec3 sum(0.0f);
    std::priority_queue<Entry, std::vector<Entry>, decltype(later)> open(later);
    open.push({1.0f, seed});
    queued[seed] = id;
    while (!open.empty()) {
      const uint32_t t = open.top().second;
      open.pop();
      const glm::vec3 mean = glm::length(sum) > 0.0f ? glm::normalize(sum) : f.normal[t];
      if (f.area[t] > 0.0f && glm::dot(f.normal[t], mean) < kGrowCos) continue;
      chartOf[t] = id;
      c.triangles.push_back(t);
      sum += f.normal[t] * f.area[t];
      const glm::vec3 now = glm::length(sum) > 0.0f ? glm::normalize(sum) : f.normal[t];
      for (uint32_t nb : f.neighbours[t])
        if (chartOf[nb] == kFree && queued[nb] != id) {
          queued[nb] = id;
          open.push({glm::dot(f.normal[nb], now), nb});
        }
    }
    std::sort(c.triangles.begin(), c.triangles.end());
    out.push_back(std::move(c));
  }
  return out;
}

struct Flat {  // a triangle in its chart's projection
  std::array<glm::vec2, 3> p;
  glm::vec2 lo, hi;
};

// Whether two projected triangles' interiors overlap: no edge normal of either separates them
// by more than `tolerance` (triangles sharing an edge or a corner touch, they do not overlap).
bool overlap(const Flat& a, const Flat& b, float tolerance) {
  for (const Flat* t : {&a, &b})
    for (int k = 0; k < 3; ++k) {
      const glm::vec2 e = t->p[static_cast<size_t>((k + 1) % 3)] - t->p[static_cast<size_t>(k)];
      const glm::vec2 axis = glm::normalize(glm::vec2(-e.y, e.x));
      float loA = 1e30f, hiA = -1e30f, loB = 1e30f, hiB = -1e30f;
      for (int i = 0; i < 3; ++i) {
        const float da = glm::dot(a.p[static_cast<size_t>(i)], axis), db = glm::dot(b.p[static_cast<size_t>(i)], axis);
        loA = std::min(loA, da), hiA = std::max(hiA, da), loB = std::min(loB, db), hiB = std::max(hiB, db);
      }
      if (hiA <= loB + tolerance || hiB <= loA + tolerance) return false;
    }
  return true;
}

// The chart's triangles that must leave it (sorted): faces more than 60 degrees from its normal,
// and those whose projection overlaps an earlier one's, found through a grid over the chart.
std::vector<uint32_t> misfits(const MeshData& m, const Faces& f, const Chart& c) {
  std::vector<uint32_t> out, ids;
  std::vector<Flat> flats;
  glm::vec2 lo(1e30f), hi(-1e30f);
  for (uint32_t t : c.triangles) {
    if (f.area[t] == 0.0f) continue;  // covers nothing
    if (glm::dot(f.normal[t], c.normal) < kMinStretch) {
      out.push_back(t);
      continue;
    }
    Flat fl;
    for (size_t k = 0; k < 3; ++k) fl.p[k] = projected(c, m.vertices[m.indices[t * 3 + k]].position);
    fl.lo = glm::min(fl.p[0], glm::min(fl.p[1], fl.p[2]));
    fl.hi = glm::max(fl.p[0], glm::max(fl.p[1], fl.p[2]));
    lo = glm::min(lo, fl.lo), hi = glm::max(hi, fl.hi);
    flats.push_back(fl);
    ids.push_back(t);
  }
  const int cells = std::clamp(static_cast<int>(std::sqrt(static_cast<float>(flats.size()))), 1, 256);
  const glm::vec2 cell = glm::max(hi - lo, glm::vec2(1e-12f)) / static_cast<float>(cells);
  const float tolerance = 1e-6f * std::max(hi.x - lo.x, hi.y - lo.y);
  std::vector<std::vector<size_t>> grid(static_cast<size_t>(cells * cells));
  std::vector<size_t> seen(flats.size(), SIZE_MAX);
  const auto cellOf = [&](glm::vec2 p) { return glm::clamp(glm::ivec2((p - lo) / cell), 0, cells - 1); };
  for (size_t i = 0; i < flats.size(); ++i) {
    const glm::ivec2 a = cellOf(flats[i].lo), b = cellOf(flats[i].hi);
    bool clash = false;
    for (int y = a.y; y <= b.y && !clash; ++y)
      for (int x = a.x; x <= b.x && !clash; ++x)
        for (size_t j : grid[static_cast<size_t>(y * cells + x)])
          if (seen[j] != i && (seen[j] = i, overlap(flats[i], flats[j], tolerance))) clash = true;
    if (clash) {
      out.push_back(ids[i]);
      continue;
    }
    for (int y = a.y; y <= b.y; ++y)
      for (int x = a.x; x <= b.x; ++x) grid[static_cast<size_t>(y * cells + x)].push_back(i);
  }
  std::sort(out.begin(), out.end());
  return out;
}

// Takes every chart's misfits out (projecting what stays again, until it holds none) and grows
// charts of their own from them, until no chart holds a misfit. A single triangle never does.
void settle(const MeshData& m, const Faces& f, std::vector<Chart>& charts, std::vector<int>& chartOf) {
  size_t checked = 0;
  while (checked < charts.size()) {
    for (; checked < charts.size(); ++checked) {
      Chart& c = charts[checked];
      for (;;) {
        project(m, f, c);
        const std::vector<uint32_t> out = misfits(m, f, c);
        if (out.empty()) break;
        for (uint32_t t : out) chartOf[t] = kFree;
        std::vector<uint32_t> keep;
        std::set_difference(c.triangles.begin(), c.triangles.end(), out.begin(), out.end(), std::back_inserter(keep));
        c.triangles = std::move(keep);
      }
    }
    for (Chart& c : growCharts(f, chartOf, static_cast<int>(charts.size()))) charts.push_back(std::move(c));
  }
}

float projectedArea(const Faces& f, const Chart& c) {
  float a = 0.0f;
  for (uint32_t t : c.triangles) a += f.area[t] * std::max(glm::dot(f.normal[t], c.normal), 0.0f);
  return a;
}

Flat flatOf(const MeshData& m, const Chart& c, uint32_t t) {
  Flat fl;
  for (size_t k = 0; k < 3; ++k) fl.p[k] = projected(c, m.vertices[m.indices[t * 3 + k]].position);
  fl.lo = glm::min(fl.p[0], glm::min(fl.p[1], fl.p[2]));
  fl.hi = glm::max(fl.p[0], glm::max(fl.p[1], fl.p[2]));
  return fl;
}

// Whether `small`'s triangles can join `into` in its projection: each within 60 degrees of its
// normal, none overlapping another of them or one of `into`'s (which keep their projection).
bool joins(const MeshData& m, const Faces& f, const Chart& into, const Chart& small) {
  std::vector<Flat> flats;
  glm::vec2 lo(1e30f), hi(-1e30f);
  for (uint32_t t : small.triangles) {
    if (f.area[t] == 0.0f) continue;
    if (glm::dot(f.normal[t], into.normal) < kMinStretch) return false;
    flats.push_back(flatOf(m, into, t));
    lo = glm::min(lo, flats.back().lo), hi = glm::max(hi, flats.back().hi);
  }
  float extent = std::max(hi.x - lo.x, hi.y - lo.y);
  std::vector<Flat> near;
  for (uint32_t t : into.triangles)
    if (f.area[t] > 0.0f) {
      const Flat fl = flatOf(m, into, t);
      if (glm::all(glm::lessThanEqual(fl.lo, hi)) && glm::all(glm::lessThanEqual(lo, fl.hi))) near.push_back(fl);
      extent = std::max({extent, fl.hi.x - fl.lo.x, fl.hi.y - fl.lo.y});
    }
  const float tolerance = 1e-6f * extent;
  for (size_t i = 0; i < flats.size(); ++i) {
    for (size_t j = 0; j < i; ++j)
      if (overlap(flats[i], flats[j], tolerance)) return false;
    for (const Flat& fl : near)
      if (overlap(flats[i], fl, tolerance)) return false;
  }
  return true;
}

// Charts whose projection is smaller than `small` (m^2) merge, smallest first, into the
// neighbouring chart they share most edges with, the first they join without a misfit.
void mergeSmall(const MeshData& m, const Faces& f, std::vector<Chart>& charts, std::vector<int>& chartOf, float small) {
  std::vector<float> area(charts.size());
  for (size_t i = 0; i < charts.size(); ++i) area[i] = projectedArea(f, charts[i]);
  std::vector<size_t> order(charts.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return area[a] < area[b]; });
  for (size_t ci : order) {
    if (charts[ci].triangles.empty() || area[ci] >= small) continue;
    std::map<int, int> shared;
    for (uint32_t t : charts[ci].triangles)
      for (uint32_t nb : f.neighbours[t])
        if (chartOf[nb] != static_cast<int>(ci)) ++shared[chartOf[nb]];
    std::vector<std::pair<int, int>> candidates(shared.begin(), shared.end());
    std::stable_sort(candidates.begin(), candidates.end(), [](auto a, auto b) { return a.second > b.second; });
    for (const auto& [d, edges] : candidates) {
      Chart& into = charts[static_cast<size_t>(d)];
      if (!joins(m, f, into, charts[ci])) continue;
      std::vector<uint32_t> merged;
      std::merge(into.triangles.begin(), into.triangles.end(), charts[ci].triangles.begin(), charts[ci].triangles.end(),
                 std::back_inserter(merged));
      into.triangles = std::move(merged);
      for (uint32_t t : charts[ci].triangles) chartOf[t] = d;
      charts[ci].triangles.clear();
      area[static_cast<size_t>(d)] = projectedArea(f, into);
      break;
    }
  }
  std::erase_if(charts, [](const Chart& c) { return c.triangles.empty(); });
  for (size_t i = 0; i < charts.size(); ++i)
    for (uint32_t t : charts[i].triangles) chartOf[t] = static_cast<int>(i);
}

// Cuts every chart longer than `longest` (metres, along u or v) and more than twice as long as
// wide, or wider than `wide` both ways and covering less than 40% of its bounding rectangle (a
// ring, an L), across its longer side at the middle, again until none is: a long chart sets the
// density of all the others, a ring keeps its inside from larger charts. The pieces keep their chart's
// projection, in which they do not fold.
void cutLoose(const MeshData& m, const Faces& f, std::vector<Chart>& charts, std::vector<int>& chartOf, float longest, float wide) {
  for (size_t ci = 0; ci < charts.size(); ++ci) {
    Chart& c = charts[ci];
    glm::vec2 lo(1e30f), hi(-1e30f);
    for (uint32_t t : c.triangles)
      for (int k = 0; k < 3; ++k) {
        const glm::vec2 q = projected(c, m.vertices[m.indices[t * 3 + k]].position);
        lo = glm::min(lo, q), hi = glm::max(hi, q);
      }
    const glm::vec2 extent = hi - lo;
    const bool loose = glm::all(glm::greaterThan(extent, glm::vec2(wide))) && projectedArea(f, c) < 0.4f * extent.x * extent.y;
    const bool thin = std::max(extent.x, extent.y) > longest && std::max(extent.x, extent.y) > 2.0f * std::min(extent.x, extent.y);
    if (!thin && !loose) continue;
    const bool alongU = extent.x >= extent.y;
    const glm::vec3 across = alongU ? c.u : c.v;
    const float mid = 0.5f * (alongU ? lo.x + hi.x : lo.y + hi.y);
    Chart far = c;
    far.triangles.clear();
    std::vector<uint32_t> near;
    for (uint32_t t : c.triangles) {
      const glm::vec3 centre = (m.vertices[m.indices[t * 3]].position + m.vertices[m.indices[t * 3 + 1]].position +
                                m.vertices[m.indices[t * 3 + 2]].position) / 3.0f;
      (glm::dot(centre, across) < mid ? near : far.triangles).push_back(t);
    }
    if (near.empty() || far.triangles.empty()) continue;
    c.triangles = std::move(near);
    for (uint32_t t : far.triangles) chartOf[t] = static_cast<int>(charts.size());
    charts.push_back(std::move(far));
    --ci;  // the nearer piece may need cutting again
  }
}

// A chart's own copy of its corners: the mesh vertices it uses (sorted), their projection
// (metres), and its triangles over them, in the chart's triangle order.
struct Shape {
  std::vector<uint32_t> vertices;
  std::vector<glm::vec2> q;
  std::vector<std::array<uint32_t, 3>> triangles;
  float area = 0.0f;
};

Shape shapeOf(const MeshData& m, const Faces& f, const Chart& c) {
  Shape s;
  for (uint32_t t : c.triangles)
    for (int k = 0; k < 3; ++k) s.vertices.push_back(m.indices[t * 3 + k]);
  std::sort(s.vertices.begin(), s.vertices.end());
  s.vertices.erase(std::unique(s.vertices.begin(), s.vertices.end()), s.vertices.end());
  for (uint32_t v : s.vertices) s.q.push_back(projected(c, m.vertices[v].position));
  const auto local = [&](uint32_t v) {
    return static_cast<uint32_t>(std::lower_bound(s.vertices.begin(), s.vertices.end(), v) - s.vertices.begin());
  };
  for (uint32_t t : c.triangles) s.triangles.push_back({local(m.indices[t * 3]), local(m.indices[t * 3 + 1]), local(m.indices[t * 3 + 2])});
  s.area = projectedArea(f, c);
  return s;
}

// A shape rasterised at one density and rotation, its corner at texel (0, 0).
struct Footprint {
  int w = 0, h = 0;
  std::vector<glm::vec2> corners;  // texels
  std::vector<glm::ivec2> rows;    // per row, the first and last texel touched (first > last: none)
  std::vector<glm::ivec3> runs;    // row, first and last texel of each run of touched texels
  std::vector<int> widest;         // the rows touched, widest first
};

// Marks every texel whose square the triangle touches (a superset of the texel centres any
// rasterise() with a small eps takes, so charts kept apart here stay apart there): per row of
// texels, the span of x the triangle reaches within the row's band of y, from its corners
// inside the band and its edges' crossings of the band's bounds.
void touch(glm::vec2 a, glm::vec2 b, glm::vec2 c, Footprint& fp, std::vector<uint8_t>& cover) {
  const int w = fp.w, h = fp.h;
  if ((b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y) == 0.0f) return;  // rasterise() takes nothing from it either
  const std::array<glm::vec2, 3> p{a, b, c};
  const int y0 = std::max(0, static_cast<int>(std::floor(std::min({a.y, b.y, c.y})))),
            y1 = std::min(h - 1, static_cast<int>(std::floor(std::max({a.y, b.y, c.y}))));
  for (int y = y0; y <= y1; ++y) {
    const float bottom = static_cast<float>(y), top = bottom + 1.0f;
    float lo = 1e30f, hi = -1e30f;
    for (size_t k = 0; k < 3; ++k) {
      const glm::vec2 e0 = p[k], e1 = p[(k + 1) % 3];
      if (e0.y >= bottom && e0.y <= top) lo = std::min(lo, e0.x), hi = std::max(hi, e0.x);
      for (float edge : {bottom, top})
        if ((e0.y - edge) * (e1.y - edge) < 0.0f) {
          const float x = e0.x + (e1.x - e0.x) * (edge - e0.y) / (e1.y - e0.y);
          lo = std::min(lo, x), hi = std::max(hi, x);
        }
    }
    if (lo > hi) continue;
    const int x0 = std::max(0, static_cast<int>(std::floor(lo - 1e-3f))), x1 = std::min(w - 1, static_cast<int>(std::floor(hi + 1e-3f)));
    if (x0 > x1) continue;
    std::fill_n(&cover[static_cast<size_t>(y) * static_cast<size_t>(w) + static_cast<size_t>(x0)], x1 - x0 + 1, uint8_t{1});
    glm::ivec2& span = fp.rows[static_cast<size_t>(y)];
    span = glm::ivec2(std::min(span.x, x0), std::max(span.y, x1));
  }
}

// `cover`: w * h zeros, and zeros again when it returns.
Footprint footprintOf(const Shape& s, float scale, int rotation, std::vector<uint8_t>& cover) {
  // Quarter turns exactly, the diagonals through cos and sin.
  const float angle = static_cast<float>(rotation) * 0.78539816f;
  constexpr float kQuarter[4][2] = {{1, 0}, {0, 1}, {-1, 0}, {0, -1}};
  const float c = rotation % 2 ? std::cos(angle) : kQuarter[rotation / 2][0],
              sn = rotation % 2 ? std::sin(angle) : kQuarter[rotation / 2][1];
  Footprint fp;
  glm::vec2 lo(1e30f), hi(-1e30f);
  for (glm::vec2 q : s.q) {
    const glm::vec2 p = glm::vec2(c * q.x - sn * q.y, sn * q.x + c * q.y) * scale;
    fp.corners.push_back(p);
    lo = glm::min(lo, p);
  }
  for (glm::vec2& p : fp.corners) p -= lo, hi = glm::max(hi, p);
  fp.w = static_cast<int>(std::floor(hi.x)) + 1;
  fp.h = static_cast<int>(std::floor(hi.y)) + 1;
  if (cover.size() < static_cast<size_t>(fp.w) * static_cast<size_t>(fp.h)) cover.resize(static_cast<size_t>(fp.w) * static_cast<size_t>(fp.h), 0);
  fp.rows.assign(static_cast<size_t>(fp.h), glm::ivec2(fp.w, -1));
  for (const auto& t : s.triangles) touch(fp.corners[t[0]], fp.corners[t[1]], fp.corners[t[2]], fp, cover);
  for (int y = 0; y < fp.h; ++y) {
    const glm::ivec2 span = fp.rows[static_cast<size_t>(y)];
    uint8_t* row = &cover[static_cast<size_t>(y) * static_cast<size_t>(fp.w)];
    for (int x = span.x; x <= span.y; ++x) {
      if (!row[x]) continue;
      int end = x;
      while (end + 1 <= span.y && row[end + 1]) ++end;
      fp.runs.emplace_back(y, x, end);
      x = end;
    }
    if (span.x > span.y) continue;
    std::fill(row + span.x, row + span.y + 1, uint8_t{0});
    fp.widest.push_back(y);
  }
  const auto width = [&](int y) { return fp.rows[static_cast<size_t>(y)].y - fp.rows[static_cast<size_t>(y)].x; };
  std::stable_sort(fp.widest.begin(), fp.widest.end(), [&](int a, int b) { return width(a) > width(b); });
  return fp;
}

// The packer's bitmap: a bit per texel, set where no chart's texel may go.
class Coverage {
public:
  Coverage(int size, int border) : size_(size), words_((size + 63) / 64), bits_(static_cast<size_t>(size) * static_cast<size_t>(words_), 0) {
    for (int y = 0; y < size; ++y) {
      if (y < border || y >= size - border) {
        set(y, 0, size - 1);
      } else {
        set(y, 0, border - 1);
        set(y, size - border, size - 1);
      }
    }
  }
  // The first set texel at or right of x in row y; size when none.
  int nextSet(int y, int x) const {
    if (x >= size_) return size_;
    const uint64_t* row = &bits_[static_cast<size_t>(y) * static_cast<size_t>(words_)];
    int w = x >> 6;
    uint64_t word = row[w] & (~uint64_t{0} << (x & 63));
    while (!word) {
      if (++w >= words_) return size_;
      word = row[w];
    }
    return std::min(size_, (w << 6) + std::countr_zero(word));
  }
  // The first clear texel at or right of x in row y; size when none.
  int nextClear(int y, int x) const {
    if (x >= size_) return size_;
    const uint64_t* row = &bits_[static_cast<size_t>(y) * static_cast<size_t>(words_)];
    int w = x >> 6;
    uint64_t word = ~row[w] & (~uint64_t{0} << (x & 63));
    while (!word) {
      if (++w >= words_) return size_;
      word = ~row[w];
    }
    return std::min(size_, (w << 6) + std::countr_zero(word));
  }
  // The longest run of clear texels in row y.
  int longestClear(int y) const {
    int& longest = longest_[static_cast<size_t>(y)];
    if (longest >= 0) return longest;
    longest = 0;
    for (int x = nextClear(y, 0); x < size_;) {
      const int end = nextSet(y, x);
      longest = std::max(longest, end - x);
      x = nextClear(y, end);
    }
    return longest;
  }
  void set(int y, int x0, int x1) {
    if (y < 0 || y >= size_) return;
    longest_[static_cast<size_t>(y)] = -1;
    x0 = std::max(x0, 0), x1 = std::min(x1, size_ - 1);
    uint64_t* row = &bits_[static_cast<size_t>(y) * static_cast<size_t>(words_)];
    for (int x = x0; x <= x1;) {
      const int bit = x & 63, n = std::min(64 - bit, x1 - x + 1);
      row[x >> 6] |= (n == 64 ? ~uint64_t{0} : ((uint64_t{1} << n) - 1)) << bit;
      x += n;
    }
  }

private:
  int size_, words_;
  std::vector<uint64_t> bits_;
  mutable std::vector<int> longest_ = std::vector<int>(static_cast<size_t>(size_), -1);  // -1: not known
};

// The first position, row by row from the bottom and then from the left, where no row of the
// footprint (from its first to its last texel) meets a set texel; x = -1 when there is none with
// y < below. A clash moves the footprint just past the run of set texels it met; the widest rows
// are tried first, as they clash most.
glm::ivec2 firstFit(const Coverage& cov, const Footprint& fp, int size, int below) {
  if (fp.widest.empty()) return {0, 0};
  std::vector<int> rows = fp.widest;  // a row that clashed is tried first next time: it will likely clash again
  const int widest = rows[0], width = fp.rows[static_cast<size_t>(widest)].y - fp.rows[static_cast<size_t>(widest)].x + 1;
  for (int y = 0; y + fp.h <= size && y < below; ++y)
    for (int x = 0; x + fp.w <= size && cov.longestClear(y + widest) >= width;) {
      int next = -1;
      for (size_t k = 0; k < rows.size() && next < 0; ++k) {
        const int r = rows[k];
        const glm::ivec2 span = fp.rows[static_cast<size_t>(r)];
        const int hit = cov.nextSet(y + r, x + span.x);
        if (hit > x + span.y) continue;
        next = cov.nextClear(y + r, hit) - span.x;
        std::rotate(rows.begin(), rows.begin() + static_cast<std::ptrdiff_t>(k), rows.begin() + static_cast<std::ptrdiff_t>(k) + 1);
      }
      if (next < 0) return {x, y};
      x = next;
    }
  return {-1, -1};
}

struct Placement {
  int rotation = 0;
  glm::ivec2 offset{0};
};

// Packs the shapes in `order` at `scale` texels per metre, each at the rotation and position
// whose top ends lowest; false as soon as one does not fit.
bool pack(const std::vector<Shape>& shapes, const std::vector<size_t>& order, float scale, int size, int gutter,
          std::vector<Placement>& out) {
  Coverage cov(size, gutter);
  out.assign(shapes.size(), {});
  std::vector<uint8_t> scratch;
  for (size_t i : order) {
    int top = INT32_MAX;
    Footprint best;
    for (int r = 0; r < kRotations; ++r) {
      Footprint fp = footprintOf(shapes[i], scale, r, scratch);
      const glm::ivec2 at = firstFit(cov, fp, size, top == INT32_MAX ? size : top - fp.h);
      if (at.x < 0) continue;
      top = at.y + fp.h;
      out[i] = {r, at};
      best = std::move(fp);
    }
    if (top == INT32_MAX) return false;
    // Everything within 2 * gutter of its texels is taken: no texel lies within gutter of two charts.
    const int g = 2 * gutter;
    for (const glm::ivec3& run : best.runs)
      for (int y = run.x - g; y <= run.x + g; ++y) cov.set(out[i].offset.y + y, out[i].offset.x + run.y - g, out[i].offset.x + run.z + g);
  }
  return true;
}

// The largest density at which everything fits (within 0.5%), by bisection, and its placements.
float densest(const std::vector<Shape>& shapes, const std::vector<size_t>& order, int size, int gutter, std::vector<Placement>& placed) {
  double area = 0.0;
  for (const Shape& s : shapes) area += s.area;
  // The densities that would cover 55% and 75% of the texels, moved out until they hold the limit.
  const float full = static_cast<float>(size / std::sqrt(std::max(area, 1e-12)));
  float lo = full * std::sqrt(0.55f), hi = full * std::sqrt(0.75f);
  std::vector<Placement> trial;
  for (int tries = 0; !pack(shapes, order, lo, size, gutter, placed); ++tries) {
    if (tries == 40) throw std::runtime_error("atlas: the charts fit at no density");
    hi = lo;
    lo *= 0.8f;
  }
  while (hi < full && pack(shapes, order, hi, size, gutter, trial)) {
    lo = hi;
    placed = trial;
    hi = std::min(full, hi * 1.1f);
  }
  while (hi - lo > 0.005f * lo) {
    const float mid = 0.5f * (lo + hi);
    if (pack(shapes, order, mid, size, gutter, trial)) {
      lo = mid;
      placed = trial;
    } else {
      hi = mid;
    }
  }
  return lo;
}

// The mesh with one vertex per chart and vertex it uses, uv where the chart was placed, the
// triangles in their order.
Atlas assemble(const MeshData& m, const std::vector<Chart>& charts, const std::vector<Shape>& shapes,
               const std::vector<Placement>& placed, float scale, int size) {
  Atlas out;
  out.charts = static_cast<int>(charts.size());
  out.texelsPerMetre = scale;
  out.chartOfTriangle.assign(m.indices.size() / 3, 0);
  out.mesh.indices.resize(m.indices.size());
  std::vector<uint8_t> scratch;
  for (size_t ci = 0; ci < charts.size(); ++ci) {
    const Footprint fp = footprintOf(shapes[ci], scale, placed[ci].rotation, scratch);
    const auto base = static_cast<uint32_t>(out.mesh.vertices.size());
    for (size_t k = 0; k < shapes[ci].vertices.size(); ++k) {
      Vertex v = m.vertices[shapes[ci].vertices[k]];
      v.uv = (fp.corners[k] + glm::vec2(placed[ci].offset)) / static_cast<float>(size);
      out.mesh.vertices.push_back(v);
    }
    for (size_t j = 0; j < charts[ci].triangles.size(); ++j) {
      const uint32_t t = charts[ci].triangles[j];
      out.chartOfTriangle[t] = static_cast<int>(ci);
      for (size_t k = 0; k < 3; ++k) out.mesh.indices[t * 3 + k] = base + shapes[ci].triangles[j][k];
    }
  }
  return out;
}
// The stretch figures over the triangles covering at least a texel: under that, the float uv's
// rounding is no longer small against the triangle.
void stretchOf(Atlas& a, const std::vector<float>& area, int size) {
  a.minStretch = 1.0f, a.maxStretch = 0.0f;
  const double s = size, perTexel = 1.0 / (static_cast<double>(a.texelsPerMetre) * a.texelsPerMetre);
  for (size_t t = 0; t < area.size(); ++t) {
    if (area[t] < perTexel) continue;
    const glm::dvec2 p = glm::dvec2(a.mesh.vertices[a.mesh.indices[t * 3]].uv) * s, q = glm::dvec2(a.mesh.vertices[a.mesh.indices[t * 3 + 1]].uv) * s,
                     r = glm::dvec2(a.mesh.vertices[a.mesh.indices[t * 3 + 2]].uv) * s;
    const double stretch = 0.5 * std::abs((q.x - p.x) * (r.y - p.y) - (r.x - p.x) * (q.y - p.y)) * perTexel / area[t];
    a.minStretch = std::min(a.minStretch, static_cast<float>(stretch)), a.maxStretch = std::max(a.maxStretch, static_cast<float>(stretch));
  }
}
}  // namespace

Atlas buildAtlas(const MeshData& m, int size, int gutter) {
  const Faces f = facesOf(m);
  std::vector<int> chartOf(f.area.size(), kFree);
  std::vector<Chart> charts = growCharts(f, chartOf, 0);
  const int grown = static_cast<int>(charts.size());
  settle(m, f, charts, chartOf);
  // Small: under a 16x16 square at the density that would fill 60% of the atlas.
  double total = 0.0;
  for (float a : f.area) total += a;
  const double expected = size * std::sqrt(0.6 / std::max(total, 1e-12));
  mergeSmall(m, f, charts, chartOf, static_cast<float>(static_cast<double>(kSmallChartTexels) / (expected * expected)));
  cutLoose(m, f, charts, chartOf, static_cast<float>(0.5 * size / expected), static_cast<float>(32.0 / expected));

  std::vector<Shape> shapes;
  for (const Chart& c : charts) shapes.push_back(shapeOf(m, f, c));
  std::vector<size_t> order(shapes.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return shapes[a].area > shapes[b].area; });
  std::vector<Placement> placed;
  const float scale = densest(shapes, order, size, gutter, placed);
  Atlas out = assemble(m, charts, shapes, placed, scale, size);
  out.grownCharts = grown;
  stretchOf(out, f.area, size);
  computeTangents(out.mesh);
  return out;
}

AtlasCheck checkAtlas(const Atlas& atlas, int size, int gutter) {
  AtlasCheck r;
  const size_t n = static_cast<size_t>(size) * static_cast<size_t>(size);
  std::vector<int> owner(n, -1);
  std::vector<uint8_t> count(n, 0);
  std::vector<size_t> perChart(static_cast<size_t>(atlas.charts), 0);
  const MeshData& m = atlas.mesh;
  const auto corner = [&](size_t t, size_t k) { return m.vertices[m.indices[t * 3 + k]].uv * static_cast<float>(size); };
  for (size_t t = 0; t < m.indices.size() / 3; ++t) {
    rasterise(corner(t, 0), corner(t, 1), corner(t, 2), size, 1e-4f, [&](int x, int y, glm::vec3) {
      uint8_t& c = count[static_cast<size_t>(y) * static_cast<size_t>(size) + static_cast<size_t>(x)];
      if (c < 255) ++c;
    });
    rasterise(corner(t, 0), corner(t, 1), corner(t, 2), size, -1e-3f, [&](int x, int y, glm::vec3) {
      owner[static_cast<size_t>(y) * static_cast<size_t>(size) + static_cast<size_t>(x)] = atlas.chartOfTriangle[t];
    });
  }
  for (size_t i = 0; i < n; ++i) {
    r.coveredTexels += count[i] > 0;
    r.overlappingTexels += count[i] > 1;
    if (owner[i] >= 0 && static_cast<size_t>(owner[i]) < perChart.size()) ++perChart[static_cast<size_t>(owner[i])];
  }
  size_t inSmall = 0, owned = 0;
  for (size_t c : perChart) owned += c, inSmall += c < kSmallChartTexels ? c : 0;
  r.smallChartShare = owned ? static_cast<float>(inSmall) / static_cast<float>(owned) : 0.0f;
  // The charts within `gutter` of each texel, along the row and then down the column: -1 none,
  // -2 two or more, else the one chart.
  const auto combine = [](int a, int b) { return a == -1 ? b : b == -1 || a == b ? a : -2; };
  std::vector<int> across(n, -1);
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      int c = -1;
      for (int dx = std::max(0, x - gutter); dx <= std::min(size - 1, x + gutter); ++dx)
        c = combine(c, owner[static_cast<size_t>(y) * static_cast<size_t>(size) + static_cast<size_t>(dx)]);
      across[static_cast<size_t>(y) * static_cast<size_t>(size) + static_cast<size_t>(x)] = c;
    }
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      int c = -1;
      for (int dy = std::max(0, y - gutter); dy <= std::min(size - 1, y + gutter); ++dy)
        c = combine(c, across[static_cast<size_t>(dy) * static_cast<size_t>(size) + static_cast<size_t>(x)]);
      r.gutterViolations += c == -2;
    }
  r.utilisation = static_cast<float>(r.coveredTexels) / static_cast<float>(n);
  return r;
}

std::vector<uint8_t> atlasPicture(const Atlas& atlas, const std::vector<uint8_t>& rgba, int size) {
  const size_t n = static_cast<size_t>(size);
  std::vector<int> owner(n * n, -1);
  const MeshData& m = atlas.mesh;
  const auto corner = [&](size_t t, size_t k) { return m.vertices[m.indices[t * 3 + k]].uv * static_cast<float>(size); };
  for (size_t t = 0; t < m.indices.size() / 3; ++t)
    rasterise(corner(t, 0), corner(t, 1), corner(t, 2), size, -1e-3f,
              [&](int x, int y, glm::vec3) { owner[static_cast<size_t>(y) * n + static_cast<size_t>(x)] = atlas.chartOfTriangle[t]; });
  const auto at = [&](int x, int y) { return x < 0 || y < 0 || x >= size || y >= size ? -1 : owner[static_cast<size_t>(y) * n + static_cast<size_t>(x)]; };
  const size_t half = n / 2;
  std::vector<uint8_t> out(half * half * 4, 255);
  for (size_t y = 0; y < half; ++y)
    for (size_t x = 0; x < half; ++x) {
      glm::vec3 colour(0.0f);
      bool inside = false, edge = false;
      for (int k = 0; k < 4; ++k) {
        const int tx = static_cast<int>(x * 2) + (k & 1), ty = static_cast<int>(y * 2) + (k >> 1);
        const uint8_t* p = &rgba[(static_cast<size_t>(ty) * n + static_cast<size_t>(tx)) * 4];
        colour += glm::vec3(p[3], p[1], 255.0f) * 0.25f;  // DXT5_NM: x in alpha, y in green; z shown full
        const int c = at(tx, ty);
        inside = inside || c >= 0;
        edge = edge || (c >= 0 && (at(tx + 1, ty) != c || at(tx - 1, ty) != c || at(tx, ty + 1) != c || at(tx, ty - 1) != c));
      }
      if (edge) colour = glm::vec3(0.0f);
      else if (!inside) colour *= 0.45f;
      for (size_t c = 0; c < 3; ++c) out[(y * half + x) * 4 + c] = static_cast<uint8_t>(std::lround(colour[static_cast<glm::length_t>(c)]));
    }
  return out;
}

}  // namespace ew::bake
