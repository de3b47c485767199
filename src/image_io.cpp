#include "image_io.hpp"

#include <OpenImageIO/imageio.h>

#include <system_error>

namespace ew {

Image8 readbackLDR(const RenderGraph& graph, TexId ldr) {
  Image8 img;
  const glm::ivec2 s = graph.size(ldr);
  img.width = s.x;
  img.height = s.y;
  std::vector<uint8_t> bottomUp(static_cast<size_t>(s.x) * s.y * 4);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glGetTextureImage(graph.glName(ldr), 0, GL_RGBA, GL_UNSIGNED_BYTE, static_cast<GLsizei>(bottomUp.size()),
                    bottomUp.data());
  img.rgba.resize(bottomUp.size());
  const size_t row = static_cast<size_t>(s.x) * 4;
  for (int y = 0; y < s.y; ++y)
    std::copy_n(bottomUp.begin() + static_cast<std::ptrdiff_t>(row * (s.y - 1 - y)), row,
                img.rgba.begin() + static_cast<std::ptrdiff_t>(row * y));
  return img;
}

bool writeImage(const std::filesystem::path& path, const Image8& image, std::string& error) {
  namespace fs = std::filesystem;
  // Keep the extension on the temporary name: OpenImageIO picks the format from it.
  fs::path tmp = path;
  std::string name = path.stem().string();
  name.insert(0, 1, '.');
  tmp.replace_filename(name.append(".partial").append(path.extension().string()));
  auto out = OIIO::ImageOutput::create(path.string());
  if (!out) {
    error = path.string() + ": no image writer for this file type (" + OIIO::geterror() + ")";
    return false;
  }
  const OIIO::ImageSpec spec(image.width, image.height, 4, OIIO::TypeDesc::UINT8);
  bool ok = out->open(tmp.string(), spec) && out->write_image(OIIO::TypeDesc::UINT8, image.rgba.data());
  ok = out->close() && ok;
  if (!ok) {
    error = path.string() + ": " + out->geterror();
    std::error_code ec;
    fs::remove(tmp, ec);
    return false;
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    error = path.string() + ": " + ec.message();
    fs::remove(tmp, ec);
    return false;
  }
  return true;
}

}  // namespace ew
