#include "culling.hpp"

namespace ew {

Frustum frustumFromMatrix(const glm::mat4& m) {
  // Rows of the matrix (GLM stores columns): clip = M p, and -w <= x is row3 + row0 >= 0, ...
  const glm::vec4 r0(m[0][0], m[1][0], m[2][0], m[3][0]), r1(m[0][1], m[1][1], m[2][1], m[3][1]),
      r2(m[0][2], m[1][2], m[2][2], m[3][2]), r3(m[0][3], m[1][3], m[2][3], m[3][3]);
  Frustum f{{r3 + r0, r3 - r0, r3 + r1, r3 - r1, r3 + r2, r3 - r2}};
  for (glm::vec4& p : f.planes) p /= glm::length(glm::vec3(p));
  return f;
}

bool intersects(const Frustum& f, const BoundingSphere& s) {
  for (const glm::vec4& p : f.planes)
    if (glm::dot(glm::vec3(p), s.center) + p.w < -s.radius) return false;
  return true;
}

}  // namespace ew
