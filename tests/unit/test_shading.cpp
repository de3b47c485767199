#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

#include <vector>

#include "shading.hpp"

namespace ew {
namespace {

glm::vec3 project(const glm::mat4& m, glm::vec3 p) {
  const glm::vec4 c = m * glm::vec4(p, 1.0f);
  return glm::vec3(c) / c.w;
}

const Aabb kRoom{{-10.0f, 0.0f, -7.0f}, {10.0f, 6.0f, 7.0f}};
const PointLight kLight{{0.0f, 4.5f, 0.0f}, glm::vec3(1.0f), 1.0f, {1.0f, 0.0f, 0.0f}};

// Points on a sphere, roughly evenly spread (a Fibonacci lattice).
std::vector<glm::vec3> spherePoints(const BoundingSphere& s, int n) {
  std::vector<glm::vec3> out;
  for (int i = 0; i < n; ++i) {
    const float y = 1.0f - 2.0f * (i + 0.5f) / n, r = std::sqrt(1.0f - y * y), phi = 2.39996323f * i;
    out.push_back(s.center + s.radius * glm::vec3(r * std::cos(phi), y, r * std::sin(phi)));
  }
  return out;
}

// Casters like the test room's: blocks, spheres, a pillar near the short wall.
const std::vector<BoundingSphere> kCasters{
    {{0, 0.5f, 0}, 0.87f}, {{0, 1.5f, 0}, 0.5f}, {{4, 0.6f, 3}, 0.87f}, {{-4, 0.6f, -3}, 0.87f},
    {{-4, 0.6f, 3}, 0.6f}, {{4, 0.6f, -3}, 0.6f}, {{-7, 1.5f, 0}, 1.56f}};

TEST(ShadowFrustum, HoldsEveryCasterAndTouchesTheOutermost) {
  const LightView v = fitShadowFrustum(kLight, kCasters, kRoom);
  float widest[4] = {};  // +x, -x, +y, -y in NDC
  for (const BoundingSphere& s : kCasters)
    for (const glm::vec3& p : spherePoints(s, 2000)) {
      const glm::vec3 ndc = project(v.viewProj, p);
      EXPECT_LE(std::abs(ndc.x), 1.0f + 1e-5f);
      EXPECT_LE(std::abs(ndc.y), 1.0f + 1e-5f);
      EXPECT_GT(ndc.z, -1.0f);
      if (p.y >= kRoom.min.y) EXPECT_LT(ndc.z, 1.0f);  // a sphere may reach below the floor
      widest[0] = std::max(widest[0], ndc.x), widest[1] = std::max(widest[1], -ndc.x);
      widest[2] = std::max(widest[2], ndc.y), widest[3] = std::max(widest[3], -ndc.y);
    }
  for (float w : widest) EXPECT_NEAR(w, 1.0f, 2e-3f) << "each side should touch a caster";
  // The pillar near the -x wall sets the left side: its centre 66.8 degrees out, its tangent
  // asin(1.56 / 7.6) further.
  const float pillar = std::atan2(7.0f, 3.0f) + std::asin(1.56f / std::sqrt(49.0f + 9.0f));
  EXPECT_NEAR(v.left, -std::tan(pillar), 1e-4f);
  EXPECT_NEAR(v.farZ, 1.01f * 4.5f, 1e-5f) << "the far plane lies just below the floor";
  EXPECT_LT(v.nearZ, 4.5f - 1.5f - 0.5f) << "the near plane lies above the highest caster";
}

// The point of the fit: every point a caster can shadow is inside the frustum. Walk the shadow
// cone of each caster from its sphere down to the floor and out to the walls.
TEST(ShadowFrustum, HoldsEveryPointACasterCanShadow) {
  const LightView v = fitShadowFrustum(kLight, kCasters, kRoom);
  int inRoom = 0;
  for (const BoundingSphere& s : kCasters)
    for (const glm::vec3& p : spherePoints(s, 500)) {
      const glm::vec3 dir = p - kLight.position;
      for (float t = 1.0f; t < 20.0f; t += 0.25f) {
        const glm::vec3 q = kLight.position + dir * t;
        if (glm::any(glm::lessThan(q, kRoom.min)) || glm::any(glm::greaterThan(q, kRoom.max))) break;
        ++inRoom;
        const glm::vec3 ndc = project(v.viewProj, q);
        ASSERT_LE(std::max(std::abs(ndc.x), std::abs(ndc.y)), 1.0f + 1e-5f) << q.x << " " << q.y << " " << q.z;
        ASSERT_LE(ndc.z, 1.0f) << "beyond the far plane at " << q.x << " " << q.y << " " << q.z;
      }
    }
  EXPECT_GT(inRoom, 4000);
}

TEST(ShadowFrustum, IsOffCentreWhenTheCastersAre) {
  const std::vector<BoundingSphere> casters{{{6, 1, 2}, 0.5f}};
  const LightView v = fitShadowFrustum(kLight, casters, kRoom);
  EXPECT_GT(v.left, 0.0f) << "a caster on one side needs none of the other";
  EXPECT_GT(v.right, v.left);
  EXPECT_GT(v.top, v.bottom);
  for (const glm::vec3& p : spherePoints(casters[0], 500)) {
    const glm::vec3 ndc = project(v.viewProj, p);
    EXPECT_LE(std::max(std::abs(ndc.x), std::abs(ndc.y)), 1.0f + 1e-5f);
  }
}

TEST(ShadowFrustum, WithoutCastersHoldsTheFloor) {
  const LightView v = fitShadowFrustum(kLight, {}, kRoom);
  for (float x : {kRoom.min.x, kRoom.max.x})
    for (float z : {kRoom.min.z, kRoom.max.z}) {
      const glm::vec3 ndc = project(v.viewProj, {x, kRoom.min.y, z});
      EXPECT_NEAR(std::abs(ndc.x), 1.0f, 1e-4f);
      EXPECT_NEAR(std::abs(ndc.y), 1.0f, 1e-4f);
    }
  EXPECT_NEAR(v.right, 10.0f / 4.5f, 1e-5f);
  EXPECT_NEAR(v.top, 7.0f / 4.5f, 1e-5f);
}

TEST(ShadowFrustum, ACasterAboveTheLightsHorizonIsClamped) {
  const std::vector<BoundingSphere> casters{{{3, 4.6f, 0}, 0.5f}, {{-1, 1, 0}, 0.3f}};
  const LightView v = fitShadowFrustum(kLight, casters, kRoom);
  EXPECT_NEAR(v.right, std::tan(glm::radians(kMaxShadowHalfAngleDegrees)), 1e-4f);
  EXPECT_GE(v.nearZ, 0.05f);
  EXPECT_TRUE(std::isfinite(v.viewProj[0][0]) && std::isfinite(v.viewProj[2][2]));
}

TEST(Gaussian, WeightsAreNormalisedAndFollowTheBell) {
  for (float sigma : {0.5f, 1.0f, 1.2f, 3.0f}) {
    const auto w = gaussianWeights5(sigma);
    EXPECT_NEAR(w[0] + 2 * w[1] + 2 * w[2], 1.0f, 1e-6f);
    EXPECT_GT(w[0], w[1]);
    EXPECT_GT(w[1], w[2]);
    EXPECT_NEAR(w[1] / w[0], std::exp(-1.0f / (2 * sigma * sigma)), 1e-6f);
    EXPECT_NEAR(w[2] / w[0], std::exp(-4.0f / (2 * sigma * sigma)), 1e-6f);
  }
}

TEST(BrightPass, KeepsOnlyWhatIsAboveTheThresholdWithItsHue) {
  for (float knee : {0.0f, 0.5f}) {
    EXPECT_EQ(brightPass({0.45f, 0.45f, 0.45f}, 1.0f, knee), glm::vec3(0.0f));
    const glm::vec3 c{4.0f, 2.0f, 1.0f};  // luminance 2.4, above the knee
    const glm::vec3 b = brightPass(c, 1.0f, knee);
    EXPECT_NEAR(luminance(b), luminance(c) - 1.0f, 1e-5f);
    EXPECT_NEAR(b.x / b.y, 2.0f, 1e-5f);
    EXPECT_NEAR(b.y / b.z, 2.0f, 1e-5f);
  }
}

// Grey of luminance l (the weights sum to 1), threshold 1, knee 0.5: 0 up to 0.5, then
// (l - 0.5)^2 / 2, then l - 1 from 1.5, where value and slope (1) meet.
TEST(BrightPass, TheKneeFadesInWithAContinuousSlope) {
  const auto out = [](float l) { return luminance(brightPass(glm::vec3(l), 1.0f, 0.5f)); };
  EXPECT_NEAR(out(0.5f), 0.0f, 1e-7f);
  EXPECT_NEAR(out(0.75f), 0.0625f / 2.0f, 1e-6f);
  EXPECT_NEAR(out(1.0f), 0.125f, 1e-6f);
  EXPECT_NEAR(out(1.5f), 0.5f, 1e-6f);
  EXPECT_NEAR(out(3.0f), 2.0f, 1e-5f);
  const float e = 1e-3f;
  EXPECT_NEAR((out(1.5f + e) - out(1.5f - e)) / (2 * e), 1.0f, 2e-3f);
  EXPECT_NEAR(luminance(brightPass(glm::vec3(0.75f), 1.0f, 0.0f)), 0.0f, 1e-7f) << "no knee: the hard cut";
}

TEST(Tonemap, CurvesHitKnownValues) {
  EXPECT_FLOAT_EQ(tonemap(glm::vec3(1.0f), Tonemap::Reinhard).x, 0.5f);
  EXPECT_FLOAT_EQ(tonemap(glm::vec3(3.0f), Tonemap::Reinhard).x, 0.75f);
  EXPECT_FLOAT_EQ(tonemap(glm::vec3(2.0f), Tonemap::Linear).x, 1.0f);
  EXPECT_FLOAT_EQ(tonemap(glm::vec3(0.25f), Tonemap::Linear).x, 0.25f);
  EXPECT_FLOAT_EQ(tonemap(glm::vec3(0.0f), Tonemap::Aces).x, 0.0f);
  // Narkowicz's fit at 1: (2.51 + 0.03) / (2.43 + 0.59 + 0.14).
  EXPECT_NEAR(tonemap(glm::vec3(1.0f), Tonemap::Aces).x, 2.54f / 3.16f, 1e-6f);
  EXPECT_FLOAT_EQ(tonemap(glm::vec3(100.0f), Tonemap::Aces).x, 1.0f);
  for (Tonemap op : {Tonemap::Linear, Tonemap::Reinhard, Tonemap::Aces}) {
    float prev = -1.0f;
    for (float x = 0.0f; x < 16.0f; x += 0.05f) {
      const float y = tonemap(glm::vec3(x), op).x;
      EXPECT_GE(y, prev) << tonemapName(op) << " at " << x;
      prev = y;
    }
    Tonemap parsed{};
    EXPECT_TRUE(parseTonemap(tonemapName(op), parsed));
    EXPECT_EQ(parsed, op);
  }
  Tonemap unused{};
  EXPECT_FALSE(parseTonemap("filmic", unused));
}

TEST(Srgb, MatchesTheStandard) {
  EXPECT_FLOAT_EQ(srgbEncode(0.0f), 0.0f);
  EXPECT_FLOAT_EQ(srgbEncode(1.0f), 1.0f);
  EXPECT_NEAR(srgbEncode(0.5f), 0.735357f, 1e-5f);
  EXPECT_NEAR(srgbEncode(0.002f), 0.002f * 12.92f, 1e-7f);
  for (float x = 0.0f; x <= 1.0f; x += 0.01f) EXPECT_NEAR(srgbDecode(srgbEncode(x)), x, 1e-5f);
}

TEST(BlinnPhong, LightStraightAbove) {
  // Surface at the origin facing up, light 2 m above, camera straight above too: N.L = N.H = 1.
  const PointLight light{{0, 2, 0}, {1, 1, 1}, 3.0f, {1.0f, 0.5f, 0.25f}};
  const glm::vec3 albedo{0.5f, 0.25f, 1.0f};
  const glm::vec3 c = shadePoint({0, 0, 0}, {0, 1, 0}, albedo, 0.5f, 16.0f, {0, 5, 0}, light, glm::vec3(0.1f), 1.0f);
  const float att = 1.0f / (1.0f + 0.5f * 2 + 0.25f * 4);  // 1/3
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(c[i], 0.1f * albedo[i] + (albedo[i] + 0.5f) * 3.0f * att, 1e-5f);
  // In full shadow only the ambient term is left.
  const glm::vec3 s = shadePoint({0, 0, 0}, {0, 1, 0}, albedo, 0.5f, 16.0f, {0, 5, 0}, light, glm::vec3(0.1f), 0.0f);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(s[i], 0.1f * albedo[i], 1e-6f);
  // Facing away from the light: no diffuse and no specular.
  const glm::vec3 away = shadePoint({0, 0, 0}, {0, -1, 0}, albedo, 0.5f, 16.0f, {0, 5, 0}, light, glm::vec3(0.0f), 1.0f);
  EXPECT_EQ(away, glm::vec3(0.0f));
}

// N, L, V and H all different. By hand:
//   L = (1, 2, 0) / sqrt 5 = (0.447214, 0.894427, 0),  d = sqrt 5 = 2.236068
//   V = (-1, 1, 1) / sqrt 3 = (-0.577350, 0.577350, 0.577350)
//   L + V = (-0.130137, 1.471777, 0.577350), |L + V| = 1.586324, so N.H = 1.471777 / 1.586324 = 0.927796
//   N.L = 0.894427,  attenuation = 1 / (1 + 0.1 d + 0.05 d^2) = 1 / 1.473607 = 0.678607
//   specular term = 0.8 * 0.927796^16 = 0.8 * 0.301467 = 0.241174
//   red = 0.02 * 0.5 + (0.5 * 0.894427 + 0.241174) * 1.0 * 5 * 0.678607 = 0.01 + 0.688388 * 3.393035 = 2.345723
//   green = 0.03 * 0.4 + (0.4 * 0.894427 + 0.241174) * 0.9 * 3.393035 = 1.841016
//   blue = 0.04 * 0.3 + (0.3 * 0.894427 + 0.241174) * 0.8 * 3.393035 = 1.395006
// The light just below the surface's horizon, the eye above: N.H > 0 but N.L < 0, and a surface
// the light cannot reach has no highlight either.
TEST(BlinnPhong, NoHighlightWhereTheLightIsBehindTheSurface) {
  const PointLight light{{5, -0.5f, 0}, {1, 1, 1}, 10.0f, {1, 0, 0}};
  const glm::vec3 cam{-1, 3, 0}, L = glm::normalize(light.position), V = glm::normalize(cam);
  ASSERT_LT(L.y, 0.0f);
  ASSERT_GT(glm::normalize(L + V).y, 0.3f);
  const glm::vec3 c = shadePoint({0, 0, 0}, {0, 1, 0}, glm::vec3(0.5f), 1.0f, 4.0f, cam, light, glm::vec3(0.1f), 1.0f);
  EXPECT_EQ(c, glm::vec3(0.05f));
}

TEST(BlinnPhong, NLVAndHAllDiffer) {
  const HandShadingCase k;
  for (const auto& [shadow, expected] : {std::pair{1.0f, k.lit}, std::pair{0.5f, k.half}}) {
    const glm::vec3 c = shadePoint(k.P, k.N, k.albedo, k.specular, k.shininess, k.cameraPos, k.light, k.ambient, shadow);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(c[i], expected[i], 2e-6f * expected[i]) << "shadow " << shadow << " channel " << i;
  }
  EXPECT_NEAR(k.lit.x, 0.01f + (0.5f * 0.894427f + 0.241174f) * 5.0f * 0.678607f, 2e-5f);
}

}  // namespace
}  // namespace ew
