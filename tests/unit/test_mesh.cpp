#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

#include <random>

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

void expectNear(glm::vec3 a, glm::vec3 b, const char* what) {
  EXPECT_NEAR(glm::distance(a, b), 0.0f, 1e-6f) << what << ": (" << a.x << ", " << a.y << ", " << a.z << ") vs (" << b.x << ", "
                                                 << b.y << ", " << b.z << ")";
}

TEST(Tangents, FrameFromAnInterpolatedTangent) {
  // Known frames: the tangent's part along the normal and its length go; w gives only a sign.
  TangentFrame f = tangentFrame({0, 0, 1}, {2, 0, 0.5f, 0.3f});
  expectNear(f.t, {1, 0, 0}, "t");
  expectNear(f.b, {0, 1, 0}, "b");
  expectNear(f.n, {0, 0, 1}, "n");
  f = tangentFrame({0, 1, 0}, {1, 0, 0, -0.2f});
  expectNear(f.t, {1, 0, 0}, "t");
  expectNear(f.b, {0, 0, 1}, "b (w < 0)");
  f = tangentFrame({0, 1, 0}, {1, 0, 0, 1});
  expectNear(f.b, {0, 0, -1}, "b (w > 0)");
  expectNear(tangentFrame({0, 1, 0}, {1, 0, 0, 0}).b, {0, 0, -1}, "b (w = 0, as the shader: not < 0)");
  // No tangent, or one along the normal: cross(+y, N) while |N.y| < 0.9, else cross(+x, N).
  expectNear(tangentFrame({0, 0, 1}, {0, 0, 3, 1}).t, {1, 0, 0}, "t along N");
  expectNear(tangentFrame({0, 0.8f, 0.6f}, glm::vec4(0)).t, {1, 0, 0}, "no t, N.y 0.8");
  expectNear(tangentFrame({0, 0.96f, 0.28f}, glm::vec4(0)).t, {0, -0.28f, 0.96f}, "no t, N.y 0.96");
  expectNear(tangentFrame({0, -1, 0}, glm::vec4(0, 0, 0, -1)).t, {0, 0, -1}, "no t, N -y");
  expectNear(tangentFrame({0, -1, 0}, glm::vec4(0, 0, 0, -1)).b, {-1, 0, 0}, "no t, N -y, w < 0");

  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f), handedness(0.01f, 1.0f);
  for (int i = 0; i < 1000; ++i) {
    const glm::vec3 n = glm::normalize(glm::vec3(u(rng), u(rng), u(rng)));
    // Every fourth: no tangent at all.
    const glm::vec3 t = i % 4 == 1 ? glm::vec3(0) : glm::vec3(u(rng), u(rng), u(rng));
    const float w = handedness(rng);  // interpolated: any size
    const TangentFrame up = tangentFrame(n, glm::vec4(t, w)), down = tangentFrame(n, glm::vec4(t, -w));
    for (const TangentFrame& f : {up, down}) {
      EXPECT_NEAR(glm::length(f.t), 1.0f, 1e-5f);
      EXPECT_NEAR(glm::length(f.b), 1.0f, 1e-5f);
      EXPECT_NEAR(glm::dot(f.t, f.n), 0.0f, 1e-5f);
      EXPECT_NEAR(glm::dot(f.b, f.n), 0.0f, 1e-5f);
      EXPECT_NEAR(glm::dot(f.t, f.b), 0.0f, 1e-5f);
      EXPECT_EQ(f.n, n);
    }
    EXPECT_NEAR(glm::dot(glm::cross(up.t, up.b), n), 1.0f, 1e-5f) << "right-handed for w > 0";
    EXPECT_EQ(down.t, up.t);
    EXPECT_EQ(down.b, -up.b) << "w < 0 flips b alone";
    if (i % 4 == 1)  // cross(helper, n): square to the helper axis
      EXPECT_NEAR(glm::dot(up.t, std::abs(n.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0)), 0.0f, 1e-5f);
    else  // along the tangent's part square to n
      EXPECT_NEAR(glm::dot(up.t, glm::normalize(t - n * glm::dot(n, t))), 1.0f, 1e-5f);
  }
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
