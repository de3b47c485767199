// Reduction of a detailed mesh to a triangle budget with meshoptimizer's edge-collapse
// simplifier, then smooth area-weighted normals for what is left (the detail goes into the
// normal map, so the reduced mesh's own normals must be the smooth ones).
#pragma once
#include "mesh.hpp"

namespace ew::bake {

struct Reduction {
  MeshData mesh;        // compacted; normals smooth, no uv or tangents yet
  float relativeError;  // meshoptimizer's error, relative to the mesh's extent
};

Reduction reduceMesh(const MeshData& detailed, size_t targetTriangles);
// Area-weighted vertex normals from the faces.
void computeSmoothNormals(MeshData& mesh);

}  // namespace ew::bake
