// DDS textures on the GPU: every mip level goes up block-compressed, byte for byte as the file
// holds it (read back with glGetCompressedTextureImage), the driver decodes the blocks as
// libsquish does, and the memory figures are the driver's own.
#include <filesystem>
#include <random>

#include <unistd.h>

#include "file_io.hpp"
#include "gl_test.hpp"
#include "texture.hpp"
#include "textures.hpp"

namespace ew {
namespace {

class Textures : public test::GlTest {};

TEST_F(Textures, DdsLevelsGoUpCompressedAndDecodeAsTheCpuDoes) {
  const int size = 64;
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::vector<glm::vec3> colour(size * size), normals(size * size);
  std::vector<float> grey(size * size);
  for (int i = 0; i < size * size; ++i) {
    const float x = static_cast<float>(i % size) / size, y = static_cast<float>(i / size) / size;
    colour[i] = glm::vec3(0.5f + 0.5f * std::sin(9 * x), y, u(rng) * 0.3f);
    normals[i] = glm::normalize(glm::vec3(0.4f * std::sin(7 * y), 0.3f * std::cos(5 * x), 1.0f));
    grey[i] = 0.5f + 0.4f * std::sin(6 * x + 3 * y);
  }
  struct Case {
    DdsImage dds;
    bool srgb;
    GLenum format;
  };
  const Case cases[] = {{bake::compressColour(colour, size, true, 1), true, GL_COMPRESSED_SRGB_S3TC_DXT1_EXT},
                        {bake::compressGrey(grey, size, 1), false, GL_COMPRESSED_RGB_S3TC_DXT1_EXT},
                        {bake::compressNormalMap(normals, size, 1), false, GL_COMPRESSED_RGBA_S3TC_DXT5_EXT},
                        {bake::compressHeight(grey, size, 1), false, GL_COMPRESSED_RGBA_S3TC_DXT5_EXT}};
  for (const Case& c : cases) {
    ImageData img;
    img.name = "test.dds";
    img.dds = c.dds;
    img.srgb = c.srgb;
    const GpuTexture t(img, "Test.Dds");
    EXPECT_EQ(t.format(), c.format);
    ASSERT_EQ(t.levels(), fullMipCount(size, size));
    size_t bytes = 0, rgba8 = 0;
    for (int l = 0; l < t.levels(); ++l) {
      const int w = std::max(1, size >> l), h = std::max(1, size >> l);
      const size_t n = levelBytes(c.dds.format, w, h);
      bytes += n, rgba8 += size_t(w) * h * 4;
      std::vector<uint8_t> stored(n);
      glGetCompressedTextureImage(t.id(), l, static_cast<GLsizei>(n), stored.data());
      EXPECT_TRUE(std::equal(stored.begin(), stored.end(), c.dds.data.begin() + static_cast<std::ptrdiff_t>(levelOffset(c.dds, l))))
          << "level " << l << " should hold the file's blocks unchanged";
      // The driver's decode against libsquish's: S3TC leaves the rounding of the 1/3 and 2/3
      // colours to the decoder, so within 2 levels. An sRGB texture reads back still encoded.
      std::vector<uint8_t> gpu(size_t(w) * h * 4);
      glPixelStorei(GL_PACK_ALIGNMENT, 1);
      glGetTextureImage(t.id(), l, GL_RGBA, GL_UNSIGNED_BYTE, static_cast<GLsizei>(gpu.size()), gpu.data());
      const std::vector<uint8_t> cpu = bake::decompressLevel(c.dds, l);
      ASSERT_EQ(cpu.size(), gpu.size());
      int worst = 0;
      for (size_t i = 0; i < gpu.size(); ++i) worst = std::max(worst, std::abs(int(gpu[i]) - int(cpu[i])));
      EXPECT_LE(worst, 2) << "level " << l;
    }
    EXPECT_EQ(t.gpuBytes(), bytes);
    EXPECT_EQ(t.rgba8Bytes(), rgba8);
  }
}

// A wide DDS: its height reaches 1 four levels before its width does, and those last levels
// (4x1, 2x1, 1x1) are still one block each. Every level must go up whole (any bytes are valid
// DXT1 blocks), with no GL error.
TEST_F(Textures, ANonSquareDdsKeepsEveryLevel) {
  DdsImage d{BlockFormat::Dxt1, false, 64, 4, fullMipCount(64, 4), {}};
  ASSERT_EQ(d.levels, 7);  // 64x4, 32x2, 16x1, 8x1, 4x1, 2x1, 1x1
  d.data.resize(levelOffset(d, d.levels));
  ASSERT_EQ(d.data.size(), size_t(8) * (16 + 8 + 4 + 2 + 1 + 1 + 1));
  for (size_t i = 0; i < d.data.size(); ++i) d.data[i] = static_cast<uint8_t>(i * 131 + 7);
  ImageData img;
  img.name = "wide.dds";
  img.dds = d;
  while (glGetError() != GL_NO_ERROR) {}
  const GpuTexture t(img, "Test.WideDds");
  EXPECT_EQ(glGetError(), static_cast<GLenum>(GL_NO_ERROR));
  ASSERT_EQ(t.levels(), 7);
  for (int l = 0; l < t.levels(); ++l) {
    GLint w = 0, h = 0;
    glGetTextureLevelParameteriv(t.id(), l, GL_TEXTURE_WIDTH, &w);
    glGetTextureLevelParameteriv(t.id(), l, GL_TEXTURE_HEIGHT, &h);
    EXPECT_EQ(w, std::max(1, 64 >> l)) << "level " << l;
    EXPECT_EQ(h, std::max(1, 4 >> l)) << "level " << l;
    const size_t n = levelBytes(d.format, w, h);
    std::vector<uint8_t> stored(n);
    glGetCompressedTextureImage(t.id(), l, static_cast<GLsizei>(n), stored.data());
    EXPECT_TRUE(std::equal(stored.begin(), stored.end(), d.data.begin() + static_cast<std::ptrdiff_t>(levelOffset(d, l))))
        << "level " << l << " should hold the file's blocks unchanged";
  }
  EXPECT_EQ(t.gpuBytes(), d.data.size());
}

// A DDS file as the scene loader takes it: mapped, its levels handed to GL from the mapping,
// byte for byte the file's.
TEST_F(Textures, AMappedDdsGoesUpFromTheMapping) {
  DdsImage d{BlockFormat::Dxt5, true, 32, 8, fullMipCount(32, 8), {}};
  d.data.resize(levelOffset(d, d.levels));
  for (size_t i = 0; i < d.data.size(); ++i) d.data[i] = static_cast<uint8_t>(i * 37 + 11);
  const auto path = std::filesystem::temp_directory_path() / ("ew-mapped-" + std::to_string(::getpid()) + ".dds");
  std::string error;
  ASSERT_TRUE(writeFileAtomic(path, encodeDds(d), error)) << error;
  ImageData img;
  img.name = "mapped.dds";
  img.dds.emplace();
  ASSERT_EQ(mapDdsFile(path, *img.dds, error), DdsMap::Mapped) << error;
  std::filesystem::remove(path);  // the mapping keeps the file's pages
  ASSERT_TRUE(img.dds->data.empty());
  const GpuTexture t(img, "Test.MappedDds");
  ASSERT_EQ(t.levels(), d.levels);
  for (int l = 0; l < t.levels(); ++l) {
    const size_t n = levelBytes(d.format, std::max(1, 32 >> l), std::max(1, 8 >> l));
    std::vector<uint8_t> stored(n);
    glGetCompressedTextureImage(t.id(), l, static_cast<GLsizei>(n), stored.data());
    EXPECT_TRUE(std::equal(stored.begin(), stored.end(), d.data.begin() + static_cast<std::ptrdiff_t>(levelOffset(d, l))))
        << "level " << l << " should hold the file's blocks unchanged";
  }
}

TEST_F(Textures, Rgba8GetsAFullMipChain) {
  ImageData img;
  img.name = "test.png";
  img.width = 20, img.height = 6;
  img.rgba.assign(20 * 6 * 4, 200);
  const GpuTexture t(img, "Test.Rgba8");
  EXPECT_EQ(t.format(), GL_RGBA8);
  EXPECT_EQ(t.levels(), 5);  // 20x6, 10x3, 5x1, 2x1, 1x1
  EXPECT_EQ(t.gpuBytes(), t.rgba8Bytes());
  EXPECT_EQ(t.rgba8Bytes(), size_t(4) * (120 + 30 + 5 + 2 + 1));
}

}  // namespace
}  // namespace ew
