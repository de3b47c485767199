// Mesh data on the CPU (vertices with tangents, indices, bounding sphere), the shapes of the test
// scene, and the GPU copy a pass draws. computeTangents is the one tangent function: the asset
// baker and the renderer both use it. tangentFrame is the geometry pass's frame in C++, the one the
// bake encodes and checks its normal maps in.
#pragma once
#include <glm/glm.hpp>

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "gl/gl.hpp"
#include "shading.hpp"

namespace ew {

struct Vertex {
  glm::vec3 position;
  glm::vec3 normal;
  glm::vec4 tangent;  // xyz along +u, w = handedness: bitangent = w * cross(normal, tangent)
  glm::vec2 uv;
};
static_assert(sizeof(Vertex) == 48, "the vertex layout is part of the binary mesh format");

struct MeshData {
  std::vector<Vertex> vertices;
  std::vector<uint32_t> indices;  // triangles, counter-clockwise seen from the front
};

// A mesh's vertices and indices where they lie: in a MeshData, or in a mapped .ewmesh.
struct MeshView {
  std::span<const Vertex> vertices;
  std::span<const uint32_t> indices;
  MeshView() = default;
  MeshView(std::span<const Vertex> v, std::span<const uint32_t> i) : vertices(v), indices(i) {}
  MeshView(const MeshData& m) : vertices(m.vertices), indices(m.indices) {}  // NOLINT: implicit on purpose
};

// Per-vertex tangents from the uv layout (Lengyel): accumulated over the triangles, made
// orthogonal to the normal, handedness in w. Vertices without a usable uv gradient get any
// unit vector orthogonal to the normal.
void computeTangents(MeshData& mesh);
// The geometry pass's tangent frame (shaders/gbuffer/gbuffer.frag) at a point, for the CPU code
// that must read or write normal maps exactly as the shader does. `normal` must be unit (the
// shader's surfaceNormal comes first). t is the interpolated tangent made orthogonal to n, or,
// where it has no such part, normalize(cross(|n.y| < 0.9 ? +y : +x, n)); b = sign(w) * cross(n, t),
// so the frame stays orthonormal whatever interpolation did to the length of xyz and to w.
struct TangentFrame {
  glm::vec3 t, b, n;
};
TangentFrame tangentFrame(glm::vec3 normal, glm::vec4 tangent);
BoundingSphere computeBoundingSphere(std::span<const Vertex> vertices);
Aabb computeAabb(std::span<const Vertex> vertices);
// A sphere holding a mesh (its own sphere and box given) placed by `model`: the smaller of the
// mesh's sphere scaled by the largest axis (tight for uniform scale) and the placed box's
// circumsphere (tight for a stretched one: a pillar is a cube scaled 0.6 x 3 x 0.6).
BoundingSphere placeBounds(const BoundingSphere& sphere, const Aabb& box, const glm::mat4& model);

// An axis-aligned box centred on the origin; `inward` turns the faces to the inside (a room).
// uv is in metres on each face, so materials tile at the same scale everywhere.
MeshData makeBox(glm::vec3 halfExtent, bool inward = false);
MeshData makeSphere(float radius, int slices, int stacks);

struct KeyVertex;

// A mesh in GPU buffers, each filled by one call from the data where it lies (a mapped .ewmesh's
// sections go up as they are). An animated one streams position, normal and tangent from a
// second, dynamic buffer (KeyVertex[]), and keeps uv and handedness in the static one; that
// stream is zero (nothing drawn) until update() writes a pose, as Scene::animate does before
// every frame.
class GpuMesh {
public:
  GpuMesh(MeshView data, std::string_view name, bool animated = false);
  // Bounds to use instead of the vertices' own: an animated mesh's must hold every pose.
  GpuMesh(MeshView data, std::string_view name, bool animated, const BoundingSphere& bounds, const Aabb& box);
  // Draws `count` instances whose InstanceTransforms lie at `offset` in `instances`.
  void drawInstanced(GLuint instances, size_t offset, uint32_t count) const;
  // The animated stream: vertexCount() vertices.
  void update(std::span<const KeyVertex> vertices) const;
  const BoundingSphere& bounds() const { return bounds_; }
  const Aabb& box() const { return box_; }
  GLsizei indexCount() const { return indexCount_; }
  size_t vertexCount() const { return vertexCount_; }
  bool animated() const { return static_cast<bool>(animatedVertices_); }
  const std::string& name() const { return name_; }

private:
  std::string name_;
  gl::VertexArray vao_;
  gl::Buffer vertices_, indices_, animatedVertices_;
  GLsizei indexCount_ = 0;
  size_t vertexCount_ = 0;
  BoundingSphere bounds_;
  Aabb box_;
};

}  // namespace ew
