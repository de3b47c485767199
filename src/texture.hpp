// Material textures on the GPU, from the loaders' images: a DDS goes up block-compressed with its
// own mip chain (glCompressedTextureSubImage2D, level by level, from the mapped file when it is
// one, never decoded on the CPU); RGBA8 gets its mips from the driver. Colour maps are sRGB-decoded by the sampler. The memory each
// texture takes is read back from the driver (GL_TEXTURE_COMPRESSED_IMAGE_SIZE), beside what the
// same levels would take as RGBA8, for the overlay's and --stats' texture figures.
#pragma once
#include <string_view>

#include "gl/gl.hpp"
#include "scene_data.hpp"

namespace ew {

class GpuTexture {
public:
  GpuTexture(const ImageData& image, std::string_view label);
  // A 1x1 texture holding one RGBA8 value (the stand-in for a map a material lacks).
  GpuTexture(const uint8_t rgba[4], std::string_view label);

  GLuint id() const { return texture_.id(); }
  GLenum format() const { return format_; }
  int width() const { return width_; }
  int height() const { return height_; }
  int levels() const { return levels_; }
  size_t gpuBytes() const { return gpuBytes_; }      // as the driver reports it, all levels
  size_t rgba8Bytes() const { return rgba8Bytes_; }  // the same levels as uncompressed RGBA8

private:
  void measure();
  gl::Texture texture_;
  GLenum format_ = GL_RGBA8;
  int width_ = 0, height_ = 0, levels_ = 0;
  size_t gpuBytes_ = 0, rgba8Bytes_ = 0;
};

// The GL internal format a DDS image is uploaded in: DXT1 (sRGB when it holds colour) or DXT5.
GLenum compressedFormat(const DdsImage& image, bool srgb);

// The driver's largest anisotropy (1 when it has none).
float maxAnisotropy();

}  // namespace ew
