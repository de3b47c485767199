// Run-time keyframe animation: the key lookup and its loop, the scalar blend against a double
// precision computation, and the SSE blend against the scalar one on random keys of every
// awkward size (the baked raptor's own keys are checked in test_poses.cpp, beside the bake).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include "animation.hpp"

namespace ew {
namespace {

glm::vec3 randomUnit(std::mt19937& rng) {
  std::normal_distribution<float> g;
  for (;;) {
    const glm::vec3 v(g(rng), g(rng), g(rng));
    if (glm::length(v) > 0.1f) return glm::normalize(v);
  }
}

Keyframe randomKey(std::mt19937& rng, size_t count, float time) {
  std::uniform_real_distribution<float> u(-3.0f, 3.0f);
  Keyframe k{time, {}};
  for (size_t i = 0; i < count; ++i) k.vertices.push_back({{u(rng), u(rng), u(rng)}, randomUnit(rng), randomUnit(rng)});
  return k;
}

float maxDifference(std::span<const KeyVertex> a, std::span<const KeyVertex> b) {
  float worst = 0.0f;
  const auto* fa = reinterpret_cast<const float*>(a.data());
  const auto* fb = reinterpret_cast<const float*>(b.data());
  for (size_t i = 0; i < a.size() * 9; ++i) worst = std::max(worst, std::abs(fa[i] - fb[i]));
  return worst;
}

TEST(Animation, FindsTheKeysAroundATimeAndLoops) {
  const std::vector<float> times = {0.0f, 0.5f, 1.5f, 2.0f};
  const auto expect = [&](double t, size_t a, float f) {
    const KeyBlend k = findKeys(times, t);
    EXPECT_EQ(k.a, a) << "t = " << t;
    EXPECT_EQ(k.b, a + 1) << "t = " << t;
    EXPECT_NEAR(k.f, f, 1e-6f) << "t = " << t;
  };
  expect(0.0, 0, 0.0f);
  expect(0.25, 0, 0.5f);
  expect(0.5, 1, 0.0f);  // at a key: that key, nothing of the next
  expect(1.0, 1, 0.5f);
  expect(1.5, 2, 0.0f);
  expect(1.9, 2, 0.8f);
  expect(2.0, 0, 0.0f);  // the period: back to the first key
  expect(2.25, 0, 0.5f);
  expect(2.0 * 1000 + 1.0, 1, 0.5f);
  expect(-0.5, 2, 0.0f);  // before the start counts back from the end
  expect(-0.1, 2, 0.8f);

  const std::vector<float> late = {1.0f, 3.0f, 5.0f};  // a loop that does not start at 0
  EXPECT_EQ(findKeys(late, 2.0).a, 0u);
  EXPECT_NEAR(findKeys(late, 2.0).f, 0.5f, 1e-6f);
  EXPECT_EQ(findKeys(late, 0.0).a, 1u);  // 0 is 1 - 1: half-way through the second span
  EXPECT_NEAR(findKeys(late, 0.0).f, 0.5f, 1e-6f);
  EXPECT_EQ(findKeys(late, 5.0).a, 0u);

  const std::vector<float> one = {0.7f};
  for (double t : {0.0, 0.7, 100.0}) {
    EXPECT_EQ(findKeys(one, t).a, 0u);
    EXPECT_EQ(findKeys(one, t).b, 0u);
  }
  EXPECT_EQ(findKeys(times, std::nan("")).a, 0u);
  EXPECT_EQ(findKeys(times, INFINITY).f, 0.0f);
}

TEST(Animation, ScalarBlendMatchesDoublePrecision) {
  std::mt19937 rng(7);
  const Keyframe a = randomKey(rng, 257, 0.0f), b = randomKey(rng, 257, 1.0f);
  std::vector<KeyVertex> out(257);
  for (float f : {0.0f, 0.25f, 0.5f, 0.9f, 1.0f}) {
    interpolateScalar(a, b, f, out);
    for (size_t i = 0; i < out.size(); ++i) {
      const KeyVertex &va = a.vertices[i], &vb = b.vertices[i];
      const glm::dvec3 p = glm::mix(glm::dvec3(va.position), glm::dvec3(vb.position), double(f));
      const glm::dvec3 n = glm::normalize(glm::mix(glm::dvec3(va.normal), glm::dvec3(vb.normal), double(f)));
      const glm::dvec3 t = glm::normalize(glm::mix(glm::dvec3(va.tangent), glm::dvec3(vb.tangent), double(f)));
      for (int c = 0; c < 3; ++c) {
        ASSERT_NEAR(out[i].position[c], p[c], 2e-6) << i;
        ASSERT_NEAR(out[i].normal[c], n[c], 2e-6) << i;
        ASSERT_NEAR(out[i].tangent[c], t[c], 2e-6) << i;
      }
      ASSERT_NEAR(glm::length(out[i].normal), 1.0f, 1e-6f);
      ASSERT_NEAR(glm::length(out[i].tangent), 1.0f, 1e-6f);
    }
  }
  interpolateScalar(a, b, 0.0f, out);
  for (size_t i = 0; i < out.size(); ++i) EXPECT_EQ(out[i].position, a.vertices[i].position) << "f = 0 is key a";
}

TEST(Animation, SseMatchesScalarOnEverySize) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (size_t count : {1u, 2u, 3u, 4u, 5u, 6u, 7u, 8u, 9u, 13u, 101u, 1003u}) {
    const Keyframe a = randomKey(rng, count, 0.0f), b = randomKey(rng, count, 1.0f);
    const SoaKeyframe sa = toSoa(a), sb = toSoa(b);
    for (float f : {0.0f, 1.0f, 0.5f, u(rng), u(rng)}) {
      std::vector<KeyVertex> scalar(count), sse(count + 3);
      const KeyVertex sentinel{glm::vec3(42.0f), glm::vec3(42.0f), glm::vec3(42.0f)};
      std::fill(sse.begin(), sse.end(), sentinel);
      interpolateScalar(a, b, f, scalar);
      interpolateSse(sa, sb, f, std::span(sse).first(count));
      EXPECT_LE(maxDifference(scalar, std::span(sse).first(count)), 1e-6f) << count << " vertices, f = " << f;
      for (size_t i = count; i < sse.size(); ++i)
        EXPECT_EQ(0, std::memcmp(&sse[i], &sentinel, sizeof(KeyVertex))) << "wrote past the output at " << count;
    }
  }
#if defined(__x86_64__)
  EXPECT_TRUE(sseAvailable()) << "on x86-64 the SSE path must be the real one";
#endif
}

TEST(Animation, OppositeKeysGiveKeyAsVectorNotNaN) {
  std::mt19937 rng(3);
  Keyframe a = randomKey(rng, 6, 0.0f), b = a;
  for (KeyVertex& v : b.vertices) v.normal = -v.normal, v.tangent = -v.tangent;
  b.vertices[2].normal = a.vertices[2].normal;  // one that does not cancel
  std::vector<KeyVertex> scalar(6), sse(6);
  interpolateScalar(a, b, 0.5f, scalar);
  interpolateSse(toSoa(a), toSoa(b), 0.5f, sse);
  for (size_t i = 0; i < 6; ++i) {
    for (const auto* out : {&scalar[i], &sse[i]}) {
      EXPECT_EQ(out->tangent, a.vertices[i].tangent) << i;
      if (i == 2) EXPECT_NEAR(glm::distance(out->normal, a.vertices[i].normal), 0.0f, 1e-6f);
      else EXPECT_EQ(out->normal, a.vertices[i].normal) << i;
      EXPECT_EQ(out->position, a.vertices[i].position) << i;
    }
  }
}

TEST(Animation, TrackEvaluatesTheKeysAroundTheTime) {
  std::mt19937 rng(5);
  std::vector<Keyframe> keys = {randomKey(rng, 10, 0.0f), randomKey(rng, 10, 1.0f), randomKey(rng, 10, 3.0f)};
  const KeyframeTrack track(keys);
  EXPECT_EQ(track.vertexCount(), 10u);
  EXPECT_EQ(track.keyCount(), 3u);
  EXPECT_EQ(track.period(), 3.0f);
  std::vector<KeyVertex> got(10), want(10), scalar(10);
  track.evaluate(2.5, got);  // three quarters of the way from key 1 to key 2
  track.evaluateScalar(2.5, scalar);
  interpolateScalar(keys[1], keys[2], 0.75f, want);
  EXPECT_LE(maxDifference(got, want), 1e-6f);
  EXPECT_LE(maxDifference(scalar, want), 0.0f);
  track.evaluate(3.0 + 0.5, got);  // looped
  interpolateScalar(keys[0], keys[1], 0.5f, want);
  EXPECT_LE(maxDifference(got, want), 1e-6f);

  keys[1].vertices.pop_back();
  EXPECT_THROW(KeyframeTrack{keys}, std::invalid_argument);
  std::vector<KeyVertex> tooMany(11);
  EXPECT_THROW(interpolateScalar(keys[0], keys[2], 0.5f, tooMany), std::invalid_argument);
  EXPECT_THROW(interpolateSse(toSoa(keys[0]), toSoa(keys[2]), 0.5f, tooMany), std::invalid_argument);
}

}  // namespace
}  // namespace ew
