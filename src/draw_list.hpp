// Instances grouped for drawing: every item that shares a mesh and a material joins one batch,
// drawn with one instanced call whose per-instance transforms are vertex attributes with a divisor
// (shaders/common/instances.glsl). The four Anubis statues are one call, the dragons another.
// Culling, when asked for, leaves out the items whose bounding sphere lies outside the frustum.
#pragma once
#include <functional>
#include <span>
#include <vector>

#include "culling.hpp"
#include "gl/gl.hpp"
#include "scene.hpp"

namespace ew {

// One instance's attributes (shaders/common/instances.glsl).
struct InstanceTransform {
  glm::mat4 model;
  glm::vec4 normal[3];  // columns of the model's inverse transpose; normal[0].w: the sign of its determinant
};
static_assert(sizeof(InstanceTransform) == 112);
InstanceTransform instanceTransform(const glm::mat4& model);

struct Batch {
  const GpuMesh* mesh = nullptr;
  const Material* material = nullptr;
  uint32_t first = 0, count = 0;  // into DrawList::instances
};

struct DrawList {
  std::vector<Batch> batches;  // in the order their first item appears
  std::vector<InstanceTransform> instances;
  size_t culled = 0;  // items left out by the frustum
  size_t drawn() const { return instances.size(); }
};

// The items in the order to draw them seen from `eye`: by the far side of their bounding sphere
// (distance to its centre plus its radius), nearest first, ties in their given order. Nearer
// surfaces then fill the depth buffer before what they hide is shaded, and whatever encloses the
// eye (a room's shell, the costliest per pixel in the museum) comes last, after everything in it.
std::vector<DrawItem> nearestFirst(std::span<const DrawItem> items, glm::vec3 eye);

// The items `keep` accepts (all when empty), less those outside `frustum` (none culled when null).
DrawList buildDrawList(std::span<const DrawItem> items, const Frustum* frustum,
                       const std::function<bool(const DrawItem&)>& keep = {});

// A buffer of InstanceTransforms, grown as needed, that a pass fills once a frame and draws
// every batch from (GpuMesh::drawInstanced with the batch's offset).
class InstanceBuffer {
public:
  explicit InstanceBuffer(std::string_view label) : buffer_(gl::createBuffer(label)) {}
  void upload(std::span<const InstanceTransform> instances);
  void draw(const Batch& batch) const { batch.mesh->drawInstanced(buffer_.id(), batch.first * sizeof(InstanceTransform), batch.count); }

private:
  gl::Buffer buffer_;
  size_t capacity_ = 0;
};

}  // namespace ew
