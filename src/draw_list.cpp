#include "draw_list.hpp"

#include <algorithm>
#include <map>

#include "common/bindings.h"

namespace ew {

InstanceTransform instanceTransform(const glm::mat4& model) {
  const glm::mat3 m(model);
  const glm::mat3 n = glm::transpose(glm::inverse(m));
  const float mirror = glm::determinant(m) < 0.0f ? -1.0f : 1.0f;  // a mirror flips the bitangent
  return {model, {glm::vec4(n[0], mirror), glm::vec4(n[1], 0.0f), glm::vec4(n[2], 0.0f)}};
}

std::vector<DrawItem> nearestFirst(std::span<const DrawItem> items, glm::vec3 eye) {
  std::vector<std::pair<float, size_t>> order(items.size());
  for (size_t i = 0; i < items.size(); ++i) {
    const BoundingSphere b = worldBounds(items[i]);
    order[i] = {glm::distance(b.center, eye) + b.radius, i};
  }
  std::stable_sort(order.begin(), order.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<DrawItem> out;
  out.reserve(items.size());
  for (const auto& [key, i] : order) out.push_back(items[i]);
  return out;
}

DrawList buildDrawList(std::span<const DrawItem> items, const Frustum* frustum, const std::function<bool(const DrawItem&)>& keep) {
  DrawList list;
  std::map<std::pair<const GpuMesh*, const Material*>, size_t> batchOf;
  std::vector<std::vector<const DrawItem*>> members;
  for (const DrawItem& item : items) {
    if (keep && !keep(item)) continue;
    if (frustum && !intersects(*frustum, worldBounds(item))) {
      ++list.culled;
      continue;
    }
    const auto [it, fresh] = batchOf.try_emplace({item.mesh, item.material}, list.batches.size());
    if (fresh) {
      list.batches.push_back({item.mesh, item.material, 0, 0});
      members.emplace_back();
    }
    members[it->second].push_back(&item);
  }
  for (size_t b = 0; b < list.batches.size(); ++b) {
    list.batches[b].first = static_cast<uint32_t>(list.instances.size());
    list.batches[b].count = static_cast<uint32_t>(members[b].size());
    for (const DrawItem* item : members[b]) list.instances.push_back(instanceTransform(item->model));
  }
  return list;
}

void InstanceBuffer::upload(std::span<const InstanceTransform> instances) {
  const size_t bytes = std::max<size_t>(instances.size_bytes(), sizeof(InstanceTransform));
  if (bytes > capacity_) {
    capacity_ = bytes * 2;
    glNamedBufferData(buffer_.id(), static_cast<GLsizeiptr>(capacity_), nullptr, GL_DYNAMIC_DRAW);
  }
  if (!instances.empty()) glNamedBufferSubData(buffer_.id(), 0, static_cast<GLsizeiptr>(instances.size_bytes()), instances.data());
}

}  // namespace ew
