// pcf3x3 from shaders/common/shadow.glsl, through the lighting pass's own comparison sampler, on
// hand-made depth maps: every result must be exactly k/9, with k counted on the CPU.
#include <random>

#include "common/bindings.h"
#include "gl/shader.hpp"
#include "gl_test.hpp"
#include "lighting.hpp"
#include "passes/fullscreen.hpp"

namespace ew {
namespace {

class Pcf : public test::GlTest {
protected:
  // Returns pcf3x3 at each texel centre of a w x h depth map (rows bottom-up).
  std::vector<float> run(int w, int h, const std::vector<float>& depth, float ref) {
    RenderGraph graph(gl::Profiler::Mode::CpuSync);
    const TexId shadow = graph.texture("Shadow.Depth", {GL_DEPTH_COMPONENT32F, SizeRule::Fixed, w, h});
    const TexId out = graph.texture("Test.PCF", {GL_R32F, SizeRule::Fixed, w, h});
    graph.upload(shadow, depth);
    LightingPass lighting;
    gl::Program probe = buildProgram("Test.PCFProbe", {{GL_VERTEX_SHADER, "common/fullscreen.vert"},
                                                       {GL_FRAGMENT_SHADER, EDELWEISS_TEST_SHADER_DIR "/pcf_probe.frag"}});
    FullscreenTriangle triangle("Test.Triangle");
    glBindFramebuffer(GL_FRAMEBUFFER, graph.framebuffer("Test.FB", {out}));
    glViewport(0, 0, w, h);
    glBindTextureUnit(TEX_SHADOW_DEPTH, graph.glName(shadow));
    glBindSampler(TEX_SHADOW_DEPTH, lighting.shadowSampler());
    glProgramUniform1f(probe.id(), glGetUniformLocation(probe.id(), "u_ref"), ref);
    glUseProgram(probe.id());
    triangle.draw();
    glBindSampler(TEX_SHADOW_DEPTH, 0);
    const std::vector<float> rgba = graph.readRGBA(out);
    std::vector<float> lit(static_cast<size_t>(w) * h);
    for (size_t i = 0; i < lit.size(); ++i) lit[i] = rgba[i * 4];
    return lit;
  }

  // k = taps (clamped to the edge) whose stored depth passes ref <= stored.
  static int litTaps(int w, int h, const std::vector<float>& depth, float ref, int x, int y) {
    int k = 0;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int sx = std::clamp(x + dx, 0, w - 1), sy = std::clamp(y + dy, 0, h - 1);
        k += ref <= depth[static_cast<size_t>(sy) * w + sx] ? 1 : 0;
      }
    return k;
  }
};

TEST_F(Pcf, HalfShadowedMapGivesThirdsAtTheEdge) {
  const int w = 8, h = 4;
  std::vector<float> depth(w * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) depth[y * w + x] = x < 4 ? 0.25f : 0.75f;  // occluder on the left half
  const auto lit = run(w, h, depth, 0.5f);
  const float expected[8] = {0, 0, 0, 3.0f / 9, 6.0f / 9, 1, 1, 1};
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) EXPECT_NEAR(lit[y * w + x], expected[x], 1e-6f) << "at " << x << "," << y;
}

TEST_F(Pcf, RandomMapGivesExactlyKNinths) {
  const int w = 32, h = 24;
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::vector<float> depth(w * h);
  for (float& d : depth) d = u(rng);
  for (float ref : {0.2f, 0.5f, 0.8f}) {
    const auto lit = run(w, h, depth, ref);
    int seen[10] = {};
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const int k = litTaps(w, h, depth, ref, x, y);
        ++seen[k];
        ASSERT_NEAR(lit[y * w + x], k / 9.0f, 1e-6f) << "at " << x << "," << y << " ref " << ref;
      }
    int distinct = 0;
    for (int n : seen) distinct += n > 0;
    EXPECT_GE(distinct, 6) << "the map should exercise most fractions";
  }
}

// A stored depth equal to the reference passes (ref <= stored, as shadowLookup on the CPU has it):
// a surface at exactly the depth it wrote is lit. Depths of three exact binary fractions, so
// equality really happens at a third of the taps.
TEST_F(Pcf, AStoredDepthEqualToTheReferenceIsLit) {
  const int w = 16, h = 12;
  std::mt19937 rng(3);
  const float levels[3] = {0.25f, 0.5f, 0.75f};
  std::vector<float> depth(w * h);
  for (float& d : depth) d = levels[rng() % 3];
  const float ref = 0.5f;
  const auto lit = run(w, h, depth, ref);
  int allLit = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const int k = litTaps(w, h, depth, ref, x, y);
      allLit += k == 9;
      ASSERT_NEAR(lit[y * w + x], k / 9.0f, 1e-6f) << "at " << x << "," << y;
    }
  EXPECT_LT(allLit, w * h / 4) << "most pixels should see a tap at 0.25";
}

}  // namespace
}  // namespace ew
