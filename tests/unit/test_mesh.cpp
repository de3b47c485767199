#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

#include "mesh.hpp"

namespace ew {
namespace {

void expectTangentFrame(const MeshData& m) {
  for (const Vertex& v : m.vertices) {
    const glm::vec3 t(v.tangent);
    EXPECT_NEAR(glm::length(t), 1.0f, 1e-4f);
    EXPECT_NEAR(glm::dot(t, v.normal), 0.0f, 1e-4f);
    EXPECT_TRUE(v.tangent.w == 1.0f || v.tangent.w == -1.0f);
  }
}

TEST(Tangents, FollowUOnEveryBoxFace) {
  for (bool inward : {false, true}) {
    MeshData box = makeBox({1.0f, 2.0f, 3.0f}, inward);
    ASSERT_EQ(box.vertices.size(), 24u);
    ASSERT_EQ(box.indices.size(), 36u);
    expectTangentFrame(box);
    for (size_t i = 0; i < box.indices.size(); i += 3) {
      const Vertex &a = box.vertices[box.indices[i]], &b = box.vertices[box.indices[i + 1]],
                   &c = box.vertices[box.indices[i + 2]];
      // Triangles wind counter-clockwise around their normal.
      EXPECT_GT(glm::dot(glm::cross(b.position - a.position, c.position - a.position), a.normal), 0.0f);
      // dP/du, solved from the triangle, is the tangent; dP/dv is the bitangent.
      const glm::vec3 e1 = b.position - a.position, e2 = c.position - a.position;
      const glm::vec2 d1 = b.uv - a.uv, d2 = c.uv - a.uv;
      const float r = 1.0f / (d1.x * d2.y - d2.x * d1.y);
      const glm::vec3 dPdu = glm::normalize((e1 * d2.y - e2 * d1.y) * r);
      const glm::vec3 dPdv = glm::normalize((e2 * d1.x - e1 * d2.x) * r);
      EXPECT_NEAR(glm::dot(glm::vec3(a.tangent), dPdu), 1.0f, 1e-5f);
      EXPECT_NEAR(glm::dot(a.tangent.w * glm::cross(a.normal, glm::vec3(a.tangent)), dPdv), 1.0f, 1e-5f);
    }
    // uv is in metres: the 2 m x 6 m face spans exactly that.
    float maxU = 0, maxV = 0;
    for (const Vertex& v : box.vertices) {
      maxU = std::max(maxU, v.uv.x);
      maxV = std::max(maxV, v.uv.y);
    }
    EXPECT_FLOAT_EQ(std::max(maxU, maxV), 6.0f);
  }
}

TEST(Tangents, SphereFrameIsOrthonormal) {
  const MeshData s = makeSphere(2.0f, 16, 8);
  expectTangentFrame(s);
  for (const Vertex& v : s.vertices) EXPECT_NEAR(glm::length(v.position), 2.0f, 1e-5f);
  for (uint32_t i : s.indices) EXPECT_LT(i, s.vertices.size());
}

TEST(Tangents, DegenerateUvStillGivesAFrame) {
  MeshData m;
  m.vertices = {{{0, 0, 0}, {0, 0, 1}, {}, {0, 0}}, {{1, 0, 0}, {0, 0, 1}, {}, {0, 0}}, {{0, 1, 0}, {0, 0, 1}, {}, {0, 0}}};
  m.indices = {0, 1, 2};
  computeTangents(m);
  expectTangentFrame(m);
}

TEST(BoundingSphere, HoldsEveryVertex) {
  MeshData box = makeBox({1.0f, 2.0f, 3.0f});
  const BoundingSphere s = computeBoundingSphere(box.vertices);
  for (const Vertex& v : box.vertices) EXPECT_LE(glm::distance(v.position, s.center), s.radius + 1e-5f);
  EXPECT_NEAR(s.radius, std::sqrt(1.0f + 4.0f + 9.0f), 1e-5f);
}

}  // namespace
}  // namespace ew

namespace ew {
namespace {

// The placed sphere holds every placed vertex, whatever the matrix (uniform or stretched scale,
// rotation, shear), and takes the tighter of its two candidates.
TEST(BoundingSphere, PlacedByAnyMatrixHoldsTheMesh) {
  for (const MeshData& mesh : {makeBox({0.5f, 0.5f, 0.5f}), makeSphere(0.5f, 24, 12)}) {
    const BoundingSphere local = computeBoundingSphere(mesh.vertices);
    const Aabb box = computeAabb(mesh.vertices);
    glm::mat4 shear(1.0f);
    shear[1][0] = 0.7f;  // x += 0.7 y
    const glm::mat4 rotate = glm::rotate(glm::mat4(1.0f), 0.6f, glm::normalize(glm::vec3(1, 2, 3)));
    for (const glm::mat4& model : {glm::scale(glm::mat4(1.0f), glm::vec3(0.6f, 3.0f, 0.6f)),
                                   glm::translate(rotate, glm::vec3(1, 2, 3)) * glm::scale(glm::mat4(1.0f), glm::vec3(2.0f)),
                                   rotate * shear}) {
      const BoundingSphere s = placeBounds(local, box, model);
      for (const Vertex& v : mesh.vertices)
        EXPECT_LE(glm::distance(glm::vec3(model * glm::vec4(v.position, 1.0f)), s.center), s.radius * (1 + 1e-5f));
    }
  }
  // The pillar: a unit cube scaled 0.6 x 3 x 0.6 gets its box's circumsphere, half its diagonal.
  const MeshData cube = makeBox({0.5f, 0.5f, 0.5f});
  const BoundingSphere pillar = placeBounds(computeBoundingSphere(cube.vertices), computeAabb(cube.vertices),
                                            glm::scale(glm::mat4(1.0f), glm::vec3(0.6f, 3.0f, 0.6f)));
  EXPECT_NEAR(pillar.radius, 0.5f * std::sqrt(0.36f + 9.0f + 0.36f), 1e-5f);
  // A sphere scaled uniformly keeps its own radius, not its box's corner.
  const MeshData ball = makeSphere(0.5f, 24, 12);
  EXPECT_NEAR(placeBounds(computeBoundingSphere(ball.vertices), computeAabb(ball.vertices), glm::scale(glm::mat4(1.0f), glm::vec3(2.0f))).radius,
              1.0f, 1e-4f);
}

}  // namespace
}  // namespace ew
