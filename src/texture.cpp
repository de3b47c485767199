#include "texture.hpp"

#include <algorithm>
#include <stdexcept>

namespace ew {

GLenum compressedFormat(const DdsImage& image, bool srgb) {
  if (image.format == BlockFormat::Dxt5) return GL_COMPRESSED_RGBA_S3TC_DXT5_EXT;
  return srgb ? GL_COMPRESSED_SRGB_S3TC_DXT1_EXT : GL_COMPRESSED_RGB_S3TC_DXT1_EXT;
}

float maxAnisotropy() {
  if (!epoxy_has_gl_extension("GL_ARB_texture_filter_anisotropic") && !epoxy_has_gl_extension("GL_EXT_texture_filter_anisotropic"))
    return 1.0f;
  float a = 1.0f;
  glGetFloatv(GL_MAX_TEXTURE_MAX_ANISOTROPY, &a);
  return std::max(a, 1.0f);
}

GpuTexture::GpuTexture(const ImageData& image, std::string_view label) : texture_(gl::createTexture(GL_TEXTURE_2D, label)) {
  const GLuint t = texture_.id();
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  if (image.dds) {
    const DdsImage& d = *image.dds;
    format_ = compressedFormat(d, image.srgb);
    width_ = d.width, height_ = d.height, levels_ = d.levels;
    glTextureStorage2D(t, levels_, format_, width_, height_);
    for (int l = 0; l < levels_; ++l) {
      const int w = std::max(1, width_ >> l), h = std::max(1, height_ >> l);
      glCompressedTextureSubImage2D(t, l, 0, 0, w, h, format_, static_cast<GLsizei>(levelBytes(d.format, w, h)),
                                    d.blocks().data() + levelOffset(d, l));
    }
  } else {
    if (image.width <= 0 || image.height <= 0 || image.rgba.size() != size_t(image.width) * size_t(image.height) * 4)
      throw std::logic_error("texture '" + image.name + "': RGBA8 data does not match its size");
    format_ = image.srgb ? GL_SRGB8_ALPHA8 : GL_RGBA8;
    width_ = image.width, height_ = image.height, levels_ = fullMipCount(width_, height_);
    glTextureStorage2D(t, levels_, format_, width_, height_);
    glTextureSubImage2D(t, 0, 0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, image.rgba.data());
    glGenerateTextureMipmap(t);
  }
  measure();
}

GpuTexture::GpuTexture(const uint8_t rgba[4], std::string_view label) : texture_(gl::createTexture(GL_TEXTURE_2D, label)) {
  width_ = height_ = levels_ = 1;
  glTextureStorage2D(texture_.id(), 1, GL_RGBA8, 1, 1);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTextureSubImage2D(texture_.id(), 0, 0, 0, 1, 1, GL_RGBA, GL_UNSIGNED_BYTE, rgba);
  measure();
}

void GpuTexture::measure() {
  gpuBytes_ = rgba8Bytes_ = 0;
  for (int l = 0; l < levels_; ++l) {
    const GLint w = std::max(1, width_ >> l), h = std::max(1, height_ >> l);
    rgba8Bytes_ += static_cast<size_t>(w) * static_cast<size_t>(h) * 4;
    GLint compressed = GL_FALSE, bytes = 0;
    glGetTextureLevelParameteriv(texture_.id(), l, GL_TEXTURE_COMPRESSED, &compressed);
    if (compressed)
      glGetTextureLevelParameteriv(texture_.id(), l, GL_TEXTURE_COMPRESSED_IMAGE_SIZE, &bytes);
    else
      bytes = w * h * 4;  // RGBA8 and SRGB8_ALPHA8, the only uncompressed formats made here
    gpuBytes_ += static_cast<size_t>(bytes);
  }
}

}  // namespace ew
