// Baking from the detailed mesh onto the reduced one. For each texel the reduced mesh covers in
// its atlas, a ray starts `reach` metres out along the interpolated normal (a cage) and runs
// back in against the detailed mesh (Embree); the hit gives the detailed normal, expressed in
// the reduced mesh's tangent frame (the normal map), the hit's material (albedo), and how far
// below the reduced surface it lies, which darkens crevices and dulls their specular.
// Texels outside every chart are filled from their neighbours so mip levels do not bleed black.
#pragma once
#include <vector>

#include "mesh.hpp"
#include "sculpt.hpp"

namespace ew::bake {

struct DetailSource {
  const MeshData* mesh = nullptr;               // positions and normals
  const std::vector<int>* materials = nullptr;  // per vertex; null = materials[0] everywhere
  const std::vector<Material>* table = nullptr;
};

struct BakedMaps {
  int size = 0;
  std::vector<glm::vec3> normal;  // tangent space, unit, z up
  std::vector<glm::vec3> albedo;  // linear
  std::vector<float> specular;
  std::vector<uint8_t> covered;   // 1 where a chart is, before dilation
  size_t rays = 0, missed = 0;
  float largestDistance = 0.0f;   // |hit - reduced surface| over all hits, metres
};

BakedMaps bakeMaps(const MeshData& low, const DetailSource& detail, int size, float reach, int threads);

// Unit normal from the detailed surface and the reduced mesh's frame at the same point.
glm::vec3 toTangentSpace(glm::vec3 n, glm::vec3 normal, glm::vec4 tangent);

}  // namespace ew::bake
