// The bloom chain against a CPU version of each step: 2x2 mean + threshold, then the 5-tap
// Gaussian along x, then along y, with edge clamping; at an even and an odd frame size.
#include <random>

#include "bloom.hpp"
#include "gl_test.hpp"
#include "shading.hpp"

namespace ew {
namespace {

struct Rgb {
  int w = 0, h = 0;
  std::vector<glm::vec3> px;
  glm::vec3& at(int x, int y) { return px[static_cast<size_t>(y) * w + x]; }
  glm::vec3 clamped(int x, int y) const {
    return px[static_cast<size_t>(std::clamp(y, 0, h - 1)) * w + std::clamp(x, 0, w - 1)];
  }
};

Rgb fromRGBA(const std::vector<float>& v, int w, int h) {
  Rgb r{w, h, std::vector<glm::vec3>(static_cast<size_t>(w) * h)};
  for (size_t i = 0; i < r.px.size(); ++i) r.px[i] = {v[i * 4], v[i * 4 + 1], v[i * 4 + 2]};
  return r;
}

Rgb blur(const Rgb& in, int dx, int dy, const std::array<float, 3>& wt) {
  Rgb out{in.w, in.h, std::vector<glm::vec3>(in.px.size())};
  for (int y = 0; y < in.h; ++y)
    for (int x = 0; x < in.w; ++x) {
      glm::vec3 s = in.clamped(x, y) * wt[0];
      for (int i = 1; i <= 2; ++i) s += (in.clamped(x + i * dx, y + i * dy) + in.clamped(x - i * dx, y - i * dy)) * wt[i];
      out.at(x, y) = s;
    }
  return out;
}

void expectNear(const Rgb& gpu, const Rgb& cpu, const char* what) {
  ASSERT_EQ(gpu.px.size(), cpu.px.size());
  int nonzero = 0;
  for (size_t i = 0; i < gpu.px.size(); ++i)
    for (int c = 0; c < 3; ++c) {
      // RGBA16F storage: 11 significant bits, so 1e-3 relative.
      EXPECT_TRUE(test::near(gpu.px[i][c], cpu.px[i][c], 1e-3f, 1e-4f)) << what << " texel " << i << " channel " << c;
      nonzero += cpu.px[i][c] > 0;
    }
  EXPECT_GT(nonzero, 0) << what << " should not be all black";
}

class Bloom : public test::GlTest, public ::testing::WithParamInterface<std::pair<int, int>> {};

TEST_P(Bloom, EachStepMatchesTheCpu) {
  const auto [W, H] = GetParam();
  RenderGraph graph(gl::Profiler::Mode::CpuSync);
  graph.setFrameSize(W, H);
  const TexId hdr = graph.texture("Lighting.HDR", {GL_RGBA16F, SizeRule::Full});
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::vector<float> data(static_cast<size_t>(W) * H * 4);
  for (size_t i = 0; i < data.size(); ++i) data[i] = (i % 4 == 3) ? 1.0f : (u(rng) < 0.15f ? 8.0f * u(rng) : 0.6f * u(rng));
  graph.upload(hdr, data);
  const Rgb input = fromRGBA(graph.readRGBA(hdr), W, H);  // as stored, in half floats

  BloomPass pass;
  pass.settings.threshold = 1.0f;
  pass.settings.sigma = 1.3f;
  const BloomOut out = pass.add(graph, hdr);
  const int hw = (W + 1) / 2, hh = (H + 1) / 2;
  ASSERT_EQ(graph.size(out.bright), glm::ivec2(hw, hh));

  Rgb bright{hw, hh, std::vector<glm::vec3>(static_cast<size_t>(hw) * hh)};
  for (int y = 0; y < hh; ++y)
    for (int x = 0; x < hw; ++x) {
      const glm::vec3 mean = (input.clamped(2 * x, 2 * y) + input.clamped(2 * x + 1, 2 * y) +
                              input.clamped(2 * x, 2 * y + 1) + input.clamped(2 * x + 1, 2 * y + 1)) * 0.25f;
      bright.at(x, y) = brightPass(mean, 1.0f);
    }
  const Rgb gpuBright = fromRGBA(graph.readRGBA(out.bright), hw, hh);
  expectNear(gpuBright, bright, "Bloom.Bright");
  int dark = 0;
  for (const auto& p : bright.px) dark += p == glm::vec3(0.0f);
  EXPECT_GT(dark, 0) << "the threshold should remove some texels";

  // Each blur step from the GPU's own input, so the half-float rounding does not accumulate.
  const auto wt = gaussianWeights5(1.3f);
  const Rgb gpuH = fromRGBA(graph.readRGBA(out.blurH), hw, hh);
  expectNear(gpuH, blur(gpuBright, 1, 0, wt), "Bloom.BlurH");
  expectNear(fromRGBA(graph.readRGBA(out.blurV), hw, hh), blur(gpuH, 0, 1, wt), "Bloom.BlurV");
  // And the whole chain is the full 5x5 kernel (separable: the outer product of the weights).
  Rgb full{hw, hh, std::vector<glm::vec3>(bright.px.size())};
  for (int y = 0; y < hh; ++y)
    for (int x = 0; x < hw; ++x) {
      glm::vec3 s(0.0f);
      for (int j = -2; j <= 2; ++j)
        for (int i = -2; i <= 2; ++i) s += bright.clamped(x + i, y + j) * wt[std::abs(i)] * wt[std::abs(j)];
      full.at(x, y) = s;
    }
  const Rgb gpuV = fromRGBA(graph.readRGBA(out.blurV), hw, hh);
  for (size_t i = 0; i < full.px.size(); ++i)
    for (int c = 0; c < 3; ++c) EXPECT_TRUE(test::near(gpuV.px[i][c], full.px[i][c], 3e-3f, 3e-4f)) << "5x5 at " << i;
}

INSTANTIATE_TEST_SUITE_P(Sizes, Bloom, ::testing::Values(std::pair{32, 24}, std::pair{31, 17}));

}  // namespace
}  // namespace ew
