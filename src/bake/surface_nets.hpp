// Meshes a sculpt's zero set with surface nets (the simplest dual contouring): one vertex per
// grid cell the surface crosses, placed at the mean of the edge crossings and then projected onto
// the surface along the gradient, and one quad per crossed grid edge joining the four cells
// around it. The grid is visited in blocks; blocks the surface cannot reach are skipped, so the
// cost follows the surface area, not the volume. Deterministic: blocks are meshed in parallel
// but merged in a fixed order.
#pragma once
#include <cstdint>
#include <vector>

#include "mesh.hpp"
#include "sculpt.hpp"

namespace ew::bake {

struct DetailedMesh {
  MeshData mesh;               // normals from the SDF gradient; no uv yet
  std::vector<int> materials;  // per vertex
};

DetailedMesh meshSculpt(const Sculpt& sculpt, int threads);

}  // namespace ew::bake
