// Images out: reading a render target back and writing it with OpenImageIO, through a temporary
// file in the same directory that is renamed into place, so a failed write leaves no partial file.
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "render_graph.hpp"

namespace ew {

struct Image8 {
  int width = 0, height = 0;
  std::vector<uint8_t> rgba;  // rows top-down, as image files store them
};

struct ImageF {
  int width = 0, height = 0;
  std::vector<float> rgba;  // rows top-down, linear
};

// Tiles of one size in rows of `columns`, on black (OpenImageIO's paste): the tour's contact sheet.
Image8 tileImages(const std::vector<Image8>& tiles, int columns);

Image8 readbackLDR(const RenderGraph& graph, TexId ldr);
ImageF readbackHDR(const RenderGraph& graph, TexId hdr);

// False, with `error` naming the file, when `path` cannot be an output (its directory is missing):
// checked before a long render, not after it.
bool checkOutputPath(const std::filesystem::path& path, std::string& error);

// Returns false and sets `error` (naming the file) when the image cannot be written. Float
// images are stored as half floats (EXR and the like).
bool writeImage(const std::filesystem::path& path, const Image8& image, std::string& error);
bool writeImage(const std::filesystem::path& path, const ImageF& image, std::string& error);

}  // namespace ew
