// A UV atlas for a reduced mesh, so each statue gets its own normal, albedo and specular maps.
// Charts grow over neighbouring triangles while their smooth normals stay within 45 degrees of
// the chart's mean normal, and are projected onto the plane of their area-weighted mean normal,
// u along the principal axis of their points. A triangle the projection turns over leaves its
// chart for a chart of its own; so does one that covers a texel centre another triangle of its
// chart covers where the chart was packed (a fold or an overlap), and the charts are packed
// again until none does. Packing is a skyline, longest chart first, each upright or a quarter
// turn round, wherever its top ends lowest, with gutters between charts so mip levels do not
// bleed, at one texel density for the whole mesh (the largest that fits, found by bisection).
// Seams duplicate vertices and the tangents are recomputed for the new uv; nothing else changes.
#pragma once
#include <algorithm>
#include <cmath>
#include <vector>

#include "mesh.hpp"

namespace ew::bake {

struct Atlas {
  MeshData mesh;      // uv in [0, 1]; vertices split along chart seams
  std::vector<int> chartOfTriangle;
  int charts = 0, grownCharts = 0;  // after and before taking out the triangles that turn over or fold
  float texelsPerMetre = 0.0f;
};

// `size` texels square; `gutter` texels kept clear around every chart.
Atlas buildAtlas(const MeshData& mesh, int size, int gutter);

struct AtlasCheck {
  size_t coveredTexels = 0, overlappingTexels = 0;
  size_t gutterViolations = 0;  // texels within the gutter of two different charts
  float utilisation = 0.0f;     // covered / all texels
};

// Rasterises every triangle at texel centres: no texel may be covered twice, and no texel may
// lie within `gutter` texels of two charts.
AtlasCheck checkAtlas(const Atlas& atlas, int size, int gutter);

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
