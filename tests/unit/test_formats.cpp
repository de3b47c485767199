// The binary mesh and DDS loaders: round trips, every truncation, damaged and crafted files.
#include <gtest/gtest.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <functional>
#include <future>
#include <limits>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "dds.hpp"
#include "file_io.hpp"
#include "mesh_format.hpp"

namespace ew {
namespace {

MeshFile sampleMesh(int keyframes) {
  MeshFile f;
  f.mesh = makeBox({1.0f, 0.5f, 2.0f});
  f.bounds = computeBoundingSphere(f.mesh.vertices);
  for (int k = 0; k < keyframes; ++k) {
    Keyframe key{0.5f * k, {}};
    for (const Vertex& v : f.mesh.vertices)
      key.vertices.push_back({v.position * (1.0f + 0.1f * k), v.normal, glm::vec3(v.tangent)});
    f.keyframes.push_back(key);
  }
  return f;
}

void expectSame(const MeshFile& a, const MeshFile& b) {
  ASSERT_EQ(a.mesh.vertices.size(), b.mesh.vertices.size());
  EXPECT_EQ(0, std::memcmp(a.mesh.vertices.data(), b.mesh.vertices.data(), a.mesh.vertices.size() * sizeof(Vertex)));
  EXPECT_EQ(a.mesh.indices, b.mesh.indices);
  EXPECT_EQ(a.bounds.center, b.bounds.center);
  EXPECT_EQ(a.bounds.radius, b.bounds.radius);
  ASSERT_EQ(a.keyframes.size(), b.keyframes.size());
  for (size_t k = 0; k < a.keyframes.size(); ++k) {
    EXPECT_EQ(a.keyframes[k].time, b.keyframes[k].time);
    EXPECT_EQ(0, std::memcmp(a.keyframes[k].vertices.data(), b.keyframes[k].vertices.data(),
                             a.keyframes[k].vertices.size() * sizeof(KeyVertex)));
  }
}

std::string meshError(const std::vector<uint8_t>& bytes) {
  MeshFile out;
  std::string error;
  EXPECT_FALSE(decodeMesh(bytes, "m.ewmesh", out, error));
  return error;
}

// Rewrites the trailing checksum so a crafted change reaches the later checks.
void reseal(std::vector<uint8_t>& b) {
  const uint64_t h = fnv1a64(std::span(b).first(b.size() - 8));
  std::memcpy(b.data() + b.size() - 8, &h, 8);
}

TEST(MeshFormat, RoundTripsExactly) {
  for (int keys : {0, 3}) {
    const MeshFile f = sampleMesh(keys);
    const auto bytes = encodeMesh(f);
    EXPECT_EQ(bytes.size(), 40 + 24 * 48 + 36 * 4 + keys * (4 + 24 * 36) + 8u);
    MeshFile back;
    std::string error;
    ASSERT_TRUE(decodeMesh(bytes, "m.ewmesh", back, error)) << error;
    expectSame(f, back);
    EXPECT_EQ(encodeMesh(back), bytes) << "encoding is deterministic";
  }
}

TEST(MeshFormat, RejectsEveryTruncation) {
  const auto bytes = encodeMesh(sampleMesh(2));
  for (size_t n = 0; n < bytes.size(); ++n) {
    const std::string e = meshError(std::vector<uint8_t>(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(n)));
    ASSERT_EQ(e.rfind("m.ewmesh: ", 0), 0u) << "at " << n << ": " << e;
  }
  EXPECT_NE(meshError({bytes.begin(), bytes.end() - 1}).find("truncated"), std::string::npos);
  auto longer = bytes;
  longer.push_back(0);
  EXPECT_NE(meshError(longer).find("the file has"), std::string::npos);
}

TEST(MeshFormat, RejectsAnyFlippedByte) {
  const auto bytes = encodeMesh(sampleMesh(1));
  for (size_t n = 0; n < bytes.size(); n += 7) {
    auto bad = bytes;
    bad[n] ^= 0x10;
    ASSERT_FALSE(meshError(bad).empty()) << "flipped byte " << n;
  }
  auto bad = bytes;
  bad[bad.size() - 3] ^= 1;  // in the checksum itself
  EXPECT_EQ(meshError(bad), "m.ewmesh: checksum mismatch: the file is damaged");
  bad = bytes;
  bad[100] ^= 1;  // in a vertex
  EXPECT_EQ(meshError(bad), "m.ewmesh: checksum mismatch: the file is damaged");
}

TEST(MeshFormat, RejectsCraftedContent) {
  const auto good = encodeMesh(sampleMesh(2));
  const size_t indices = 40 + 24 * 48, keys = indices + 36 * 4;
  auto b = good;
  const uint32_t past = 24;
  std::memcpy(b.data() + indices + 4 * 5, &past, 4);
  reseal(b);
  EXPECT_EQ(meshError(b), "m.ewmesh: index 5 is 24, past the 24 vertices");

  b = good;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::memcpy(b.data() + 40 + 48 * 3 + 12, &nan, 4);
  reseal(b);
  EXPECT_EQ(meshError(b), "m.ewmesh: a vertex holds a NaN or infinity");

  b = good;  // vertex 3's normal made zero: the shaders would turn it into a NaN
  const float zeros[3] = {0, 0, 0};
  std::memcpy(b.data() + 40 + 48 * 3 + 12, zeros, 12);
  reseal(b);
  EXPECT_EQ(meshError(b), "m.ewmesh: vertex 3: normal has length 0.000000, not 1");
  b = good;
  const float handedness = 0.5f;
  std::memcpy(b.data() + 40 + 48 * 7 + 36, &handedness, 4);
  reseal(b);
  EXPECT_EQ(meshError(b), "m.ewmesh: vertex 7: handedness is not +1 or -1");
  b = good;  // keyframe 1, vertex 2: its tangent doubled
  float tangent[3];
  std::memcpy(tangent, b.data() + keys + (4 + 24 * 36) + 4 + 36 * 2 + 24, 12);
  for (float& t : tangent) t *= 2.0f;
  std::memcpy(b.data() + keys + (4 + 24 * 36) + 4 + 36 * 2 + 24, tangent, 12);
  reseal(b);
  EXPECT_EQ(meshError(b), "m.ewmesh: keyframe 1 vertex 2: tangent has length 2.000000, not 1");

  b = good;
  std::memcpy(b.data() + keys + (4 + 24 * 36) + 4 + 5 * 36 + 16, &nan, 4);  // keyframe 1, vertex 5, normal y
  reseal(b);
  EXPECT_EQ(meshError(b), "m.ewmesh: keyframe 1 holds a NaN or infinity");

  b = good;
  const float earlier = -1.0f;
  std::memcpy(b.data() + keys + 4 + 24 * 36, &earlier, 4);  // second keyframe's time
  reseal(b);
  EXPECT_EQ(meshError(b), "m.ewmesh: keyframe 1 time is not after the one before");

  b = good;
  b[0] = 'X';
  EXPECT_EQ(meshError(b), "m.ewmesh: not an Edelweiss mesh (bad magic)");
  b = good;
  b[8] = 2;
  EXPECT_EQ(meshError(b), "m.ewmesh: mesh format version 2, this build reads 1");
  b = good;
  const uint32_t huge = 0xffffffffu;
  std::memcpy(b.data() + 12, &huge, 4);
  std::memcpy(b.data() + 20, &huge, 4);
  EXPECT_NE(meshError(b).find("overflow"), std::string::npos) << meshError(b);
  b = good;
  const uint32_t four = 4;  // 4 indices: not triangles (sizes made to fit)
  b.resize(40);
  std::memcpy(b.data() + 16, &four, 4);
  const uint32_t zero = 0;
  std::memcpy(b.data() + 20, &zero, 4);
  const std::vector<uint8_t> vertexData(good.begin() + 40, good.begin() + static_cast<std::ptrdiff_t>(indices + 16));
  b.insert(b.end(), vertexData.begin(), vertexData.end());
  b.resize(b.size() + 8);
  reseal(b);
  EXPECT_EQ(meshError(b), "m.ewmesh: 4 indices is not a whole number of triangles");
}

// The edges of the content checks: a repeated keyframe time (a span of no length, which the
// animation refuses), a normal 1% too long (past the 1e-3 the loader allows), a negative
// bounding radius (it would cull the mesh from every view), and the last vertex of the last
// keyframe (every vertex is checked, not all but one).
TEST(MeshFormat, RejectsContentJustPastEachLimit) {
  const auto good = encodeMesh(sampleMesh(2));
  const size_t keys = 40 + 24 * 48 + 36 * 4, key1 = keys + 4 + 24 * 36;
  auto b = good;
  const float same = 0.0f;  // keyframe 0's time
  std::memcpy(b.data() + key1, &same, 4);
  reseal(b);
  EXPECT_EQ(meshError(b), "m.ewmesh: keyframe 1 time is not after the one before");

  b = good;  // vertex 4's normal 1.01 long
  float normal[3];
  std::memcpy(normal, b.data() + 40 + 48 * 4 + 12, 12);
  for (float& n : normal) n *= 1.01f;
  std::memcpy(b.data() + 40 + 48 * 4 + 12, normal, 12);
  reseal(b);
  EXPECT_EQ(meshError(b), "m.ewmesh: vertex 4: normal has length 1.010000, not 1");

  b = good;
  const float negative = -0.5f;
  std::memcpy(b.data() + 36, &negative, 4);
  reseal(b);
  EXPECT_EQ(meshError(b), "m.ewmesh: bad bounding sphere");

  b = good;  // keyframe 1, vertex 23 (the last): its normal zero
  const float zeros[3] = {0, 0, 0};
  std::memcpy(b.data() + key1 + 4 + 23 * 36 + 12, zeros, 12);
  reseal(b);
  EXPECT_EQ(meshError(b), "m.ewmesh: keyframe 1 vertex 23: normal has length 0.000000, not 1");
}

TEST(MeshFormat, FilesRoundTripAndMissingOnesAreNamed) {
  const auto dir = std::filesystem::temp_directory_path() / ("ew-mesh-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const MeshFile f = sampleMesh(1);
  std::string error;
  ASSERT_TRUE(writeMeshFile(dir / "box.ewmesh", f, error)) << error;
  EXPECT_FALSE(std::filesystem::exists(partialPath(dir / "box.ewmesh")));
  MeshFile back;
  ASSERT_TRUE(loadMeshFile(dir / "box.ewmesh", back, error)) << error;
  expectSame(f, back);
  EXPECT_FALSE(loadMeshFile(dir / "none.ewmesh", back, error));
  EXPECT_EQ(error, (dir / "none.ewmesh").string() + ": No such file or directory");
  EXPECT_FALSE(loadMeshFile(dir, back, error));
  EXPECT_EQ(error, dir.string() + ": is a directory, not a file");
  // Through the mapped file: empty, and cut short at a few places.
  const std::vector<uint8_t> bytes = encodeMesh(f);
  for (const size_t keep : {size_t(0), size_t(7), bytes.size() / 2, bytes.size() - 1}) {
    ASSERT_TRUE(writeFileAtomic(dir / "cut.ewmesh", std::span(bytes).first(keep), error)) << error;
    EXPECT_FALSE(loadMeshFile(dir / "cut.ewmesh", back, error)) << keep;
    EXPECT_EQ(error.rfind((dir / "cut.ewmesh").string() + ": ", 0), 0u) << error;
    EXPECT_TRUE(error.find(keep < 64 ? "too short" : "(truncated)") != std::string::npos) << keep << ": " << error;
  }
  // A file it may not read (root reads any: the check holds for other users only).
  ASSERT_TRUE(writeFileAtomic(dir / "locked.ewmesh", bytes, error)) << error;
  std::filesystem::permissions(dir / "locked.ewmesh", std::filesystem::perms::none);
  if (::geteuid() != 0) {
    EXPECT_FALSE(loadMeshFile(dir / "locked.ewmesh", back, error));
    EXPECT_EQ(error, (dir / "locked.ewmesh").string() + ": Permission denied");
  }
  // A FIFO: named, not waited on for a writer that never comes (open() blocked there). Should it
  // block, the test opens the writer end itself so that it ends, red.
  const auto fifo = dir / "fifo.ewmesh";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0) << std::strerror(errno);
  const auto openFifo = [&](const char* what, const std::function<bool(std::string&)>& load) {
    auto loading = std::async(std::launch::async, [&] {
      std::string e;
      return load(e) ? std::string("loaded") : e;
    });
    const bool returned = loading.wait_for(std::chrono::seconds(5)) == std::future_status::ready;
    if (!returned) ::close(::open(fifo.c_str(), O_WRONLY | O_NONBLOCK));
    EXPECT_TRUE(returned) << what << " waited for a writer on the FIFO";
    EXPECT_EQ(loading.get(), fifo.string() + ": not a regular file") << what;
  };
  openFifo("loadMeshFile", [&](std::string& e) {
    MeshFile m;
    return loadMeshFile(fifo, m, e);
  });
  openFifo("readFile", [&](std::string& e) {  // the DDS textures and glTF buffers
    std::vector<uint8_t> bytes;
    return readFile(fifo, bytes, e);
  });
  EXPECT_FALSE(writeMeshFile(dir / "no" / "such" / "dir.ewmesh", f, error));
  EXPECT_NE(error.find("cannot create"), std::string::npos);
  std::filesystem::remove_all(dir);
}

DdsImage sampleDds(BlockFormat format, int w, int h) {
  DdsImage img{format, format == BlockFormat::Dxt5, w, h, fullMipCount(w, h), {}};
  img.data.resize(levelOffset(img, img.levels));
  for (size_t i = 0; i < img.data.size(); ++i) img.data[i] = static_cast<uint8_t>(i * 131 + 7);
  return img;
}

std::string ddsError(const std::vector<uint8_t>& bytes) {
  DdsImage out;
  std::string error;
  EXPECT_FALSE(decodeDds(bytes, "t.dds", out, error));
  return error;
}

TEST(Dds, MipChainSizes) {
  EXPECT_EQ(fullMipCount(1, 1), 1);
  EXPECT_EQ(fullMipCount(1024, 1024), 11);
  EXPECT_EQ(fullMipCount(1024, 256), 11);
  EXPECT_EQ(levelBytes(BlockFormat::Dxt1, 1024, 1024), 512u * 1024u);
  EXPECT_EQ(levelBytes(BlockFormat::Dxt5, 1024, 1024), 1024u * 1024u);
  EXPECT_EQ(levelBytes(BlockFormat::Dxt1, 2, 1), 8u);  // a partial block is a whole block
  EXPECT_EQ(levelBytes(BlockFormat::Dxt5, 5, 9), 2u * 3u * 16u);
  const DdsImage img = sampleDds(BlockFormat::Dxt1, 16, 4);
  EXPECT_EQ(img.levels, 5);  // 16x4, 8x2, 4x1, 2x1, 1x1
  EXPECT_EQ(levelOffset(img, 5), 32u + 16u + 8u + 8u + 8u);
}

TEST(Dds, RoundTripsBothFormats) {
  for (auto [format, w, h] : {std::tuple{BlockFormat::Dxt1, 64, 32}, std::tuple{BlockFormat::Dxt5, 20, 12}}) {
    const DdsImage img = sampleDds(format, w, h);
    const auto bytes = encodeDds(img);
    EXPECT_EQ(bytes.size(), 128 + img.data.size());
    DdsImage back;
    std::string error;
    ASSERT_TRUE(decodeDds(bytes, "t.dds", back, error)) << error;
    EXPECT_EQ(back.format, format);
    EXPECT_EQ(back.normalMap, img.normalMap);
    EXPECT_EQ(back.width, w);
    EXPECT_EQ(back.height, h);
    EXPECT_EQ(back.levels, img.levels);
    EXPECT_EQ(back.data, img.data);
  }
}

TEST(Dds, RejectsEveryTruncationAndBadHeaders) {
  const auto good = encodeDds(sampleDds(BlockFormat::Dxt5, 16, 16));
  for (size_t n = 0; n < good.size(); ++n) {
    const std::string e = ddsError({good.begin(), good.begin() + static_cast<std::ptrdiff_t>(n)});
    ASSERT_EQ(e.rfind("t.dds: ", 0), 0u) << "at " << n << ": " << e;
  }
  EXPECT_NE(ddsError({good.begin(), good.end() - 1}).find("(truncated)"), std::string::npos);
  auto b = good;
  std::memcpy(b.data() + 84, "BC7 ", 4);
  EXPECT_EQ(ddsError(b), "t.dds: format 'BC7 ' is not supported (this loader reads DXT1 and DXT5)");
  b = good;
  const uint32_t tooMany = 6, zero = 0, huge = 20000;
  std::memcpy(b.data() + 28, &tooMany, 4);
  EXPECT_EQ(ddsError(b), "t.dds: 6 mip levels, a 16x16 image has at most 5");
  b = good;
  std::memcpy(b.data() + 16, &zero, 4);
  EXPECT_EQ(ddsError(b), "t.dds: size 0x16 is outside 1..16384");
  b = good;
  std::memcpy(b.data() + 12, &huge, 4);
  EXPECT_EQ(ddsError(b), "t.dds: size 16x20000 is outside 1..16384");
  b = good;
  b[0] = 'X';
  EXPECT_EQ(ddsError(b), "t.dds: not a DDS file (bad magic)");
  b = good;
  std::memcpy(b.data() + 80, &zero, 4);
  EXPECT_EQ(ddsError(b), "t.dds: uncompressed DDS; this loader reads DXT1 and DXT5");
}

// The edges of what the header may say: 16384 is the largest side, not past it; a byte past the
// last level is as wrong as one short of it; the mip count field counts only with its flag
// (DDSD_MIPMAPCOUNT, 0x20000), and a count of 0 is one level.
TEST(Dds, SizeLimitsTrailingBytesAndTheMipCountFlag) {
  DdsImage out;
  std::string error;
  const DdsImage widest = sampleDds(BlockFormat::Dxt1, 16384, 4);
  ASSERT_TRUE(decodeDds(encodeDds(widest), "t.dds", out, error)) << error;
  EXPECT_EQ(out.width, 16384);
  EXPECT_EQ(out.levels, 15);
  auto b = encodeDds(sampleDds(BlockFormat::Dxt1, 16, 4));
  const uint32_t tooWide = 16385;
  std::memcpy(b.data() + 16, &tooWide, 4);
  EXPECT_EQ(ddsError(b), "t.dds: size 16385x4 is outside 1..16384");

  const auto good = encodeDds(sampleDds(BlockFormat::Dxt5, 16, 16));
  b = good;  // 256 + 64 + 3 x 16 bytes: the 2x2 and 1x1 levels are a whole block each
  b.push_back(0);
  EXPECT_EQ(ddsError(b), "t.dds: 5 levels of 16x16 need 368 bytes of blocks, the file has 369");

  DdsImage one = sampleDds(BlockFormat::Dxt5, 16, 16);
  one.levels = 1;
  one.data.resize(levelBytes(one.format, 16, 16));
  b = encodeDds(one);
  uint32_t flags = 0;
  const uint32_t garbage = 5, zero = 0;
  std::memcpy(&flags, b.data() + 8, 4);
  flags &= ~0x20000u;
  std::memcpy(b.data() + 8, &flags, 4);
  std::memcpy(b.data() + 28, &garbage, 4);
  ASSERT_TRUE(decodeDds(b, "t.dds", out, error)) << error;
  EXPECT_EQ(out.levels, 1) << "without its flag the count field is not read";
  b = encodeDds(one);
  std::memcpy(b.data() + 28, &zero, 4);
  ASSERT_TRUE(decodeDds(b, "t.dds", out, error)) << error;
  EXPECT_EQ(out.levels, 1) << "a count of 0 is the top level alone";
  EXPECT_EQ(out.data, one.data);
}

}  // namespace
}  // namespace ew
