// The lighting pass on a hand-made G-buffer against shadePoint() on the CPU, at every texel.
// The CPU side reads the G-buffer back first, so both see the same stored (rounded) values.
#include <glm/gtc/matrix_transform.hpp>

#include <random>

#include "gl_test.hpp"
#include "lighting.hpp"
#include "shading.hpp"

namespace ew {
namespace {

class Lighting : public test::GlTest {
protected:
  static constexpr int W = 12, H = 8;

  void SetUp() override {
    test::GlTest::SetUp();
    graph.setFrameSize(W, H);
    for (const auto& c : kGBufferChannels) {
      const TexId t = graph.texture(c.name, {c.format, SizeRule::Full});
      g.channel(c.name) = t;
    }
    std::mt19937 rng(42);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    std::vector<float> albedo(W * H * 4), normal(W * H * 4), spec(W * H * 4), depth(W * H);
    for (int i = 0; i < W * H; ++i) {
      for (int c = 0; c < 3; ++c) albedo[i * 4 + c] = u(rng);
      albedo[i * 4 + 3] = 1;
      // Normals mostly facing the camera and the light, some away from the light.
      glm::vec3 n = glm::normalize(glm::vec3(u(rng) - 0.5f, u(rng) * 1.5f - 0.3f, u(rng) - 0.5f));
      normal[i * 4 + 0] = n.x, normal[i * 4 + 1] = n.y, normal[i * 4 + 2] = n.z;
      // Intensity up to 8, as a polished metal's (F0 (n + 8) / 8); exponents 12.75 to 140.
      spec[i * 4 + 0] = 8.0f * u(rng), spec[i * 4 + 1] = 12.75f + 127.5f * u(rng);
      depth[i] = 0.93f + 0.055f * u(rng);  // 2.7 m to 10 m from the camera
    }
    graph.upload(g.albedo, albedo);
    graph.upload(g.normal, normal);
    graph.upload(g.specular, spec);
    graph.upload(g.depth, depth);

    frame = test::syntheticFrame(W, H);
  }

  // Lights the G-buffer with a shadow map whose every texel holds `shadowDepth`.
  void light(float shadowDepth) {
    const TexId shadow = graph.texture("Shadow.Depth", {GL_DEPTH_COMPONENT32F, SizeRule::Fixed, 16, 16});
    graph.upload(shadow, std::vector<float>(16 * 16, shadowDepth));
    LightingPass pass;
    pass.settings.normalOffset = 0.0f;
    hdr = graph.readRGBA(pass.add(graph, g, shadow, frame));
  }

  glm::vec3 position(int x, int y) const {
    const size_t i = static_cast<size_t>(y) * W + x;
    const glm::vec2 ndc = (glm::vec2(x, y) + 0.5f) / glm::vec2(W, H) * 2.0f - 1.0f;
    const glm::vec4 w = frame.invViewProj * glm::vec4(ndc, depth[i] * 2.0f - 1.0f, 1.0f);
    return glm::vec3(w) / w.w;
  }

  // The shader's rule: points outside the light's frustum are lit.
  bool insideLightFrustum(int x, int y) const {
    const glm::vec4 c = frame.lightView.viewProj * glm::vec4(position(x, y), 1.0f);
    const glm::vec3 s = glm::vec3(c) / c.w * 0.5f + 0.5f;
    return c.w > 0 && glm::all(glm::greaterThanEqual(s, glm::vec3(0))) && glm::all(glm::lessThanEqual(s, glm::vec3(1)));
  }

  glm::vec3 reference(int x, int y, float shadow) const {
    const size_t i = static_cast<size_t>(y) * W + x;
    const glm::vec3 P = position(x, y);
    const glm::vec3 N = glm::normalize(glm::vec3(normal[i * 4], normal[i * 4 + 1], normal[i * 4 + 2]));
    const glm::vec3 A(albedo[i * 4], albedo[i * 4 + 1], albedo[i * 4 + 2]);
    return shadePoint(P, N, A, spec[i * 4], std::max(spec[i * 4 + 1], 1.0f), frame.cameraPos, frame.light,
                      frame.ambient, shadow);
  }

  void readBack() {
    albedo = graph.readRGBA(g.albedo);
    normal = graph.readRGBA(g.normal);
    spec = graph.readRGBA(g.specular);
    depth = graph.readRGBA(g.depth);
  }

