// Instances grouped for drawing: every item that shares a mesh and a material joins one batch,
// drawn with one instanced call whose per-instance transforms come from a shader storage buffer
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

// std430 layout of instances.glsl's Instance.
struct InstanceTransform {
  glm::mat4 model;
  glm::mat4 normal;  // upper 3x3: inverse transpose of the model's; [3][3]: the sign of its determinant
};
static_assert(sizeof(InstanceTransform) == 128);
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

// The items `keep` accepts (all when empty), less those outside `frustum` (none culled when null).
DrawList buildDrawList(std::span<const DrawItem> items, const Frustum* frustum,
                       const std::function<bool(const DrawItem&)>& keep = {});

// A shader storage buffer of InstanceTransforms, grown as needed, bound at SSBO_INSTANCES.
class InstanceBuffer {
public:
  explicit InstanceBuffer(std::string_view label) : buffer_(gl::createBuffer(label)) {}
  void upload(std::span<const InstanceTransform> instances);
  void bind() const;

private:
  gl::Buffer buffer_;
  size_t capacity_ = 0;
};

}  // namespace ew
