#include "dds.hpp"

#include <algorithm>
#include <cstring>

#include "file_io.hpp"

namespace ew {

namespace {
constexpr uint32_t kMagic = 0x20534444;  // "DDS "
constexpr uint32_t kHeaderSize = 124, kPixelFormatSize = 32, kFileHeaderBytes = 4 + kHeaderSize;
constexpr uint32_t DDSD_CAPS = 0x1, DDSD_HEIGHT = 0x2, DDSD_WIDTH = 0x4, DDSD_PIXELFORMAT = 0x1000,
                   DDSD_MIPMAPCOUNT = 0x20000, DDSD_LINEARSIZE = 0x80000;
constexpr uint32_t DDPF_FOURCC = 0x4, DDPF_NORMAL = 0x80000000u;
constexpr uint32_t DDSCAPS_COMPLEX = 0x8, DDSCAPS_TEXTURE = 0x1000, DDSCAPS_MIPMAP = 0x400000;
constexpr uint32_t fourCC(const char (&s)[5]) {
  return uint32_t(uint8_t(s[0])) | uint32_t(uint8_t(s[1])) << 8 | uint32_t(uint8_t(s[2])) << 16 | uint32_t(uint8_t(s[3])) << 24;
}
constexpr int kMaxSize = 16384;

// Field offsets inside the file (after the 4-byte magic).
enum : size_t {
  kSize = 4, kFlags = 8, kHeight = 12, kWidth = 16, kLinearSize = 20, kMipCount = 28,
  kPfSize = 76, kPfFlags = 80, kPfFourCC = 84, kCaps = 108,
};

uint32_t get32(const uint8_t* p, size_t at) {
  uint32_t v;
  std::memcpy(&v, p + at, 4);
  return v;
}
void set32(std::vector<uint8_t>& b, size_t at, uint32_t v) { std::memcpy(b.data() + at, &v, 4); }
}  // namespace

int blockBytes(BlockFormat f) { return f == BlockFormat::Dxt1 ? 8 : 16; }

size_t levelBytes(BlockFormat f, int w, int h) {
  return static_cast<size_t>(std::max(1, (w + 3) / 4)) * static_cast<size_t>(std::max(1, (h + 3) / 4)) *
         static_cast<size_t>(blockBytes(f));
}

int fullMipCount(int w, int h) {
  int n = 1;
  for (int s = std::max(w, h); s > 1; s /= 2) ++n;
  return n;
}

size_t levelOffset(const DdsImage& img, int level) {
  size_t at = 0;
  for (int l = 0; l < level; ++l) at += levelBytes(img.format, std::max(1, img.width >> l), std::max(1, img.height >> l));
  return at;
}

std::vector<uint8_t> encodeDds(const DdsImage& img) {
  std::vector<uint8_t> b(kFileHeaderBytes + img.data.size(), 0);
  set32(b, 0, kMagic);
  set32(b, kSize, kHeaderSize);
  set32(b, kFlags, DDSD_CAPS | DDSD_HEIGHT | DDSD_WIDTH | DDSD_PIXELFORMAT | DDSD_MIPMAPCOUNT | DDSD_LINEARSIZE);
  set32(b, kHeight, static_cast<uint32_t>(img.height));
  set32(b, kWidth, static_cast<uint32_t>(img.width));
  set32(b, kLinearSize, static_cast<uint32_t>(levelBytes(img.format, img.width, img.height)));
  set32(b, kMipCount, static_cast<uint32_t>(img.levels));
  set32(b, kPfSize, kPixelFormatSize);
  set32(b, kPfFlags, DDPF_FOURCC | (img.normalMap ? DDPF_NORMAL : 0));
  set32(b, kPfFourCC, img.format == BlockFormat::Dxt1 ? fourCC("DXT1") : fourCC("DXT5"));
  set32(b, kCaps, DDSCAPS_TEXTURE | (img.levels > 1 ? DDSCAPS_COMPLEX | DDSCAPS_MIPMAP : 0));
  if (!img.data.empty()) std::memcpy(b.data() + kFileHeaderBytes, img.data.data(), img.data.size());
  return b;
}

namespace {
// The header checked and read into `out` (all but its blocks), which are the bytes after it.
bool parseDds(std::span<const uint8_t> bytes, const std::string& name, DdsImage& out, std::string& error) {
  const auto fail = [&](const std::string& why) {
    error = name + ": " + why;
    return false;
  };
  if (bytes.size() < kFileHeaderBytes) return fail("too short for a DDS header (" + std::to_string(bytes.size()) + " bytes)");
  const uint8_t* p = bytes.data();
  if (get32(p, 0) != kMagic) return fail("not a DDS file (bad magic)");
  if (get32(p, kSize) != kHeaderSize || get32(p, kPfSize) != kPixelFormatSize) return fail("malformed DDS header sizes");
  if (!(get32(p, kPfFlags) & DDPF_FOURCC)) return fail("uncompressed DDS; this loader reads DXT1 and DXT5");
  DdsImage img;
  const uint32_t cc = get32(p, kPfFourCC);
  if (cc == fourCC("DXT1"))
    img.format = BlockFormat::Dxt1;
  else if (cc == fourCC("DXT5"))
    img.format = BlockFormat::Dxt5;
  else {
    std::string s(4, '?');
    for (int i = 0; i < 4; ++i) {
      const char c = static_cast<char>((cc >> (8 * i)) & 0xff);
      if (c >= 32 && c < 127) s[static_cast<size_t>(i)] = c;
    }
    return fail("format '" + s + "' is not supported (this loader reads DXT1 and DXT5)");
  }
  img.normalMap = (get32(p, kPfFlags) & DDPF_NORMAL) != 0;
  const uint32_t w = get32(p, kWidth), h = get32(p, kHeight);
  if (w < 1 || h < 1 || w > kMaxSize || h > kMaxSize)
    return fail("size " + std::to_string(w) + "x" + std::to_string(h) + " is outside 1.." + std::to_string(kMaxSize));
  img.width = static_cast<int>(w);
  img.height = static_cast<int>(h);
  const uint32_t mips = (get32(p, kFlags) & DDSD_MIPMAPCOUNT) ? get32(p, kMipCount) : 1;
  const int full = fullMipCount(img.width, img.height);
  if (mips > static_cast<uint32_t>(full))
    return fail(std::to_string(mips) + " mip levels, a " + std::to_string(w) + "x" + std::to_string(h) + " image has at most " + std::to_string(full));
  img.levels = std::max(1, static_cast<int>(mips));
  const size_t need = levelOffset(img, img.levels);
  const size_t have = bytes.size() - kFileHeaderBytes;
  if (have != need)
    return fail(std::to_string(img.levels) + " levels of " + std::to_string(w) + "x" + std::to_string(h) + " need " +
                std::to_string(need) + " bytes of blocks, the file has " + std::to_string(have) + (have < need ? " (truncated)" : ""));
  out = std::move(img);
  return true;
}
}  // namespace

bool decodeDds(std::span<const uint8_t> bytes, const std::string& name, DdsImage& out, std::string& error) {
  DdsImage img;
  if (!parseDds(bytes, name, img, error)) return false;
  img.data.assign(bytes.begin() + kFileHeaderBytes, bytes.end());
  out = std::move(img);
  return true;
}

bool loadDdsFile(const std::filesystem::path& path, DdsImage& out, std::string& error) {
  MappedFile file;
  return file.open(path, error) && decodeDds(file.bytes(), path.string(), out, error);
}

DdsMap mapDdsFile(const std::filesystem::path& path, DdsImage& out, std::string& error) {
  auto file = std::make_shared<MappedFile>();
  if (!file->open(path, error)) return DdsMap::Bad;
  const std::span<const uint8_t> bytes = file->bytes();
  if (bytes.size() < 4 || get32(bytes.data(), 0) != kMagic) return DdsMap::NotDds;
  DdsImage img;
  if (!parseDds(bytes, path.string(), img, error)) return DdsMap::Bad;
  img.mappedBlocks = bytes.subspan(kFileHeaderBytes);
  img.file = std::move(file);
  out = std::move(img);
  return DdsMap::Mapped;
}

}  // namespace ew
