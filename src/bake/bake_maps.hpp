// Baking from the detailed mesh onto the reduced one. For each texel the reduced mesh covers in
// its atlas, the bake takes the detailed surface nearest to the texel's point along the
// interpolated normal, on either side within `reach`, among the triangles that face the same
// way as that normal: a ray runs in from a cage `reach` out and passes over the hits that face
// away (the inside of another part the cage pokes into, the back of a thin one). Taking the
// first hit from the cage instead took thousands of texels per model from surfaces facing
// away, some right at the cage. Texels with no facing surface within reach are filled from their neighbours like
// the gutters; searching farther for them finds surfaces spread evenly out to four times the
// reach, where no other hit lies, so those are not taken. The hit gives the detailed normal,
// expressed in the reduced mesh's tangent frame (the normal map), the hit's material (albedo),
// and how far below the reduced surface it lies, which darkens crevices and dulls their specular.
// Texels outside every chart are filled from their neighbours so mip levels do not bleed black.
#pragma once
#include <string>
#include <vector>

#include "mesh.hpp"
#include "sculpt.hpp"
#include "spread.hpp"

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
  // Per texel: the hit's signed distance from the reduced surface along its normal (metres,
  // + outside); NaN outside the charts and where no detailed surface was found.
  std::vector<float> offset;
  size_t rays = 0;            // covered texels, one search each
  size_t missed = 0;          // no facing detailed surface within reach: filled from neighbouring texels
  size_t missedUnfilled = 0;  // of those, no hit within the 16 fill rings: the reduced normal, material 0
  size_t atLimit = 0;         // hits at least kAtLimit * reach away: a sign the search is too short
  size_t beyondHalfReach = 0; // hits more than reach / 2 away
  size_t below = 0;           // hits below the reduced surface
  size_t mirrored = 0;        // chart texels whose normal has z < 0 (DXT5_NM brings them back mirrored)
  Spread distance;            // |offset| over all hits, metres
};

// Hits at least this share of the reach away count as at the limit.
inline constexpr float kAtLimit = 0.99f;

BakedMaps bakeMaps(const MeshData& low, const DetailSource& detail, int size, float reach, int threads);

// The scale a model's specular map is stored at (the map holds intensity / scale): DXT1 holds
// 0..1, and a polished metal's lobe peaks well above 1 (its recipe gives F0 (n + 8) / 8). The
// largest of the materials' specular, at least 1, so a model without such a material keeps its
// map as it was. A specular outside 0..kMaxSpecular is an error naming `where` and the material.
float specularScale(const std::vector<Material>& table, const std::string& where);

// Unit normal from the detailed surface and the reduced mesh's frame at the same point, in the
// frame the geometry pass decodes it with (shaders/gbuffer/gbuffer.frag).
glm::vec3 toTangentSpace(glm::vec3 n, glm::vec3 normal, glm::vec4 tangent);

}  // namespace ew::bake