  RenderGraph graph{gl::Profiler::Mode::CpuSync};
  GBufferOut g;
  FrameInputs frame;
  std::vector<float> hdr, albedo, normal, spec, depth;
};

TEST_F(Lighting, MatchesTheCpuFormulaWhenLit) {
  light(1.0f);  // nothing in front of anything
  readBack();
  int facingAway = 0;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const glm::vec3 ref = reference(x, y, 1.0f);
      for (int c = 0; c < 3; ++c)
        EXPECT_TRUE(test::near(hdr[(y * W + x) * 4 + c], ref[c], 1e-3f, 1e-4f)) << "texel " << x << "," << y << " channel " << c;
      facingAway += ref == reference(x, y, 0.0f);
    }
  EXPECT_GT(facingAway, 0) << "some texels should face away from the light";
  EXPECT_LT(facingAway, W * H / 2);
}

TEST_F(Lighting, OnlyAmbientRemainsInShadow) {
  light(0.0f);  // an occluder at the light for every texel
  readBack();
  int inside = 0;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const bool shadowed = insideLightFrustum(x, y);
      inside += shadowed;
      const glm::vec3 ref = reference(x, y, shadowed ? 0.0f : 1.0f);
      for (int c = 0; c < 3; ++c)
        EXPECT_TRUE(test::near(hdr[(y * W + x) * 4 + c], ref[c], 1e-3f, 1e-4f)) << "texel " << x << "," << y;
    }
  EXPECT_GT(inside, W * H / 4) << "most texels should be inside the light's frustum";
}

TEST_F(Lighting, EmptyTexelsStayBlack) {
  std::vector<float> d(W * H, 1.0f);
  graph.upload(g.depth, d);
  light(1.0f);
  for (int i = 0; i < W * H; ++i)
    for (int c = 0; c < 3; ++c) EXPECT_EQ(hdr[i * 4 + c], 0.0f);
}

// The hand-computed case of HandShadingCase (N, L, V and H all differ) through the pass: a 1x1
// G-buffer whose pixel sees the origin from the case's camera.
class LightingHand : public test::GlTest {};

TEST_F(LightingHand, MatchesTheHandComputedValues) {
  const HandShadingCase k;
  RenderGraph graph(gl::Profiler::Mode::CpuSync);
  graph.setFrameSize(1, 1);
  GBufferOut g;
  for (const auto& c : kGBufferChannels) g.channel(c.name) = graph.texture(c.name, {c.format, SizeRule::Full});
  FrameInputs frame;
  frame.width = frame.height = 1;
  frame.cameraPos = k.cameraPos;
  frame.view = glm::lookAt(k.cameraPos, k.P, glm::vec3(0, 1, 0));
  frame.proj = glm::perspective(glm::radians(40.0f), 1.0f, 0.1f, 20.0f);
  frame.viewProj = frame.proj * frame.view;
  frame.invViewProj = glm::inverse(frame.viewProj);
  frame.light = k.light;
  frame.ambient = k.ambient;
  frame.lightView = fitShadowFrustum(k.light, {}, {{-5, -1, -5}, {5, 5, 5}});
  const glm::vec4 clip = frame.viewProj * glm::vec4(k.P, 1.0f);
  graph.upload(g.albedo, {k.albedo.x, k.albedo.y, k.albedo.z, 1.0f});
  graph.upload(g.normal, {k.N.x, k.N.y, k.N.z, 0.0f});
  graph.upload(g.specular, {k.specular, k.shininess, 0.0f, 0.0f});
  graph.upload(g.depth, {clip.z / clip.w * 0.5f + 0.5f});
  for (const auto& [map, expected] : {std::pair{1.0f, k.lit}, std::pair{0.0f, k.ambient * k.albedo}}) {
    const TexId shadow = graph.texture("Shadow.Depth", {GL_DEPTH_COMPONENT32F, SizeRule::Fixed, 4, 4});
    graph.upload(shadow, std::vector<float>(16, map));
    LightingPass pass;
    pass.settings.normalOffset = 0.0f;
    const auto hdr = graph.readRGBA(pass.add(graph, g, shadow, frame));
    // Albedo is stored in 10 bits (about 1e-3 relative), the result in half floats (5e-4).
    for (int c = 0; c < 3; ++c) EXPECT_TRUE(test::near(hdr[c], expected[c], 2e-3f)) << "shadow map " << map << " channel " << c;
  }
  // The light just below the surface's horizon with the eye above: N.H > 0 > N.L, so no
  // highlight, only ambient.
  frame.light.position = {5, -0.5f, 0};
  const TexId shadow = graph.texture("Shadow.Depth", {GL_DEPTH_COMPONENT32F, SizeRule::Fixed, 4, 4});
  graph.upload(shadow, std::vector<float>(16, 1.0f));
  LightingPass pass;
  pass.settings.normalOffset = 0.0f;
  const auto hdr = graph.readRGBA(pass.add(graph, g, shadow, frame));
  const glm::vec3 stored(graph.readRGBA(g.albedo)[0], graph.readRGBA(g.albedo)[1], graph.readRGBA(g.albedo)[2]);
  for (int c = 0; c < 3; ++c) EXPECT_TRUE(test::near(hdr[c], k.ambient[c] * stored[c], 1e-3f)) << "channel " << c;
}

}  // namespace
}  // namespace ew
