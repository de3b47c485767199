// A UV atlas for a reduced mesh, so each statue gets its own normal, albedo and specular maps.
// Charts: grown best-first from seed triangles (in index order) over neighbouring triangles
// whose face normal stays within 50 degrees of the chart's area-weighted mean face normal. Each
// is projected onto the plane of that normal, u along a side of its smallest bounding rectangle.
// A triangle more than 75 degrees from it (texel area under cos 75 = 0.26 of its surface area)
// or overlapping an earlier one in the projection (a fold) leaves, and those that left grow
// charts of their own the same way. Charts smaller than 16x16 texels at the density that would
// fill 60% of the atlas then merge into the neighbour they share most edges with, where they
// join its projection without either fault. Last, a chart longer than half the atlas at that
// density and more than twice as long as wide, or covering less than 40% of its bounding
// rectangle (a ring, an L) and wider than 32 texels both ways, is cut across its longer side, in
// its own projection, until none is. So
// charts are cut where distortion, a fold or the packing needs it, and nowhere else.
// Packing by shape: at one texel density for the whole mesh, every chart is rasterised
// conservatively (every texel its triangles touch) at eight rotations, 45 degrees apart, and
// placed largest first onto a coverage bitmap at the first position, row by row, of the
// rotation whose top ends lowest. Each reserves everything within 2 * gutter of its texels, so
// no texel lies within `gutter` of two charts and mip levels do not bleed; the border keeps
// `gutter`. The density is the largest at which everything fits (within 0.5%), by bisection.
// Seams duplicate vertices and the tangents are recomputed for the new uv; nothing else changes.
#pragma once
#include <algorithm>
#include <cmath>
#include <vector>

#include "mesh.hpp"

namespace ew::bake {

struct Atlas {
  MeshData mesh;  // uv in [0, 1]; vertices split along chart seams
  std::vector<int> chartOfTriangle;
  int charts = 0;
  int grownCharts = 0;   // as first grown, before small ones merged and triangles left for folds
  float texelsPerMetre = 0.0f;
  // Texel area over surface area (in texelsPerMetre^2), over the triangles covering at least a
  // texel: the cos of the angle between face and chart normal, so from cos 75 degrees to 1.
  float minStretch = 1.0f, maxStretch = 1.0f;
};

// `size` texels square; `gutter`: no texel lies within `gutter` texels of two charts.
Atlas buildAtlas(const MeshData& mesh, int size, int gutter);

// A chart covering fewer texels than this (a 16x16 square) counts as small.
inline constexpr size_t kSmallChartTexels = 16 * 16;

struct AtlasCheck {
  size_t coveredTexels = 0, overlappingTexels = 0;
  size_t gutterViolations = 0;  // texels within `gutter` of two different charts
  float utilisation = 0.0f;     // covered / all texels
  float smallChartShare = 0.0f; // of the covered texels, those in charts covering fewer than kSmallChartTexels
};

// Rasterises every triangle at texel centres: no texel may be covered twice (interiors), and no
// texel may lie within `gutter` texels of two charts (coverage as the bake takes it, edges
// included).
AtlasCheck checkAtlas(const Atlas& atlas, int size, int gutter);

// A picture of the layout for people: `rgba`, the normal map's level 0 decoded (size x size),
// as colours at half size, dimmed outside the charts, every chart's outline black. RGBA, rows
// as the texture's.
std::vector<uint8_t> atlasPicture(const Atlas& atlas, const std::vector<uint8_t>& rgba, int size);

// Calls fn(x, y, barycentric) for every texel centre inside the triangle (uv in texels) whose
// barycentric coordinates are all >= eps: a small positive eps counts only clear interiors
// (for overlap tests), a small negative one also takes centres on the edges (for baking).
template <class Fn>
void rasterise(glm::vec2 a, glm::vec2 b, glm::vec2 c, int size, float eps, Fn&& fn) {
  const float area = (b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y);
  if (area == 0.0f) return;
  const int x0 = std::max(0, static_cast<int>(std::floor(std::min({a.x, b.x, c.x}))));
  const int x1 = std::min(size - 1, static_cast<int>(std::ceil(std::max({a.x, b.x, c.x}))));
  const int y0 = std::max(0, static_cast<int>(std::floor(std::min({a.y, b.y, c.y}))));
  const int y1 = std::min(size - 1, static_cast<int>(std::ceil(std::max({a.y, b.y, c.y}))));
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) {
      const glm::vec2 p(static_cast<float>(x) + 0.5f, static_cast<float>(y) + 0.5f);
      const float w0 = ((b.x - p.x) * (c.y - p.y) - (c.x - p.x) * (b.y - p.y)) / area;
      const float w1 = ((c.x - p.x) * (a.y - p.y) - (a.x - p.x) * (c.y - p.y)) / area;
      const float w2 = 1.0f - w0 - w1;
      if (w0 >= eps && w1 >= eps && w2 >= eps) fn(x, y, glm::vec3(w0, w1, w2));
    }
}

}  // namespace ew::bake
