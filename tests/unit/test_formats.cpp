// The binary mesh and DDS loaders: round trips, every truncation, damaged and crafted files, the
// load's checks against the deep ones, the SIMD index check against its scalar twin, the
// checksum against its reference, mapped files.
#include <gtest/gtest.h>

#include <algorithm>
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

#include "animation.hpp"
#include "dds.hpp"
#include "file_io.hpp"
#include "mesh_format.hpp"

namespace ew {
namespace {

MeshFile sampleMesh(int keyframes, MeshData mesh = makeBox({1.0f, 0.5f, 2.0f})) {
  MeshFile f;
  f.mesh = std::move(mesh);
  std::vector<Vertex> all = f.mesh.vertices;  // the sphere holds every pose
  for (int k = 0; k < keyframes; ++k) {
    Keyframe key{0.5f * k, {}};
    for (const Vertex& v : f.mesh.vertices) {
      key.vertices.push_back({v.position * (1.0f + 0.1f * k), v.normal, glm::vec3(v.tangent)});
      all.push_back({key.vertices.back().position, {}, {}, {}});
    }
    f.keyframes.push_back(key);
  }
  f.bounds = computeBoundingSphere(all);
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

// Every check, as decodeMesh makes them; the error.
std::string meshError(const std::vector<uint8_t>& bytes) {
  MeshFile out;
  std::string error;
  EXPECT_FALSE(decodeMesh(bytes, "m.ewmesh", out, error));
  return error;
}

// The load's checks alone, as mapMeshFile makes them: the error, empty when it accepts.
std::string loadError(const std::vector<uint8_t>& bytes) {
  MeshSections out;
  std::string error;
  return parseMesh(bytes, "m.ewmesh", out, error) ? std::string() : error;
}

// Rewrites the trailing checksum so a crafted change reaches the later checks.
void reseal(std::vector<uint8_t>& b) {
  const uint64_t h = xxh3(std::span(b).first(b.size() - 8));
  std::memcpy(b.data() + b.size() - 8, &h, 8);
}

// The section table's entries (the header comment's layout): 0 vertices, 1 indices, 2 key
// times, 3 key poses; and where a key pose's float lies (component c: px py pz nx ny nz tx ty tz).
uint64_t sectionAt(const std::vector<uint8_t>& b, int section) {
  uint64_t at = 0;
  std::memcpy(&at, b.data() + 64 + 16 * section, 8);
  return at;
}
size_t keyFloatAt(const std::vector<uint8_t>& b, size_t vertices, size_t key, size_t v, size_t c) {
  return sectionAt(b, 3) + key * ((vertices + 3) / 4) * 144 + (v / 4) * 144 + (c * 4 + v % 4) * 4;
}
template <class T>
void poke(std::vector<uint8_t>& b, size_t at, const T& value) {
  std::memcpy(b.data() + at, &value, sizeof(T));
}
size_t up64(size_t n) { return (n + 63) / 64 * 64; }

TEST(MeshFormat, RoundTripsExactly) {
  for (int keys : {0, 3}) {
    const MeshFile f = sampleMesh(keys);
    const auto bytes = encodeMesh(f);
    // The header comment's layout: each section at the next multiple of 64.
    const size_t indices = up64(128 + 24 * 48), times = up64(indices + 36 * 4), poses = up64(times + 4 * keys);
    const size_t hash = up64(poses + keys * 6 * 144);
    EXPECT_EQ(sectionAt(bytes, 0), 128u);
    EXPECT_EQ(sectionAt(bytes, 1), indices);
    EXPECT_EQ(sectionAt(bytes, 2), times);
    EXPECT_EQ(sectionAt(bytes, 3), poses);
    ASSERT_EQ(bytes.size(), hash + 8);
    uint64_t stored = 0;
    std::memcpy(&stored, bytes.data() + hash, 8);
    EXPECT_EQ(stored, xxh3(std::span(bytes).first(hash)));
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

// Every byte, by the load's checks alone: past the header (its counts and table are checked
// against the file size) the hash is what catches it.
TEST(MeshFormat, RejectsAnyFlippedByte) {
  const auto bytes = encodeMesh(sampleMesh(1));
  for (size_t n = 0; n < bytes.size(); ++n) {
    auto bad = bytes;
    bad[n] ^= 0x10;
    const std::string e = loadError(bad);
    ASSERT_FALSE(e.empty()) << "flipped byte " << n;
    if (n >= 24 && (n < 64 || n >= 128)) ASSERT_EQ(e, "m.ewmesh: checksum mismatch: the file is damaged") << n;
  }
  auto bad = bytes;
  bad[bad.size() - 3] ^= 1;  // in the checksum itself
  EXPECT_EQ(meshError(bad), "m.ewmesh: checksum mismatch: the file is damaged");
  bad = bytes;
  bad[200] ^= 1;  // in a vertex
  EXPECT_EQ(meshError(bad), "m.ewmesh: checksum mismatch: the file is damaged");
}

// The hash is XXH3-64 with seed 0: the reference values of xxHash's own tests (LLVM's copy of
// them), over a xorshift byte stream, at lengths that take each of its code paths (0, 1-3,
// 4-8, 9-16, 17-128, 129-240, one block, several blocks with a partial stripe).
TEST(MeshFormat, TheChecksumIsXxh3AsItsReferenceGivesIt) {
  std::vector<uint8_t> a(2243);
  uint64_t x = 1;
  for (uint8_t& byte : a) {
    x ^= x << 13;
    x ^= x >> 7;
    x ^= x << 17;
    byte = static_cast<uint8_t>(x);
  }
  const std::pair<size_t, uint64_t> reference[] = {
      {0, 0x2d06800538d394c2}, {3, 0x6ea2d59aca5c3778},   {8, 0xabc1413da6cd0209},    {16, 0x7e46916754d7c9b8},
      {17, 0xed4be912ba5f836d}, {129, 0xbc7138129bf065da}, {403, 0xcefeb3ffa532ad8c}, {2048, 0x330ce110cbb79eae},
      {2243, 0x0979f786a24edde7}};
  for (const auto& [length, hash] : reference) EXPECT_EQ(xxh3(std::span(a).first(length)), hash) << length << " bytes";
}

TEST(MeshFormat, RejectsCraftedContent) {
  const auto good = encodeMesh(sampleMesh(2));
  const size_t vertices = sectionAt(good, 0), indices = sectionAt(good, 1), times = sectionAt(good, 2);
  auto b = good;
  poke(b, indices + 4 * 5, uint32_t(24));
  reseal(b);
  EXPECT_EQ(loadError(b), "m.ewmesh: index 5 is 24, past the 24 vertices");

  // What only the deep check looks at: the load takes these (the bake and `edelweiss check` refuse them).
  const auto deep = [&](const std::vector<uint8_t>& bytes, const std::string& message) {
    EXPECT_EQ(loadError(bytes), "") << message;
    EXPECT_EQ(meshError(bytes), message);
  };
  b = good;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  poke(b, vertices + 48 * 3 + 12, nan);
  reseal(b);
  deep(b, "m.ewmesh: a vertex holds a NaN or infinity");

  b = good;  // vertex 3's normal made zero: the shaders would turn it into a NaN
  poke(b, vertices + 48 * 3 + 12, glm::vec3(0.0f));
  reseal(b);
  deep(b, "m.ewmesh: vertex 3: normal has length 0.000000, not 1");
  b = good;
  poke(b, vertices + 48 * 7 + 36, 0.5f);
  reseal(b);
  deep(b, "m.ewmesh: vertex 7: handedness is not +1 or -1");
  b = good;  // keyframe 1, vertex 2: its tangent doubled
  for (size_t c = 6; c < 9; ++c) {
    float t = 0.0f;
    std::memcpy(&t, b.data() + keyFloatAt(b, 24, 1, 2, c), 4);
    poke(b, keyFloatAt(b, 24, 1, 2, c), 2.0f * t);
  }
  reseal(b);
  deep(b, "m.ewmesh: keyframe 1 vertex 2: tangent has length 2.000000, not 1");

  b = good;
  poke(b, keyFloatAt(b, 24, 1, 5, 4), nan);  // keyframe 1, vertex 5, normal y
  reseal(b);
  deep(b, "m.ewmesh: keyframe 1 holds a NaN or infinity");

  b = good;
  poke(b, times + 4, -1.0f);  // second keyframe's time
  reseal(b);
  EXPECT_EQ(loadError(b), "m.ewmesh: keyframe 1 time is not after the one before");

  b = good;
  b[0] = 'X';
  EXPECT_EQ(meshError(b), "m.ewmesh: not an Edelweiss mesh (bad magic)");
  b = good;
  b[8] = 3;
  EXPECT_EQ(meshError(b), "m.ewmesh: mesh format version 3, this build reads 2");
  b = good;
  poke(b, 12, 0xffffffffu);
  poke(b, 20, 0xffffffffu);
  EXPECT_NE(meshError(b).find("overflow"), std::string::npos) << meshError(b);
  MeshFile four = sampleMesh(0);  // 4 indices: not triangles
  four.mesh.indices.resize(4);
  EXPECT_EQ(meshError(encodeMesh(four)), "m.ewmesh: 4 indices is not a whole number of triangles");
}

// The table must say where the counts put each section: an offset off its 64-byte grid, one
// on the grid but elsewhere, and a wrong size are each refused, checksum or not.
TEST(MeshFormat, RejectsMisplacedOrMisalignedSections) {
  const auto good = encodeMesh(sampleMesh(2));
  auto b = good;
  poke(b, 64, uint64_t(132));  // the vertices 4 bytes on
  reseal(b);
  EXPECT_EQ(loadError(b), "m.ewmesh: vertex section at offset 132 is not 64-byte aligned");
  b = good;
  poke(b, 64 + 16, sectionAt(good, 1) + 64);
  reseal(b);
  EXPECT_EQ(loadError(b), "m.ewmesh: index section at offset " + std::to_string(sectionAt(good, 1) + 64) +
                              ", 144 bytes: the counts put it at " + std::to_string(sectionAt(good, 1)) + ", 144 bytes");
  b = good;
  poke(b, 64 + 16 * 3 + 8, uint64_t(2 * 6 * 144 - 4));  // the key poses' size
  reseal(b);
  EXPECT_EQ(loadError(b), "m.ewmesh: key pose section at offset " + std::to_string(sectionAt(good, 3)) + ", 1724 bytes: the counts put it at " +
                              std::to_string(sectionAt(good, 3)) + ", 1728 bytes");
  b = good;
  poke(b, 64 + 16 * 2, uint64_t(sectionAt(good, 2) + 8));  // key times 8 bytes late: still 4-aligned for floats, not on the grid
  reseal(b);
  EXPECT_NE(loadError(b).find("key time section at offset"), std::string::npos) << loadError(b);
  std::vector<uint8_t> shifted(good.size() + 4);  // the whole file at an address that is not 4-aligned
  const std::span<const uint8_t> odd(shifted.data() + 1, good.size());
  std::memcpy(shifted.data() + 1, good.data(), good.size());
  MeshSections out;
  std::string error;
  EXPECT_FALSE(parseMesh(odd, "m.ewmesh", out, error));
  EXPECT_EQ(error, "m.ewmesh: its bytes lie at an unaligned address");
}

// The edges of the content checks: a repeated keyframe time (a span of no length, which the
// animation refuses), a normal 1% too long (past the 1e-3 the loader allows), a negative
// bounding radius (it would cull the mesh from every view), and the last vertex of the last
// keyframe (every vertex is checked, not all but one).
TEST(MeshFormat, RejectsContentJustPastEachLimit) {
  const auto good = encodeMesh(sampleMesh(2));
  const size_t vertices = sectionAt(good, 0);
  auto b = good;
  poke(b, sectionAt(good, 2) + 4, 0.0f);  // keyframe 1's time, keyframe 0's
  reseal(b);
  EXPECT_EQ(loadError(b), "m.ewmesh: keyframe 1 time is not after the one before");

  b = good;  // vertex 4's normal 1.01 long
  glm::vec3 normal;
  std::memcpy(&normal, b.data() + vertices + 48 * 4 + 12, 12);
  poke(b, vertices + 48 * 4 + 12, normal * 1.01f);
  reseal(b);
  EXPECT_EQ(meshError(b), "m.ewmesh: vertex 4: normal has length 1.010000, not 1");

  b = good;
  poke(b, 36, -0.5f);
  reseal(b);
  EXPECT_EQ(loadError(b), "m.ewmesh: bad bounding sphere");
  b = good;  // the box's min x past its max x
  poke(b, 40, 1e6f);
  reseal(b);
  EXPECT_EQ(loadError(b), "m.ewmesh: bad box");

  b = good;  // keyframe 1, vertex 23 (the last): its normal zero
  for (size_t c = 3; c < 6; ++c) poke(b, keyFloatAt(b, 24, 1, 23, c), 0.0f);
  reseal(b);
  EXPECT_EQ(meshError(b), "m.ewmesh: keyframe 1 vertex 23: normal has length 0.000000, not 1");
}

// What else the deep check holds a file to: the bounds hold every vertex and pose, the last
// block's padding copies the last vertex (15 vertices: one lane of padding), the gaps between
// sections are zero.
TEST(MeshFormat, TheDeepCheckHoldsBoundsPaddingAndGaps) {
  const auto good = encodeMesh(sampleMesh(1, makeSphere(1.0f, 4, 2)));
  MeshFile decoded;
  std::string error;
  ASSERT_TRUE(decodeMesh(good, "m.ewmesh", decoded, error)) << error;
  const size_t vertices = sectionAt(good, 0);
  auto b = good;
  glm::vec3 p;
  std::memcpy(&p, b.data() + vertices + 48 * 6, 12);
  poke(b, vertices + 48 * 6, p * 1.2f);  // inside the box maybe, not the sphere: it held the poses 1.1 times out
  reseal(b);
  EXPECT_EQ(loadError(b), "");
  EXPECT_EQ(meshError(b), "m.ewmesh: vertex 6 lies outside the bounds");
  b = good;
  poke(b, keyFloatAt(b, 15, 0, 9, 1), 50.0f);  // key 0, vertex 9, y
  reseal(b);
  EXPECT_EQ(meshError(b), "m.ewmesh: keyframe 0 vertex 9 lies outside the bounds");
  b = good;
  poke(b, keyFloatAt(b, 15, 0, 15, 0), 0.25f);  // the padding lane after vertex 14
  reseal(b);
  EXPECT_EQ(loadError(b), "");
  EXPECT_EQ(meshError(b), "m.ewmesh: keyframe 0: its padding is not a copy of the last vertex");
  b = good;
  const size_t gap = 128 + 15 * 48;  // after the vertices, before the indices
  ASSERT_LT(gap, sectionAt(good, 1));
  b[gap] = 1;
  reseal(b);
  EXPECT_EQ(loadError(b), "");
  EXPECT_EQ(meshError(b), "m.ewmesh: byte " + std::to_string(gap) + ", between two sections, is not 0");
}

// The index check's SIMD twins against the scalar one: every length up to past a few chunks,
// the index equal to the vertex count at every position (each lane of each vector, and the
// tail), two bad ones (the first found), and limits and values that only an unsigned compare
// gets right.
TEST(MeshFormat, SimdIndexChecksAgreeWithTheScalarOne) {
  using Check = size_t (*)(std::span<const uint32_t>, uint32_t);
  std::vector<std::pair<const char*, Check>> checks = {{"sse2", firstIndexAtLeastSse2}, {"dispatch", firstIndexAtLeast}};
  if (avx2Available()) checks.emplace_back("avx2", firstIndexAtLeastAvx2);
  else std::printf("no AVX2 on this CPU: its twin is not compared\n");
  for (const uint32_t limit : {24u, 0x80000001u, 0xffffffffu}) {
    for (size_t n = 0; n <= 100; ++n) {
      std::vector<uint32_t> idx(n);
      for (size_t i = 0; i < n; ++i) idx[i] = limit - 1 - static_cast<uint32_t>(i % 3);  // the largest valid ones
      for (const auto& [name, check] : checks) ASSERT_EQ(check(idx, limit), n) << name << " all valid, n " << n;
      for (size_t at = 0; at < n; ++at) {
        auto bad = idx;
        bad[at] = limit;
        const size_t want = firstIndexAtLeastScalar(bad, limit);
        ASSERT_EQ(want, at);
        for (const auto& [name, check] : checks) ASSERT_EQ(check(bad, limit), at) << name << " n " << n << " at " << at << " limit " << limit;
        if (at + 5 < n) bad[at + 5] = 0xffffffffu;
        for (const auto& [name, check] : checks) ASSERT_EQ(check(bad, limit), at) << name << " two bad, n " << n << " at " << at;
      }
    }
  }
  const std::vector<uint32_t> high = {0x80000000u, 5u, 0x7fffffffu};  // above 2^31: negative to a signed compare
  for (const auto& [name, check] : checks) {
    EXPECT_EQ(check(high, 0x80000001u), 3u) << name;
    EXPECT_EQ(check(high, 6u), 0u) << name;
  }
}

// The deep check finds what the renderer's load does not look for, by file: the one line for
// `edelweiss check`.
TEST(MeshFormat, CheckMeshFileGivesOneLine) {
  const auto dir = std::filesystem::temp_directory_path() / ("ew-check-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::string error;
  auto bytes = encodeMesh(sampleMesh(2));
  ASSERT_TRUE(writeFileAtomic(dir / "good.ewmesh", bytes, error)) << error;
  MeshCheck c = checkMeshFile(dir / "good.ewmesh");
  EXPECT_TRUE(c.ok);
  EXPECT_EQ(c.line, (dir / "good.ewmesh").string() + ": 24 vertices, 12 triangles, 2 keyframes, 0.0 MB, ok");
  // Hand-made: a tangent 1.5 long, resealed. The load takes it, the check does not.
  const size_t tangentX = sectionAt(bytes, 0) + 48 * 10 + 24;
  glm::vec3 tangent;
  std::memcpy(&tangent, bytes.data() + tangentX, 12);
  poke(bytes, tangentX, tangent * 1.5f);
  reseal(bytes);
  ASSERT_TRUE(writeFileAtomic(dir / "made.ewmesh", bytes, error)) << error;
  MappedMesh mapped;
  EXPECT_TRUE(mapMeshFile(dir / "made.ewmesh", mapped, error)) << error;
  c = checkMeshFile(dir / "made.ewmesh");
  EXPECT_FALSE(c.ok);
  EXPECT_EQ(c.line, (dir / "made.ewmesh").string() + ": vertex 10: tangent has length 1.500000, not 1");
  bytes[300] ^= 4;  // and damaged
  ASSERT_TRUE(writeFileAtomic(dir / "bad.ewmesh", bytes, error)) << error;
  c = checkMeshFile(dir / "bad.ewmesh");
  EXPECT_FALSE(c.ok);
  EXPECT_EQ(c.line, (dir / "bad.ewmesh").string() + ": checksum mismatch: the file is damaged");
  c = checkMeshFile(dir / "none.ewmesh");
  EXPECT_FALSE(c.ok);
  EXPECT_EQ(c.line, (dir / "none.ewmesh").string() + ": No such file or directory");
  std::filesystem::remove_all(dir);
}

// A mapped file's keys drive the animation where they lie, with the same result as the same
// keys given as arrays; its sections are the file's bytes.
TEST(MeshFormat, AMappedFilesKeysAnimateAsTheArraysDo) {
  const auto dir = std::filesystem::temp_directory_path() / ("ew-map-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const MeshFile f = sampleMesh(3, makeSphere(1.0f, 4, 2));
  std::string error;
  ASSERT_TRUE(writeMeshFile(dir / "s.ewmesh", f, error)) << error;
  MappedMesh m;
  ASSERT_TRUE(mapMeshFile(dir / "s.ewmesh", m, error)) << error;
  ASSERT_TRUE(m.file);
  EXPECT_EQ(0, std::memcmp(m.mesh.vertices.data(), f.mesh.vertices.data(), f.mesh.vertices.size() * sizeof(Vertex)));
  EXPECT_TRUE(std::ranges::equal(m.mesh.indices, f.mesh.indices));
  ASSERT_EQ(m.keyCount(), 3u);
  for (size_t k = 0; k < 3; ++k)
    for (size_t v = 0; v < 15; ++v) {
      const KeyVertex a = m.keyVertex(k, v), &b = f.keyframes[k].vertices[v];
      ASSERT_EQ(0, std::memcmp(&a, &b, sizeof a)) << k << " " << v;
    }
  const KeyframeTrack mapped(m), arrays(f.keyframes);
  m = {};  // the track keeps the mapping
  std::vector<KeyVertex> a(15), b(15), c(15);
  for (const double t : {0.0, 0.3, 0.75, 1.2}) {
    mapped.evaluate(t, a);
    arrays.evaluate(t, b);
    mapped.evaluateScalar(t, c);
    EXPECT_EQ(0, std::memcmp(a.data(), b.data(), a.size() * sizeof(KeyVertex))) << t;
    EXPECT_EQ(0, std::memcmp(a.data(), c.data(), a.size() * sizeof(KeyVertex))) << t;
  }
  std::filesystem::remove_all(dir);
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
    EXPECT_TRUE(error.find(keep < 136 ? "too short" : "(truncated)") != std::string::npos) << keep << ": " << error;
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
