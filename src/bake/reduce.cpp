#include "reduce.hpp"

#include <meshoptimizer.h>

namespace ew::bake {

void computeSmoothNormals(MeshData& m) {
  for (Vertex& v : m.vertices) v.normal = glm::vec3(0.0f);
  for (size_t i = 0; i + 2 < m.indices.size(); i += 3) {
    Vertex &a = m.vertices[m.indices[i]], &b = m.vertices[m.indices[i + 1]], &c = m.vertices[m.indices[i + 2]];
    const glm::vec3 n = glm::cross(b.position - a.position, c.position - a.position);  // |n| = 2 area
    a.normal += n;
    b.normal += n;
    c.normal += n;
  }
  for (Vertex& v : m.vertices) {
    const float l = glm::length(v.normal);
    v.normal = l > 0.0f ? v.normal / l : glm::vec3(0, 1, 0);
  }
}

Reduction reduceMesh(const MeshData& detailed, size_t targetTriangles) {
  Reduction r{};
  std::vector<uint32_t> indices(detailed.indices.size());
  const size_t n = meshopt_simplify(indices.data(), detailed.indices.data(), detailed.indices.size(),
                                    &detailed.vertices[0].position.x, detailed.vertices.size(), sizeof(Vertex),
                                    targetTriangles * 3, 0.05f, 0, &r.relativeError);
  indices.resize(n);
  // Keep only the vertices still used, in first-use order.
  std::vector<uint32_t> remap(detailed.vertices.size());
  const size_t kept = meshopt_generateVertexRemap(remap.data(), indices.data(), indices.size(), detailed.vertices.data(),
                                                  detailed.vertices.size(), sizeof(Vertex));
  r.mesh.vertices.resize(kept);
  r.mesh.indices.resize(indices.size());
  meshopt_remapVertexBuffer(r.mesh.vertices.data(), detailed.vertices.data(), detailed.vertices.size(), sizeof(Vertex), remap.data());
  meshopt_remapIndexBuffer(r.mesh.indices.data(), indices.data(), indices.size(), remap.data());
  computeSmoothNormals(r.mesh);
  return r;
}

void optimizeVertexCache(MeshData& m) {
  std::vector<uint32_t> reordered(m.indices.size());
  meshopt_optimizeVertexCache(reordered.data(), m.indices.data(), m.indices.size(), m.vertices.size());
  m.indices = std::move(reordered);
}

}  // namespace ew::bake
