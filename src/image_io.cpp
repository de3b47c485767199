#include "image_io.hpp"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <system_error>

#include "file_io.hpp"

namespace ew {

bool checkOutputPath(const std::filesystem::path& path, std::string& error) {
  const std::filesystem::path dir = path.parent_path().empty() ? std::filesystem::path(".") : path.parent_path();
  if (std::filesystem::is_directory(dir)) return true;
  error = path.string() + ": the directory " + dir.string() + " does not exist";
  return false;
}

namespace {
// GL stores rows bottom-up; image files top-down.
template <class T>
std::vector<T> flipRows(const std::vector<T>& in, int width, int height) {
  std::vector<T> out(in.size());
  const size_t row = static_cast<size_t>(width) * 4;
  for (int y = 0; y < height; ++y)
    std::copy_n(in.begin() + static_cast<std::ptrdiff_t>(row * (height - 1 - y)), row,
                out.begin() + static_cast<std::ptrdiff_t>(row * y));
  return out;
}

bool writePixels(const std::filesystem::path& path, int width, int height, OIIO::TypeDesc stored,
                 OIIO::TypeDesc given, const void* pixels, std::string& error) {
  namespace fs = std::filesystem;
  if (!checkOutputPath(path, error)) return false;
  // partialPath keeps the extension: OpenImageIO picks the format from it.
  const fs::path tmp = partialPath(path);
  auto out = OIIO::ImageOutput::create(path.string());
  if (!out) {
    error = path.string() + ": no image writer for this file type (" + OIIO::geterror() + ")";
    return false;
  }
  const OIIO::ImageSpec spec(width, height, 4, stored);
  if (out->supports("ioproxy")) {
    // Into memory, then through writeFileAtomic, which checks every write: OpenImageIO's PNG
    // writer reports no failed write (past a file-size limit it left a truncated PNG, "written").
    std::vector<unsigned char> bytes;
    OIIO::Filesystem::IOVecOutput memory(bytes);
    if (!out->set_ioproxy(&memory) || !out->open(path.string(), spec) || !out->write_image(given, pixels) || !out->close()) {
      error = path.string() + ": " + out->geterror();
      return false;
    }
    return writeFileAtomic(path, bytes, error);
  }
  bool ok = out->open(tmp.string(), spec) && out->write_image(given, pixels);
  ok = out->close() && ok;
  std::error_code ec;
  if (ok) fs::rename(tmp, path, ec);
  if (!ok || ec) {
    error = path.string() + ": " + (ok ? ec.message() : out->geterror());
    fs::remove(tmp, ec);
    return false;
  }
  return true;
}
}  // namespace

Image8 readbackLDR(const RenderGraph& graph, TexId ldr) {
  const glm::ivec2 s = graph.size(ldr);
  std::vector<uint8_t> bottomUp(static_cast<size_t>(s.x) * s.y * 4);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glGetTextureImage(graph.glName(ldr), 0, GL_RGBA, GL_UNSIGNED_BYTE, static_cast<GLsizei>(bottomUp.size()),
                    bottomUp.data());
  return {s.x, s.y, flipRows(bottomUp, s.x, s.y)};
}

ImageF readbackHDR(const RenderGraph& graph, TexId hdr) {
  const glm::ivec2 s = graph.size(hdr);
  return {s.x, s.y, flipRows(graph.readRGBA(hdr), s.x, s.y)};
}

Image8 tileImages(const std::vector<Image8>& tiles, int columns) {
  if (tiles.empty() || columns < 1) return {};
  const int w = tiles[0].width, h = tiles[0].height;
  const int rows = (static_cast<int>(tiles.size()) + columns - 1) / columns;
  const int cols = std::min(columns, static_cast<int>(tiles.size()));
  OIIO::ImageBuf sheet(OIIO::ImageSpec(w * cols, h * rows, 4, OIIO::TypeDesc::UINT8));
  OIIO::ImageBufAlgo::fill(sheet, {0.0f, 0.0f, 0.0f, 1.0f});
  for (size_t i = 0; i < tiles.size(); ++i) {
    // Wraps the tile's pixels without a copy; paste only reads them.
    const OIIO::ImageBuf tile(OIIO::ImageSpec(w, h, 4, OIIO::TypeDesc::UINT8), const_cast<uint8_t*>(tiles[i].rgba.data()));
    OIIO::ImageBufAlgo::paste(sheet, static_cast<int>(i) % cols * w, static_cast<int>(i) / cols * h, 0, 0, tile);
  }
  Image8 out{w * cols, h * rows, std::vector<uint8_t>(static_cast<size_t>(w * cols) * static_cast<size_t>(h * rows) * 4)};
  sheet.get_pixels(sheet.roi(), OIIO::TypeDesc::UINT8, out.rgba.data());
  return out;
}

bool writeImage(const std::filesystem::path& path, const Image8& image, std::string& error) {
  return writePixels(path, image.width, image.height, OIIO::TypeDesc::UINT8, OIIO::TypeDesc::UINT8,
                     image.rgba.data(), error);
}

bool writeImage(const std::filesystem::path& path, const ImageF& image, std::string& error) {
  return writePixels(path, image.width, image.height, OIIO::TypeDesc::HALF, OIIO::TypeDesc::FLOAT,
                     image.rgba.data(), error);
}

}  // namespace ew
