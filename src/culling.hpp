// View-frustum culling with one bounding sphere per instance. The six planes come straight from
// the view-projection matrix (Gribb and Hartmann): a point p is inside when every
// dot(plane.xyz, p) + plane.w >= 0, and a sphere is culled when it lies wholly behind one plane.
// That test is conservative (a sphere near a frustum corner may pass though it misses), never
// the other way.
#pragma once
#include <array>

#include <glm/glm.hpp>

#include "shading.hpp"

namespace ew {

struct Frustum {
  std::array<glm::vec4, 6> planes;  // left, right, bottom, top, near, far; xyz unit, pointing in
};

// For GL clip space (-w <= x, y, z <= w).
Frustum frustumFromMatrix(const glm::mat4& viewProj);
bool intersects(const Frustum& f, const BoundingSphere& s);

}  // namespace ew
