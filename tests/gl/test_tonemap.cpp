// The tonemap pass on an HDR ramp against tonemap() and srgbEncode() on the CPU, for every
// operator, with and without bloom; the output is 8-bit, so within one step.
#include <random>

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
  const TexId bloom = graph.texture("Bloom.BlurV", {GL_RGBA32F, SizeRule::Quarter});
  std::vector<float> ramp(W * H * 4);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x)
      for (int c = 0; c < 3; ++c) ramp[(y * W + x) * 4 + c] = 6.0f * float(x) / (W - 1) * (1.0f - 0.3f * c);
  graph.upload(hdr, ramp);
  const float bloomValue = 0.25f;  // a constant, so bilinear upsampling returns it exactly
  graph.upload(bloom, std::vector<float>(size_t(graph.size(bloom).x) * graph.size(bloom).y * 4, bloomValue));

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

// The composite with a bloom texture that varies texel to texel: each pixel must get the bloom
// texture sampled bilinearly at its own centre, (p + 0.5) / 4 in quarter-size texels, clamped at
// the edges; at a size 4 divides and at one it does not (where the quarter size rounds up).
class BloomComposite : public test::GlTest, public ::testing::WithParamInterface<std::pair<int, int>> {};

TEST_P(BloomComposite, MatchesACpuBilinearUpsample) {
  const auto [W, H] = GetParam();
  RenderGraph graph(gl::Profiler::Mode::CpuSync);
  graph.setFrameSize(W, H);
  const TexId hdr = graph.texture("Lighting.HDR", {GL_RGBA32F, SizeRule::Full});
  const TexId bloom = graph.texture("Bloom.BlurV", {GL_RGBA32F, SizeRule::Quarter});
  const glm::ivec2 hs = graph.size(bloom);
  ASSERT_EQ(hs, glm::ivec2((W + 3) / 4, (H + 3) / 4));
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::vector<float> hdrData(size_t(W) * H * 4, 1.0f), bloomData(size_t(hs.x) * hs.y * 4, 1.0f);
  for (size_t i = 0; i < hdrData.size(); ++i)
    if (i % 4 != 3) hdrData[i] = 0.3f * u(rng);
  for (size_t i = 0; i < bloomData.size(); ++i)
    if (i % 4 != 3) bloomData[i] = 1.5f * u(rng);
  graph.upload(hdr, hdrData);
  graph.upload(bloom, bloomData);

  TonemapPass pass;
  pass.settings.op = Tonemap::Linear;  // so the output is the composite itself, sRGB-encoded
  pass.settings.exposure = 1.0f;
  pass.settings.bloomStrength = 0.5f;
  const TexId ldr = pass.add(graph, hdr, bloom);
  std::vector<uint8_t> px(size_t(W) * H * 4);
  glGetTextureImage(graph.glName(ldr), 0, GL_RGBA, GL_UNSIGNED_BYTE, GLsizei(px.size()), px.data());
  const auto texel = [&](int x, int y, int c) {
    x = std::clamp(x, 0, hs.x - 1), y = std::clamp(y, 0, hs.y - 1);
    return bloomData[(size_t(y) * hs.x + x) * 4 + c];
  };
  int checked = 0;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const glm::vec2 t = (glm::vec2(x, y) + 0.5f) / 4.0f - 0.5f;  // in texel-centre coordinates
      const glm::ivec2 i0(glm::floor(t));
      const glm::vec2 f = t - glm::floor(t);
      for (int c = 0; c < 3; ++c) {
        const float b = (1 - f.x) * (1 - f.y) * texel(i0.x, i0.y, c) + f.x * (1 - f.y) * texel(i0.x + 1, i0.y, c) +
                        (1 - f.x) * f.y * texel(i0.x, i0.y + 1, c) + f.x * f.y * texel(i0.x + 1, i0.y + 1, c);
        const float in = hdrData[(size_t(y) * W + x) * 4 + c] + 0.5f * b;
        const float expected = 255.0f * srgbEncode(std::min(in, 1.0f));
        ASSERT_NEAR(px[(size_t(y) * W + x) * 4 + c], expected, 1.0f) << "pixel " << x << "," << y << " channel " << c;
        ++checked;
      }
    }
  EXPECT_EQ(checked, W * H * 3);
}

INSTANTIATE_TEST_SUITE_P(Sizes, BloomComposite, ::testing::Values(std::pair{32, 24}, std::pair{31, 17}));

INSTANTIATE_TEST_SUITE_P(Operators, TonemapTest, ::testing::Values(Tonemap::Linear, Tonemap::Reinhard, Tonemap::Aces),
                         [](const auto& info) { return std::string(tonemapName(info.param)); });

}  // namespace
}  // namespace ew
