// How much of the detailed surface the normal map brings back, seen from seven directions
// around the model (a ring of six, every 60 degrees at 20 degrees up, and one from above), each
// an orthographic square of pixels fitted round the model's outline: Embree casts a ray per
// pixel against the detailed mesh and against the reduced mesh; the reduced mesh's normal is
// taken twice, plain (interpolated) and with the baked map (decoded from the DXT5_NM DDS,
// bilinear, through the tangent frame). The figures, per view and over all views, are the
// angles to the detailed normal (mean, median, p95, max) over the pixels where both meshes are
// hit, and the silhouette mismatches: pixels where only one of the two is hit. The image has a
// row per view: detailed | reduced + map | reduced.
#pragma once
#include <vector>

#include "dds.hpp"
#include "mesh.hpp"
#include "spread.hpp"

namespace ew::bake {

struct ViewFidelity {
  glm::vec3 direction{0};         // from the model's centre towards the eye; 0 for all views together
  Spread withMap, withoutMap;     // degrees, over the pixels where both meshes are hit (their count)
  size_t onlyDetailed = 0;        // the ray hits the detailed mesh and misses the reduced one
  size_t onlyReduced = 0;         // and the other way round
};

struct Fidelity {
  std::vector<ViewFidelity> views;
  ViewFidelity overall;
  int width = 0, height = 0;
  std::vector<uint8_t> rgba;  // a row of three panels per view, normals as colours
};

// The seven view directions (unit, from the centre towards the eye): the ring from the front
// (+z) round through +x, then the one from above.
std::vector<glm::vec3> fidelityViews();

// `size`: pixels along each side of a view's panel. The figures do not depend on `threads`.
Fidelity measureFidelity(const MeshData& detailed, const MeshData& reduced, const DdsImage& normalMap, int size, int threads);

}  // namespace ew::bake
