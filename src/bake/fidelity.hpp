// How much of the detailed surface the normal map brings back: from one camera, Embree casts a
// ray per pixel against the detailed mesh and against the reduced mesh; the reduced mesh's
// normal is taken twice, plain (interpolated) and with the baked map (decoded from the DXT5_NM
// DDS, bilinear, through the tangent frame). The figures are the mean angles to the detailed
// normal over the pixels where both meshes are hit; the image shows the three side by side.
#pragma once
#include <vector>

#include "dds.hpp"
#include "mesh.hpp"

namespace ew::bake {

struct Fidelity {
  double meanAngleWithMap = 0, meanAngleWithoutMap = 0;  // degrees
  size_t pixels = 0;
  int width = 0, height = 0;
  std::vector<uint8_t> rgba;  // detailed | reduced + map | reduced, normals as colours
};

Fidelity measureFidelity(const MeshData& detailed, const MeshData& reduced, const DdsImage& normalMap, int size);

}  // namespace ew::bake
