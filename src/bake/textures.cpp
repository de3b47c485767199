#include "textures.hpp"

#include <squish.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <thread>

#include "shading.hpp"

namespace ew::bake {

namespace {
// Compresses RGBA8 levels into one DDS, block rows in parallel (each row of 4x4 blocks is
// independent, so the result does not depend on the thread count).
DdsImage compress(const std::vector<std::vector<uint8_t>>& levels, int size, BlockFormat format, bool normalMap, int threads,
                  float* metric) {
  DdsImage img{format, normalMap, size, size, static_cast<int>(levels.size()), {}};
  img.data.resize(levelOffset(img, img.levels));
  const int flags = (format == BlockFormat::Dxt1 ? squish::kDxt1 : squish::kDxt5) | squish::kColourClusterFit;
  for (int l = 0; l < img.levels; ++l) {
    const int s = std::max(1, size >> l);
    uint8_t* out = img.data.data() + levelOffset(img, l);
    const int rows = (s + 3) / 4;
    const size_t rowBytes = static_cast<size_t>((s + 3) / 4) * static_cast<size_t>(blockBytes(format));
    std::atomic<int> next{0};
    const auto work = [&] {
      std::vector<uint8_t> strip;
      for (int r; (r = next.fetch_add(1)) < rows;) {
        // A strip of 4 pixel rows (fewer at the bottom of a tiny level).
        const int h = std::min(4, s - r * 4);
        strip.assign(levels[static_cast<size_t>(l)].begin() + static_cast<std::ptrdiff_t>(r) * 4 * s * 4,
                     levels[static_cast<size_t>(l)].begin() + (static_cast<std::ptrdiff_t>(r) * 4 + h) * s * 4);
        squish::CompressImage(strip.data(), s, h, out + static_cast<size_t>(r) * rowBytes, flags, metric);
      }
    };
    std::vector<std::thread> pool;
    for (int t = 1; t < std::max(threads, 1) && rows > 8; ++t) pool.emplace_back(work);
    work();
    for (auto& t : pool) t.join();
  }
  return img;
}

template <class T>
std::vector<std::vector<T>> mipChain(const std::vector<T>& top, int size, T (*finish)(T)) {
  std::vector<std::vector<T>> levels{top};
  for (int s = size; s > 1; s /= 2) {
    const std::vector<T>& prev = levels.back();
    const int h = s / 2;
    std::vector<T> next(static_cast<size_t>(h) * static_cast<size_t>(h));
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < h; ++x) {
        const auto at = [&](int xx, int yy) { return prev[static_cast<size_t>(yy) * static_cast<size_t>(s) + static_cast<size_t>(xx)]; };
        next[static_cast<size_t>(y) * static_cast<size_t>(h) + static_cast<size_t>(x)] =
            finish((at(2 * x, 2 * y) + at(2 * x + 1, 2 * y) + at(2 * x, 2 * y + 1) + at(2 * x + 1, 2 * y + 1)) * 0.25f);
      }
    levels.push_back(std::move(next));
  }
  return levels;
}

uint8_t unorm8(float v) { return static_cast<uint8_t>(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f)); }
glm::vec3 renormalise(glm::vec3 n) {
  const float l = glm::length(n);
  return l > 0.0f ? n / l : glm::vec3(0, 0, 1);
}
glm::vec3 same3(glm::vec3 v) { return v; }
float same1(float v) { return v; }
}  // namespace

DdsImage compressNormalMap(const std::vector<glm::vec3>& normals, int size, int threads, size_t* mirrored) {
  if (mirrored) *mirrored = static_cast<size_t>(std::count_if(normals.begin(), normals.end(), [](glm::vec3 n) { return n.z < 0.0f; }));
  std::vector<std::vector<uint8_t>> rgba;
  for (const auto& level : mipChain(normals, size, renormalise)) {
    std::vector<uint8_t> px(level.size() * 4);
    for (size_t i = 0; i < level.size(); ++i) {
      px[i * 4 + 0] = 255;
      px[i * 4 + 1] = unorm8(level[i].y * 0.5f + 0.5f);
      px[i * 4 + 2] = 0;
      px[i * 4 + 3] = unorm8(level[i].x * 0.5f + 0.5f);
    }
    rgba.push_back(std::move(px));
  }
  float greenOnly[3] = {0.0f, 1.0f, 0.0f};
  return compress(rgba, size, BlockFormat::Dxt5, true, threads, greenOnly);
}

DdsImage compressColour(const std::vector<glm::vec3>& linear, int size, bool srgb, int threads) {
  std::vector<std::vector<uint8_t>> rgba;
  for (const auto& level : mipChain(linear, size, same3)) {
    std::vector<uint8_t> px(level.size() * 4);
    for (size_t i = 0; i < level.size(); ++i) {
      for (int c = 0; c < 3; ++c) px[i * 4 + static_cast<size_t>(c)] = unorm8(srgb ? srgbEncode(level[i][c]) : level[i][c]);
      px[i * 4 + 3] = 255;
    }
    rgba.push_back(std::move(px));
  }
  return compress(rgba, size, BlockFormat::Dxt1, false, threads, nullptr);
}

DdsImage compressGrey(const std::vector<float>& values, int size, int threads) {
  std::vector<glm::vec3> rgb(values.size());
  for (size_t i = 0; i < values.size(); ++i) rgb[i] = glm::vec3(values[i]);
  return compressColour(rgb, size, false, threads);
}

DdsImage compressHeight(const std::vector<float>& values, int size, int threads) {
  std::vector<std::vector<uint8_t>> rgba;
  for (const auto& level : mipChain(values, size, same1)) {
    std::vector<uint8_t> px(level.size() * 4);
    for (size_t i = 0; i < level.size(); ++i) px[i * 4] = px[i * 4 + 1] = px[i * 4 + 2] = px[i * 4 + 3] = unorm8(level[i]);
    rgba.push_back(std::move(px));
  }
  return compress(rgba, size, BlockFormat::Dxt5, false, threads, nullptr);
}

std::vector<uint8_t> decompressLevel(const DdsImage& image, int level) {
  const int w = std::max(1, image.width >> level), h = std::max(1, image.height >> level);
  std::vector<uint8_t> rgba(static_cast<size_t>(w) * static_cast<size_t>(h) * 4);
  squish::DecompressImage(rgba.data(), w, h, image.data.data() + levelOffset(image, level),
                          image.format == BlockFormat::Dxt1 ? squish::kDxt1 : squish::kDxt5);
  return rgba;
}

glm::vec3 decodeNormal(const uint8_t* p) {
  const float x = p[3] / 255.0f * 2.0f - 1.0f, y = p[1] / 255.0f * 2.0f - 1.0f;
  return glm::vec3(x, y, std::sqrt(std::clamp(1.0f - x * x - y * y, 0.0f, 1.0f)));
}

}  // namespace ew::bake
