#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

#include "shading.hpp"

namespace ew {
namespace {

glm::vec3 project(const glm::mat4& m, glm::vec3 p) {
  const glm::vec4 c = m * glm::vec4(p, 1.0f);
  return glm::vec3(c) / c.w;
}

const Aabb kRoom{{-10.0f, 0.0f, -7.0f}, {10.0f, 6.0f, 7.0f}};
const PointLight kLight{{0.0f, 4.5f, 0.0f}, glm::vec3(1.0f), 1.0f, {1.0f, 0.0f, 0.0f}};

TEST(ShadowFrustum, HoldsTheWholeFloorAndIsTight) {
  const LightView v = fitShadowFrustum(kLight, kRoom);
  float widest = 0.0f;
  for (float x : {kRoom.min.x, kRoom.max.x})
    for (float z : {kRoom.min.z, kRoom.max.z}) {
      const glm::vec3 ndc = project(v.viewProj, {x, kRoom.min.y, z});
      EXPECT_LE(std::abs(ndc.x), 1.0f + 1e-5f);
      EXPECT_LE(std::abs(ndc.y), 1.0f + 1e-5f);
      EXPECT_GT(ndc.z, -1.0f);
      EXPECT_LT(ndc.z, 1.0f);
      widest = std::max({widest, std::abs(ndc.x), std::abs(ndc.y)});
    }
  EXPECT_NEAR(widest, 1.0f, 1e-4f) << "the frustum should touch the farthest wall";
  // 20 m x 14 m room, light 4.5 m above the floor: 2 atan(10 / 4.5) = 131.5 degrees.
  EXPECT_NEAR(glm::degrees(v.fovY), 2.0f * glm::degrees(std::atan(10.0f / 4.5f)), 1e-3f);
  // Straight down: the point under the light is the centre of the map.
  const glm::vec3 centre = project(v.viewProj, {0.0f, 0.0f, 0.0f});
  EXPECT_NEAR(centre.x, 0.0f, 1e-6f);
  EXPECT_NEAR(centre.y, 0.0f, 1e-6f);
}

TEST(ShadowFrustum, FollowsAnOffCentreLight) {
  PointLight l = kLight;
  l.position = {3.0f, 5.0f, -2.0f};
  const LightView v = fitShadowFrustum(l, kRoom);
  EXPECT_NEAR(glm::degrees(v.fovY), 2.0f * glm::degrees(std::atan(13.0f / 5.0f)), 1e-3f);
  for (float x : {kRoom.min.x, kRoom.max.x})
    for (float z : {kRoom.min.z, kRoom.max.z}) {
      const glm::vec3 ndc = project(v.viewProj, {x, 0.0f, z});
      EXPECT_LE(std::max(std::abs(ndc.x), std::abs(ndc.y)), 1.0f + 1e-5f);
    }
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
  EXPECT_EQ(brightPass({0.5f, 0.5f, 0.5f}, 1.0f), glm::vec3(0.0f));
  const glm::vec3 c{4.0f, 2.0f, 1.0f};
  const glm::vec3 b = brightPass(c, 1.0f);
  const float l = luminance(c);
  EXPECT_NEAR(luminance(b), l - 1.0f, 1e-5f);
  EXPECT_NEAR(b.x / b.y, 2.0f, 1e-5f);
  EXPECT_NEAR(b.y / b.z, 2.0f, 1e-5f);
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

}  // namespace
}  // namespace ew
