#include "mesh.hpp"

#include <glm/gtc/constants.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

#include "common/bindings.h"
#include "mesh_format.hpp"

namespace ew {

namespace {
constexpr GLsizei kInstanceStride = 112;  // sizeof(InstanceTransform), src/draw_list.hpp
}

void computeTangents(MeshData& mesh) {
  const size_t n = mesh.vertices.size();
  std::vector<glm::vec3> tan(n, glm::vec3(0.0f)), bitan(n, glm::vec3(0.0f));
  for (size_t i = 0; i + 2 < mesh.indices.size(); i += 3) {
    const uint32_t ia = mesh.indices[i], ib = mesh.indices[i + 1], ic = mesh.indices[i + 2];
    const Vertex &a = mesh.vertices[ia], &b = mesh.vertices[ib], &c = mesh.vertices[ic];
    const glm::vec3 e1 = b.position - a.position, e2 = c.position - a.position;
    const glm::vec2 d1 = b.uv - a.uv, d2 = c.uv - a.uv;
    const float det = d1.x * d2.y - d2.x * d1.y;
    if (std::abs(det) < 1e-12f) continue;
    const float r = 1.0f / det;
    // Not normalised: larger triangles weigh more, which is what the area-weighted average wants.
    const glm::vec3 t = (e1 * d2.y - e2 * d1.y) * r;
    const glm::vec3 bt = (e2 * d1.x - e1 * d2.x) * r;
    for (uint32_t v : {ia, ib, ic}) {
      tan[v] += t;
      bitan[v] += bt;
    }
  }
  for (size_t v = 0; v < n; ++v) {
    Vertex& vx = mesh.vertices[v];
    const glm::vec3 nrm = vx.normal;
    glm::vec3 t = tan[v] - nrm * glm::dot(nrm, tan[v]);
    if (glm::dot(t, t) < 1e-12f) {  // no uv gradient: any direction in the tangent plane
      const glm::vec3 helper = std::abs(nrm.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
      t = glm::cross(helper, nrm);
    }
    t = glm::normalize(t);
    const float w = glm::dot(glm::cross(nrm, t), bitan[v]) < 0.0f ? -1.0f : 1.0f;
    vx.tangent = glm::vec4(t, w);
  }
}

TangentFrame tangentFrame(glm::vec3 normal, glm::vec4 tangent) {
  const glm::vec3 t = glm::vec3(tangent) - normal * glm::dot(normal, glm::vec3(tangent));
  const glm::vec3 helper = std::abs(normal.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
  TangentFrame f;
  f.n = normal;
  f.t = glm::dot(t, t) > 1e-20f ? glm::normalize(t) : glm::normalize(glm::cross(helper, normal));
  f.b = (tangent.w < 0.0f ? -1.0f : 1.0f) * glm::cross(normal, f.t);
  return f;
}

Aabb computeAabb(std::span<const Vertex> vertices) {
  if (vertices.empty()) return {};
  Aabb b{vertices[0].position, vertices[0].position};
  for (const auto& v : vertices) {
    b.min = glm::min(b.min, v.position);
    b.max = glm::max(b.max, v.position);
  }
  return b;
}

BoundingSphere computeBoundingSphere(std::span<const Vertex> vertices) {
  if (vertices.empty()) return {};
  const Aabb b = computeAabb(vertices);
  BoundingSphere s{(b.min + b.max) * 0.5f, 0.0f};
  for (const auto& v : vertices) s.radius = std::max(s.radius, glm::distance(s.center, v.position));
  return s;
}

BoundingSphere placeBounds(const BoundingSphere& b, const Aabb& box, const glm::mat4& model) {
  const glm::mat3 m(model);
  const glm::vec3 half = (box.max - box.min) * 0.5f;
  BoundingSphere placed{glm::vec3(model * glm::vec4((box.min + box.max) * 0.5f, 1.0f)), 0.0f};
  for (int i = 0; i < 8; ++i)  // every corner: the matrix may shear
    placed.radius = std::max(placed.radius, glm::length(m * (half * glm::vec3(i & 1 ? 1 : -1, i & 2 ? 1 : -1, i & 4 ? 1 : -1))));
  // The largest column length is the largest stretch only without shear (orthogonal columns).
  const float l[3] = {glm::length(m[0]), glm::length(m[1]), glm::length(m[2])};
  for (int i = 0; i < 3; ++i)
    if (std::abs(glm::dot(m[i], m[(i + 1) % 3])) > 1e-4f * l[i] * l[(i + 1) % 3]) return placed;
  const BoundingSphere scaled{glm::vec3(model * glm::vec4(b.center, 1.0f)), b.radius * std::max({l[0], l[1], l[2]})};
  return placed.radius < scaled.radius ? placed : scaled;
}

MeshData makeBox(glm::vec3 h, bool inward) {
  MeshData m;
  // Each face: outward normal, and the two in-plane axes (u, v) with u x v = normal.
  struct Face { glm::vec3 n, u, v; };
  const std::array<Face, 6> faces{{
      {{1, 0, 0}, {0, 0, -1}, {0, 1, 0}}, {{-1, 0, 0}, {0, 0, 1}, {0, 1, 0}},
      {{0, 1, 0}, {1, 0, 0}, {0, 0, -1}}, {{0, -1, 0}, {1, 0, 0}, {0, 0, 1}},
      {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}},  {{0, 0, -1}, {-1, 0, 0}, {0, 1, 0}},
  }};
  for (const Face& f0 : faces) {
    Face f = f0;
    if (inward) {  // seen from inside: flip the normal and one axis to keep u x v = n
      f.n = -f.n;
      f.u = -f.u;
    }
    const glm::vec3 extentU = glm::abs(f.u) * h, extentV = glm::abs(f.v) * h;
    const float su = glm::length(extentU), sv = glm::length(extentV);
    const glm::vec3 centre = (inward ? -f.n : f.n) * h;
    const auto base = static_cast<uint32_t>(m.vertices.size());
    for (int j = 0; j < 4; ++j) {
      const float a = (j == 1 || j == 2) ? 1.0f : -1.0f, b = (j >= 2) ? 1.0f : -1.0f;
      const glm::vec3 p = centre + f.u * (a * su) + f.v * (b * sv);
      m.vertices.push_back({p, f.n, glm::vec4(0), glm::vec2((a + 1) * su, (b + 1) * sv)});
    }
    for (uint32_t i : {0u, 1u, 2u, 0u, 2u, 3u}) m.indices.push_back(base + i);
  }
  computeTangents(m);
  return m;
}

MeshData makeSphere(float radius, int slices, int stacks) {
  MeshData m;
  for (int j = 0; j <= stacks; ++j) {
    const float v = static_cast<float>(j) / stacks, theta = v * glm::pi<float>();
    for (int i = 0; i <= slices; ++i) {
      const float u = static_cast<float>(i) / slices, phi = u * glm::two_pi<float>();
      const glm::vec3 n(std::sin(theta) * std::cos(phi), std::cos(theta), -std::sin(theta) * std::sin(phi));
      m.vertices.push_back({n * radius, n, glm::vec4(0), glm::vec2(u * 2.0f * glm::pi<float>() * radius, (1 - v) * glm::pi<float>() * radius)});
    }
  }
  const auto row = static_cast<uint32_t>(slices + 1);
  for (int j = 0; j < stacks; ++j)
    for (int i = 0; i < slices; ++i) {
      const uint32_t a = j * row + i, b = a + 1, c = a + row, d = c + 1;
      if (j != 0) m.indices.insert(m.indices.end(), {a, c, b});
      if (j != stacks - 1) m.indices.insert(m.indices.end(), {b, c, d});
    }
  computeTangents(m);
  return m;
}

GpuMesh::GpuMesh(MeshView data, std::string_view name, bool animated)
    : GpuMesh(data, name, animated, computeBoundingSphere(data.vertices), computeAabb(data.vertices)) {}

GpuMesh::GpuMesh(MeshView data, std::string_view name, bool animated, const BoundingSphere& bounds, const Aabb& box)
    : name_(name),
      vao_(gl::createVertexArray(name_ + ".VAO")),
      vertices_(gl::createBuffer(name_ + ".Vertices")),
      indices_(gl::createBuffer(name_ + ".Indices")),
      indexCount_(static_cast<GLsizei>(data.indices.size())),
      vertexCount_(data.vertices.size()),
      bounds_(bounds),
      box_(box) {
  const GLuint vao = vao_.id();
  glNamedBufferStorage(vertices_.id(), static_cast<GLsizeiptr>(data.vertices.size_bytes()), data.vertices.data(), 0);
  glNamedBufferStorage(indices_.id(), static_cast<GLsizeiptr>(data.indices.size_bytes()), data.indices.data(), 0);
  glVertexArrayVertexBuffer(vao, 0, vertices_.id(), 0, sizeof(Vertex));
  glVertexArrayElementBuffer(vao, indices_.id());
  const auto attrib = [&](GLuint loc, GLint size, GLuint offset, GLuint binding) {
    glEnableVertexArrayAttrib(vao, loc);
    glVertexArrayAttribFormat(vao, loc, size, GL_FLOAT, GL_FALSE, offset);
    glVertexArrayAttribBinding(vao, loc, binding);
  };
  attrib(ATTR_UV, 2, offsetof(Vertex, uv), 0);
  // The instance attributes: InstanceTransform (src/draw_list.hpp), one per instance.
  for (GLuint c = 0; c < 4; ++c) attrib(ATTR_INSTANCE_MODEL + c, 4, c * 16, VERTEX_BINDING_INSTANCES);
  for (GLuint c = 0; c < 3; ++c) attrib(ATTR_INSTANCE_NORMAL + c, 4, 64 + c * 16, VERTEX_BINDING_INSTANCES);
  glVertexArrayBindingDivisor(vao, VERTEX_BINDING_INSTANCES, 1);
  attrib(ATTR_HANDEDNESS, 1, offsetof(Vertex, tangent) + 12, 0);
  if (animated) {
    animatedVertices_ = gl::createBuffer(name_ + ".AnimatedVertices");
    glNamedBufferStorage(animatedVertices_.id(), static_cast<GLsizeiptr>(data.vertices.size() * sizeof(KeyVertex)), nullptr,
                         GL_DYNAMIC_STORAGE_BIT);
    glClearNamedBufferData(animatedVertices_.id(), GL_R32F, GL_RED, GL_FLOAT, nullptr);
    glVertexArrayVertexBuffer(vao, 1, animatedVertices_.id(), 0, sizeof(KeyVertex));
    attrib(ATTR_POSITION, 3, offsetof(KeyVertex, position), 1);
    attrib(ATTR_NORMAL, 3, offsetof(KeyVertex, normal), 1);
    attrib(ATTR_TANGENT, 3, offsetof(KeyVertex, tangent), 1);
  } else {
    attrib(ATTR_POSITION, 3, offsetof(Vertex, position), 0);
    attrib(ATTR_NORMAL, 3, offsetof(Vertex, normal), 0);
    attrib(ATTR_TANGENT, 3, offsetof(Vertex, tangent), 0);
  }
}

void GpuMesh::drawInstanced(GLuint instances, size_t offset, uint32_t count) const {
  glVertexArrayVertexBuffer(vao_.id(), VERTEX_BINDING_INSTANCES, instances, static_cast<GLintptr>(offset), kInstanceStride);
  glBindVertexArray(vao_.id());
  glDrawElementsInstanced(GL_TRIANGLES, indexCount_, GL_UNSIGNED_INT, nullptr, static_cast<GLsizei>(count));
}

void GpuMesh::update(std::span<const KeyVertex> v) const {
  if (!animatedVertices_ || v.size() != vertexCount_) throw std::logic_error("mesh '" + name_ + "': no animated stream of that size");
  glNamedBufferSubData(animatedVertices_.id(), 0, static_cast<GLsizeiptr>(v.size_bytes()), v.data());
}

}  // namespace ew
