// Baked maps to block-compressed DDS with full mip chains (libsquish): DXT5_NM for normal maps
// (x in alpha, y in green, red 1 and blue 0 so the colour block spends its precision on y),
// DXT1 for albedo (sRGB-encoded) and specular (linear grey). Mips are 2x2 means; normals are
// renormalised at each level.
#pragma once
#include <vector>

#include <glm/vec3.hpp>

#include "dds.hpp"

namespace ew::bake {

// DXT5_NM keeps x and y only; the shader rebuilds z >= 0, so a normal with z < 0 comes back
// mirrored in the tangent plane. `mirrored`, when given, receives how many level-0 texels had it.
DdsImage compressNormalMap(const std::vector<glm::vec3>& normals, int size, int threads, size_t* mirrored = nullptr);
DdsImage compressColour(const std::vector<glm::vec3>& linear, int size, bool srgb, int threads);
DdsImage compressGrey(const std::vector<float>& values, int size, int threads);
// Height for parallax mapping: DXT5 with the height in alpha (8-bit interpolated, far finer
// than DXT1's colour endpoints) and as grey in rgb so it reads in any viewer.
DdsImage compressHeight(const std::vector<float>& values, int size, int threads);

// Decodes one mip level back to RGBA8 (for tests and the fidelity figures).
std::vector<uint8_t> decompressLevel(const DdsImage& image, int level);
// The tangent-space normal a DXT5_NM texel holds: x from alpha, y from green and
// z = sqrt(max(1 - x^2 - y^2, 0)), as decodeNormalMap in shaders/common/normal_map.glsl rebuilds
// it (which then scales x and y by the material's normal scale and renormalises: at scale 1 that
// changes only a texel whose x and y overshoot the unit circle).
glm::vec3 decodeNormal(const uint8_t* rgba);

}  // namespace ew::bake
