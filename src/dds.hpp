// DDS textures with block compression, as the baker writes them and the renderer loads them:
// DXT1 (BC1) for diffuse and specular maps, DXT5 (BC3) for normal maps in the DXT5_NM layout
// (x in alpha, y in green; z = sqrt(1 - x^2 - y^2) is rebuilt in the shader), marked with the
// DDPF_NORMAL pixel-format flag as NVIDIA's tools do. Mip levels follow the top level, largest
// first, each halved (rounded down, at least 1). A file is mapped, not read: its levels go to
// GL from the mapping (mapDdsFile); decodeDds copies them out for the tools and the bake.
#pragma once
#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace ew {

class MappedFile;

enum class BlockFormat { Dxt1, Dxt5 };

struct DdsImage {
  BlockFormat format = BlockFormat::Dxt1;
  bool normalMap = false;  // DXT5_NM: x in alpha, y in green
  int width = 0, height = 0;
  int levels = 0;             // mip levels in blocks()
  std::vector<uint8_t> data;  // every level's blocks, largest first (empty when mapped)
  std::shared_ptr<const MappedFile> file;  // when mapped: the file the blocks lie in
  std::span<const uint8_t> mappedBlocks;   // the levels in it
  std::span<const uint8_t> blocks() const { return file ? mappedBlocks : std::span<const uint8_t>(data); }
};

int blockBytes(BlockFormat f);  // 8 for DXT1, 16 for DXT5
size_t levelBytes(BlockFormat f, int width, int height);
int fullMipCount(int width, int height);
size_t levelOffset(const DdsImage& image, int level);

std::vector<uint8_t> encodeDds(const DdsImage& image);
bool decodeDds(std::span<const uint8_t> bytes, const std::string& name, DdsImage& out, std::string& error);
bool loadDdsFile(const std::filesystem::path& path, DdsImage& out, std::string& error);
// The file mapped and checked as decodeDds checks it, its blocks left where they lie. NotDds:
// the file (readable) does not start with the DDS magic, `out` and `error` untouched.
enum class DdsMap { Mapped, NotDds, Bad };
DdsMap mapDdsFile(const std::filesystem::path& path, DdsImage& out, std::string& error);

}  // namespace ew
