// The bloom chain against a CPU version of each step: the 4x4 block mean (over the pixels a
// block holds where the frame's size is no multiple of 4) + the soft-knee bright pass, then the
// 5-tap Gaussian along x, then along y, with edge clamping; at a size 4 divides and at two it
// does not (remainders 3 and 1, 2 and 2).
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
  pass.settings.knee = 0.4f;
  pass.settings.sigma = 1.3f;
  const BloomOut out = pass.add(graph, hdr);
  const int hw = (W + 3) / 4, hh = (H + 3) / 4;  // rounded up: the last pixels have a texel too
  ASSERT_EQ(graph.size(out.bright), glm::ivec2(hw, hh));

  Rgb bright{hw, hh, std::vector<glm::vec3>(static_cast<size_t>(hw) * hh)};
  int dark = 0, inKnee = 0, above = 0;
  for (int y = 0; y < hh; ++y)
    for (int x = 0; x < hw; ++x) {
      glm::vec3 sum(0.0f);
      int n = 0;
      for (int j = 4 * y; j < std::min(4 * y + 4, H); ++j)
        for (int i = 4 * x; i < std::min(4 * x + 4, W); ++i) sum += input.clamped(i, j), ++n;
      const glm::vec3 mean = sum / float(n);
      const float l = luminance(mean);
      bright.at(x, y) = brightPass(mean, 1.0f, 0.4f);
      dark += l <= 0.6f, inKnee += l > 0.6f && l < 1.4f, above += l >= 1.4f;
    }
  const Rgb gpuBright = fromRGBA(graph.readRGBA(out.bright), hw, hh);
  expectNear(gpuBright, bright, "Bloom.Bright");
  // The input is made so the block means fall on all three parts of the curve.
  EXPECT_GT(dark, 0) << "the threshold should remove some texels";
  EXPECT_GT(inKnee, 0) << "some texels should fall in the knee";
  EXPECT_GT(above, 0) << "some texels should be above the knee";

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

INSTANTIATE_TEST_SUITE_P(Sizes, Bloom, ::testing::Values(std::pair{32, 24}, std::pair{31, 17}, std::pair{30, 18}));

}  // namespace
}  // namespace ew
