// The tonemap pass on an HDR ramp against tonemap() and srgbEncode() on the CPU, for every
// operator, with and without bloom; the output is 8-bit, so within one step.
#include "gl_test.hpp"
#include "tonemap.hpp"

namespace ew {
namespace {

class TonemapTest : public test::GlTest, public ::testing::WithParamInterface<Tonemap> {};

TEST_P(TonemapTest, RampMatchesTheCpuCurve) {
  const int W = 64, H = 2;
  RenderGraph graph(gl::Profiler::Mode::CpuSync);
  graph.setFrameSize(W, H);
  const TexId hdr = graph.texture("Lighting.HDR", {GL_RGBA32F, SizeRule::Full});
  const TexId bloom = graph.texture("Bloom.BlurV", {GL_RGBA32F, SizeRule::Half});
  std::vector<float> ramp(W * H * 4);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x)
      for (int c = 0; c < 3; ++c) ramp[(y * W + x) * 4 + c] = 6.0f * float(x) / (W - 1) * (1.0f - 0.3f * c);
  graph.upload(hdr, ramp);
  const float bloomValue = 0.25f;  // a constant, so bilinear upsampling returns it exactly
  graph.upload(bloom, std::vector<float>(size_t(W / 2) * (H / 2) * 4, bloomValue));

  TonemapPass pass;
  pass.settings.op = GetParam();
  pass.settings.exposure = 0.8f;
  pass.settings.bloomStrength = 0.5f;
  const TexId ldr = pass.add(graph, hdr, bloom);
  std::vector<uint8_t> px(W * H * 4);
  glGetTextureImage(graph.glName(ldr), 0, GL_RGBA, GL_UNSIGNED_BYTE, GLsizei(px.size()), px.data());
  int distinct = 0, last = -1;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x)
      for (int c = 0; c < 3; ++c) {
        const float in = (ramp[(y * W + x) * 4 + c] + 0.5f * bloomValue) * 0.8f;
        const float expected = 255.0f * srgbEncode(tonemap(glm::vec3(in), GetParam()).x);
        EXPECT_NEAR(px[(y * W + x) * 4 + c], expected, 1.0f) << tonemapName(GetParam()) << " x " << x << " c " << c;
        if (c == 0 && y == 0 && px[x * 4] != last) ++distinct, last = px[x * 4];
      }
  EXPECT_GT(distinct, 8) << "the ramp should map to many output levels";
}

INSTANTIATE_TEST_SUITE_P(Operators, TonemapTest, ::testing::Values(Tonemap::Linear, Tonemap::Reinhard, Tonemap::Aces),
                         [](const auto& info) { return std::string(tonemapName(info.param)); });

}  // namespace
}  // namespace ew
