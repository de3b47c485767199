// One Embree scene over a triangle mesh, for the bake and the fidelity check: the first hit
// along a ray, as triangle and barycentrics.
#pragma once
#include <embree3/rtcore.h>

#include "mesh.hpp"

namespace ew::bake {

struct RayHit {
  uint32_t triangle = 0;
  float u = 0, v = 0;  // barycentrics of the triangle's second and third corners
  float t = 0;         // distance along the (unit) direction
};

class RayScene {
public:
  explicit RayScene(const MeshData& mesh);
  ~RayScene();
  RayScene(const RayScene&) = delete;
  RayScene& operator=(const RayScene&) = delete;
  // The first hit with minDistance <= t <= maxDistance. Safe to call from several threads at once.
  bool cast(glm::vec3 origin, glm::vec3 direction, float maxDistance, RayHit& hit, float minDistance = 0.0f) const;

private:
  RTCDevice device_ = nullptr;
  RTCScene scene_ = nullptr;
};

}  // namespace ew::bake
