// Golden images: a rendered RGBA8 frame against a committed PNG, on RGB only (alpha is constant).
// Two bounds, both tight enough that llvmpipe (bit-exact from run to run) passes with room to
// spare while a visible change fails:
//   - per pixel: at most kMaxOffPixels per mille of the pixels have a channel more than
//     kPixelLevels levels off (rasterisers may disagree on edge pixels);
//   - per region: the mean absolute difference over the worst 8x8 block stays under
//     kBlockMeanLevels (a faint glow removed or shifted shows up there, not per pixel).
// On failure the difference (amplified 16x) is written beside the test's working directory.
// With EDELWEISS_UPDATE_GOLDEN set, the golden is written instead and the test is skipped.
#pragma once
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>

#include "image_io.hpp"

namespace ew::test {

inline constexpr int kPixelLevels = 3;
inline constexpr double kMaxOffPixels = 1.0;  // per mille
inline constexpr double kBlockMeanLevels = 0.5;

struct GoldenDiff {
  int width = 0, height = 0;
  size_t offPixels = 0;     // pixels with a channel more than kPixelLevels off
  int largest = 0;          // largest channel difference
  double worstBlock = 0.0;  // mean absolute channel difference of the worst 8x8 block
  glm::ivec2 worstAt{0};
  std::vector<uint8_t> diff;  // RGBA, |difference| * 16
};

inline GoldenDiff compareRgb(const Image8& a, const std::vector<uint8_t>& b) {
  GoldenDiff d{a.width, a.height};
  d.diff.assign(a.rgba.size(), 255);
  std::vector<int> level(static_cast<size_t>(a.width) * a.height * 3);
  for (size_t p = 0; p < static_cast<size_t>(a.width) * a.height; ++p) {
    int worst = 0;
    for (int c = 0; c < 3; ++c) {
      const int v = std::abs(int(a.rgba[p * 4 + c]) - int(b[p * 4 + c]));
      level[p * 3 + c] = v;
      worst = std::max(worst, v);
      d.diff[p * 4 + c] = static_cast<uint8_t>(std::min(v * 16, 255));
    }
    d.largest = std::max(d.largest, worst);
    d.offPixels += worst > kPixelLevels;
  }
  for (int by = 0; by + 8 <= a.height; by += 4)
    for (int bx = 0; bx + 8 <= a.width; bx += 4) {
      double sum = 0;
      for (int y = by; y < by + 8; ++y)
        for (int x = bx; x < bx + 8; ++x)
          for (int c = 0; c < 3; ++c) sum += level[(static_cast<size_t>(y) * a.width + x) * 3 + c];
      if (sum / (64 * 3) > d.worstBlock) d.worstBlock = sum / (64 * 3), d.worstAt = {bx, by};
    }
  return d;
}

// Compares `img` with tests/golden/<name>.png; see the top of this file.
inline void expectMatchesGolden(const Image8& img, const std::string& name) {
  const std::filesystem::path golden = std::filesystem::path(EDELWEISS_GOLDEN_DIR) / (name + ".png");
  std::string error;
  if (std::getenv("EDELWEISS_UPDATE_GOLDEN")) {
    ASSERT_TRUE(writeImage(golden, img, error)) << error;
    GTEST_SKIP() << "wrote " << golden;
  }
  auto in = OIIO::ImageInput::open(golden.string());
  ASSERT_TRUE(in) << "cannot read " << golden << ": " << OIIO::geterror();
  ASSERT_EQ(in->spec().width, img.width) << golden;
  ASSERT_EQ(in->spec().height, img.height) << golden;
  std::vector<uint8_t> ref(img.rgba.size());
  ASSERT_TRUE(in->read_image(0, 0, 0, 4, OIIO::TypeDesc::UINT8, ref.data())) << golden;
  const GoldenDiff d = compareRgb(img, ref);
  const bool pixelsOk = d.offPixels * 1000.0 <= kMaxOffPixels * img.width * img.height;
  const bool blocksOk = d.worstBlock <= kBlockMeanLevels;
  if (!pixelsOk || !blocksOk) {
    std::string flat = name;  // "tour/bloom" -> tour_bloom.diff.png in the working directory
    std::replace(flat.begin(), flat.end(), '/', '_');
    const std::filesystem::path out = std::filesystem::absolute(flat + ".diff.png");
    writeImage(out, Image8{img.width, img.height, d.diff}, error);
    writeImage(std::filesystem::absolute(flat + ".actual.png"), img, error);
    ADD_FAILURE() << name << " differs from " << golden << ": " << d.offPixels << " pixels more than " << kPixelLevels
                  << " levels off (largest " << d.largest << "), worst 8x8 block " << d.worstBlock << " levels at "
                  << d.worstAt.x << "," << d.worstAt.y << " (top-down); difference image " << out;
  }
}

}  // namespace ew::test
