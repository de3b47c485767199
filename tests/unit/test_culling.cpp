// Frustum planes from a view-projection matrix, and the sphere test: spheres wholly outside a
// plane are culled, everything else is kept (conservative at the corners, never the other way).
// And the per-instance attributes the culled draw list hands the shaders (draw_list.hpp).
#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

#include <random>

#include "culling.hpp"
#include "draw_list.hpp"
#include "scene.hpp"

namespace ew {
namespace {

const glm::mat4 kView = glm::lookAt(glm::vec3(0, 0, 5), glm::vec3(0), glm::vec3(0, 1, 0));
const glm::mat4 kProj = glm::perspective(glm::radians(60.0f), 1.0f, 0.5f, 50.0f);

TEST(Culling, PlanesAreUnitAndPointInwards) {
  const Frustum f = frustumFromMatrix(kProj * kView);
  for (const glm::vec4& p : f.planes) {
    EXPECT_NEAR(glm::length(glm::vec3(p)), 1.0f, 1e-6f);
    EXPECT_GT(glm::dot(glm::vec3(p), glm::vec3(0, 0, 0)) + p.w, 0.0f) << "the target is inside every plane";
  }
  // The near plane 0.5 in front of the eye, the far plane 50.
  EXPECT_NEAR(glm::dot(glm::vec3(f.planes[4]), glm::vec3(0, 0, 4.5f)) + f.planes[4].w, 0.0f, 1e-4f);
  EXPECT_NEAR(glm::dot(glm::vec3(f.planes[5]), glm::vec3(0, 0, -45.0f)) + f.planes[5].w, 0.0f, 1e-3f);
}

TEST(Culling, SpheresInsideOutsideAndTouching) {
  const Frustum f = frustumFromMatrix(kProj * kView);
  EXPECT_TRUE(intersects(f, {{0, 0, 0}, 0.1f}));
  EXPECT_FALSE(intersects(f, {{0, 0, 8}, 1.0f})) << "behind the eye";
  EXPECT_FALSE(intersects(f, {{0, 0, -60}, 5.0f})) << "beyond the far plane";
  EXPECT_TRUE(intersects(f, {{0, 0, -60}, 15.1f})) << "reaching back over the far plane";
  // The left plane at distance 5 from the eye passes x = -5 tan 30 = -2.887; a sphere whose
  // surface just reaches over it stays, one just short of it goes.
  const float edge = -5.0f * std::tan(glm::radians(30.0f)), r = 0.5f;
  const float d = r / std::cos(glm::radians(30.0f));  // centre-to-plane distance along x
  EXPECT_TRUE(intersects(f, {{edge - d + 0.01f, 0, 0}, r}));
  EXPECT_FALSE(intersects(f, {{edge - d - 0.01f, 0, 0}, r}));
  // Near a corner, outside the frustum but inside every plane's half-space: kept (conservative).
  EXPECT_TRUE(intersects(f, {{edge - 0.35f, -edge + 0.35f, 0}, 0.45f}));
}

// Each plane against the frustum's face worked out from the camera itself, in double precision:
// a camera off the axes and a 16:9 frame, so that left and right, bottom and top, x and y (and
// near and far) all differ. Every face then culls a sphere just beyond it and keeps one just
// reaching over it, at a point of the face inside all the other planes.
TEST(Culling, EveryPlaneIsItsFaceOfTheFrustum) {
  const glm::dvec3 eye(1.0, 2.0, 3.0), target(-2.0, 1.5, -4.0);
  const double fovY = glm::radians(50.0), aspect = 16.0 / 9.0, zNear = 0.3, zFar = 40.0;
  const glm::mat4 viewProj = glm::perspective(float(fovY), float(aspect), float(zNear), float(zFar)) *
                             glm::lookAt(glm::vec3(eye), glm::vec3(target), glm::vec3(0, 1, 0));
  const Frustum f = frustumFromMatrix(viewProj);
  const glm::dvec3 fwd = glm::normalize(target - eye), right = glm::normalize(glm::cross(fwd, glm::dvec3(0, 1, 0))),
                   up = glm::cross(right, fwd);
  const double ty = std::tan(fovY / 2), tx = aspect * ty;
  struct Face {
    const char* name;
    glm::dvec3 normal;  // inward, unit
    glm::dvec3 point;   // on the face, inside every other plane
  };
  const double d = 5.0;  // the side faces are probed 5 in front of the eye
  const Face faces[6] = {
      {"left", glm::normalize(right + tx * fwd), eye + d * (fwd - tx * right)},
      {"right", glm::normalize(-right + tx * fwd), eye + d * (fwd + tx * right)},
      {"bottom", glm::normalize(up + ty * fwd), eye + d * (fwd - ty * up)},
      {"top", glm::normalize(-up + ty * fwd), eye + d * (fwd + ty * up)},
      {"near", fwd, eye + zNear * fwd},
      {"far", -fwd, eye + zFar * fwd},
  };
  for (int i = 0; i < 6; ++i) {
    const Face& face = faces[i];
    const glm::dvec3 n(f.planes[i]);
    EXPECT_NEAR(glm::distance(n, face.normal), 0.0, 1e-5) << face.name;
    EXPECT_NEAR(glm::dot(n, face.point) + f.planes[i].w, 0.0, i == 5 ? 2e-3 : 1e-4) << face.name << " passes its point";
    const double r = 0.25, margin = i == 5 ? 0.01 : 1e-3;
    const auto sphere = [&](double outside) {
      return BoundingSphere{glm::vec3(face.point - face.normal * outside), float(r)};
    };
    EXPECT_FALSE(intersects(f, sphere(r + margin))) << face.name << ": a sphere just beyond it is culled";
    EXPECT_TRUE(intersects(f, sphere(r - margin))) << face.name << ": one just reaching over it is kept";
  }
}

// The normal matrix against an identity that needs no inverse: for any a and b, the inverse
// transpose takes a x b to (M a x M b) / det M, the normal of the surface M makes of the one a and
// b span. Checked in double for a rotated, stretched, sheared matrix (where the inverse alone,
// untransposed, turns normals the wrong way), and w as the sign of the determinant: -1 for a
// mirror, +1 for a half turn that looks like two mirrors.
TEST(Instances, NormalColumnsAreTheInverseTransposeAndWTheMirror) {
  glm::mat4 shear(1.0f);
  shear[1][0] = 0.7f;  // x += 0.7 y
  const glm::mat4 rotate = glm::rotate(glm::mat4(1.0f), 0.6f, glm::normalize(glm::vec3(1, 2, 3)));
  const glm::mat4 stretch = glm::scale(glm::mat4(1.0f), glm::vec3(0.5f, 2.0f, 3.0f));
  const glm::mat4 place = glm::translate(glm::mat4(1.0f), glm::vec3(4, -1, 2));
  const struct {
    glm::mat4 model;
    float mirror;
  } cases[] = {{place * rotate * stretch * shear, 1.0f},
               {place * rotate * glm::scale(glm::mat4(1.0f), glm::vec3(-1.0f, 1.0f, 1.0f)), -1.0f},
               {rotate * glm::scale(glm::mat4(1.0f), glm::vec3(-1.0f, -1.0f, 1.0f)) * stretch, 1.0f}};
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (const auto& c : cases) {
    const InstanceTransform t = instanceTransform(c.model);
    EXPECT_EQ(t.model, c.model);
    EXPECT_EQ(t.normal[0].w, c.mirror);
    EXPECT_EQ(t.normal[1].w, 0.0f);
    EXPECT_EQ(t.normal[2].w, 0.0f);
    const glm::dmat3 m(c.model), n(glm::dvec3(t.normal[0]), glm::dvec3(t.normal[1]), glm::dvec3(t.normal[2]));
    const double det = glm::dot(m[0], glm::cross(m[1], m[2]));
    for (int i = 0; i < 20; ++i) {
      const glm::dvec3 a(u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng));
      const glm::dvec3 want = glm::cross(m * a, m * b) / det;
      EXPECT_NEAR(glm::distance(n * glm::cross(a, b), want), 0.0, 1e-5 * glm::length(want)) << "case mirror " << c.mirror;
    }
  }
}

// A camera's field in frames of any shape: vertical fovY from minAspect up, and below it the
// horizontal field minAspect gives, up to 170 degrees (the projection's own tangents).
TEST(Camera, ANarrowFrameKeepsTheHorizontalField) {
  Camera c;
  c.fovY = glm::radians(60.0f);
  const float t = std::tan(glm::radians(30.0f));
  for (const float aspect : {1.0f, 1.5f, 16.0f / 9.0f, 3.0f}) {  // wide: the vertical field holds
    const glm::mat4 p = c.proj(aspect);
    EXPECT_NEAR(1.0f / p[1][1], t, 1e-6f) << aspect;
    EXPECT_NEAR(1.0f / p[0][0], aspect * t, 1e-5f) << aspect;
  }
  for (const float aspect : {0.9f, 0.5f, 0.25f}) {  // narrow: the horizontal one does
    EXPECT_NEAR(1.0f / c.proj(aspect)[0][0], t, 1e-5f) << aspect;
    EXPECT_GT(c.fovYAt(aspect), c.fovY) << aspect;
  }
  c.minAspect = 16.0f / 9.0f;
  EXPECT_NEAR(1.0f / c.proj(1.0f)[0][0], 16.0f / 9.0f * t, 1e-5f);
  EXPECT_NEAR(c.fovYAt(1.0f), 2.0f * std::atan(16.0f / 9.0f * t), 1e-6f);
  EXPECT_FLOAT_EQ(c.fovYAt(1e-3f), glm::radians(170.0f));
  c.fovY = glm::radians(175.0f);  // past the cap already: narrow frames never narrow it
  EXPECT_FLOAT_EQ(c.fovYAt(0.25f), c.fovY);
  c.fovY = glm::radians(60.0f);
  c.minAspect = 0.0f;
  EXPECT_FLOAT_EQ(c.fovYAt(0.25f), c.fovY);
}

}  // namespace
}  // namespace ew
