#include "mesh_format.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "file_io.hpp"

#if defined(__x86_64__) || defined(_M_X64)
#define EW_INDEX_SIMD 1
#include <immintrin.h>
#endif

namespace ew {

namespace {
constexpr size_t kHashBytes = 8, kSoaBlockBytes = kSoaBlockFloats * 4;
constexpr size_t kTableAt = 64;
enum Section : size_t { kVertices, kIndices, kKeyTimes, kKeyPoses, kHash, kSections };
constexpr const char* kSectionNames[kSections] = {"vertex", "index", "key time", "key pose", "checksum"};

// Where each section lies for the given counts, and the file's size; false on overflow.
struct Layout {
  uint64_t offset[kSections] = {}, bytes[kSections] = {}, fileSize = 0;
};

bool mul(uint64_t a, uint64_t b, uint64_t& out) { return !__builtin_mul_overflow(a, b, &out); }

bool layoutFor(uint64_t v, uint64_t i, uint64_t k, Layout& l) {
  uint64_t poseBytes = 0;
  if (!mul(v, sizeof(Vertex), l.bytes[kVertices]) || !mul(i, 4, l.bytes[kIndices]) || !mul(k, 4, l.bytes[kKeyTimes]) ||
      !mul(soaBlocks(v), kSoaBlockBytes, poseBytes) || !mul(k, poseBytes, l.bytes[kKeyPoses]))
    return false;
  l.bytes[kHash] = kHashBytes;
  uint64_t at = kMeshHeaderBytes;
  for (size_t s = 0; s < kSections; ++s) {
    if (__builtin_add_overflow(at, kMeshAlignment - 1, &at)) return false;
    l.offset[s] = at / kMeshAlignment * kMeshAlignment;
    if (__builtin_add_overflow(l.offset[s], l.bytes[s], &at)) return false;
  }
  l.fileSize = at;
  return true;
}

template <class T>
T get(const uint8_t* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  return v;
}
template <class T>
void put(std::vector<uint8_t>& out, size_t at, const T& v) { std::memcpy(out.data() + at, &v, sizeof(T)); }

template <class T>
std::span<const T> view(std::span<const uint8_t> bytes, uint64_t offset, uint64_t size) {
  return {reinterpret_cast<const T*>(bytes.data() + offset), size / sizeof(T)};
}

bool finite(std::span<const float> values) {
  return std::all_of(values.begin(), values.end(), [](float f) { return std::isfinite(f); });
}

// Normals and tangents must be unit vectors: a zero one would turn into a NaN in the shaders.
std::string frameError(glm::vec3 normal, glm::vec3 tangent) {
  for (const auto& [v, what] : {std::pair{normal, "normal"}, std::pair{tangent, "tangent"}})
    if (const float l = glm::length(v); std::abs(l - 1.0f) > 1e-3f)
      return std::string(what) + " has length " + std::to_string(l) + ", not 1";
  return {};
}

std::string counts(uint64_t v, uint64_t i, uint64_t k) {
  return std::to_string(v) + " vertices, " + std::to_string(i) + " indices, " + std::to_string(k) + " keyframes";
}

// The structure: header, counts, the table against the layout the counts give, the file size.
bool checkStructure(std::span<const uint8_t> bytes, Layout& l, std::string& why) {
  const uint8_t* p = bytes.data();
  if (bytes.size() < kMeshHeaderBytes + kHashBytes)
    return why = "too short for a mesh header (" + std::to_string(bytes.size()) + " bytes)", false;
  if (std::memcmp(p, kMeshMagic, 8) != 0) return why = "not an Edelweiss mesh (bad magic)", false;
  if (const auto version = get<uint32_t>(p + 8); version != kMeshVersion)
    return why = "mesh format version " + std::to_string(version) + ", this build reads " + std::to_string(kMeshVersion), false;
  const uint64_t v = get<uint32_t>(p + 12), i = get<uint32_t>(p + 16), k = get<uint32_t>(p + 20);
  if (!layoutFor(v, i, k, l)) return why = "counts overflow (" + counts(v, i, k) + ")", false;
  if (l.fileSize != bytes.size())
    return why = "the header's counts (" + counts(v, i, k) + ") need " + std::to_string(l.fileSize) + " bytes, the file has " +
                 std::to_string(bytes.size()) + (bytes.size() < l.fileSize ? " (truncated)" : ""),
           false;
  for (size_t s = 0; s < kHash; ++s) {
    const auto offset = get<uint64_t>(p + kTableAt + 16 * s), size = get<uint64_t>(p + kTableAt + 16 * s + 8);
    const std::string section = std::string(kSectionNames[s]) + " section at offset " + std::to_string(offset);
    if (offset % kMeshAlignment != 0) return why = section + " is not " + std::to_string(kMeshAlignment) + "-byte aligned", false;
    if (offset != l.offset[s] || size != l.bytes[s])
      return why = section + ", " + std::to_string(size) + " bytes: the counts put it at " + std::to_string(l.offset[s]) + ", " +
                   std::to_string(l.bytes[s]) + " bytes",
             false;
  }
  return true;
}

// What the load checks past the structure and the hash: what GL or the animation would
// misbehave on (an index past the vertices, keys out of order), and the header's floats.
bool checkLoad(const MeshSections& m, std::string& why) {
  const size_t v = m.mesh.vertices.size(), i = m.mesh.indices.size();
  if (v == 0 || i == 0) return why = "empty mesh", false;
  if (i % 3 != 0) return why = std::to_string(i) + " indices is not a whole number of triangles", false;
  if (!finite({&m.bounds.center.x, 3}) || !std::isfinite(m.bounds.radius) || m.bounds.radius < 0.0f)
    return why = "bad bounding sphere", false;
  if (!finite({&m.box.min.x, 3}) || !finite({&m.box.max.x, 3}) || glm::any(glm::greaterThan(m.box.min, m.box.max)))
    return why = "bad box", false;
  for (size_t n = 0; n < m.keyTimes.size(); ++n)
    if (!std::isfinite(m.keyTimes[n]) || (n > 0 && m.keyTimes[n] <= m.keyTimes[n - 1]))
      return why = "keyframe " + std::to_string(n) + " time is not after the one before", false;
  if (const size_t n = firstIndexAtLeast(m.mesh.indices, static_cast<uint32_t>(v)); n < i)
    return why = "index " + std::to_string(n) + " is " + std::to_string(m.mesh.indices[n]) + ", past the " + std::to_string(v) +
                 " vertices",
           false;
  return true;
}

bool inside(glm::vec3 p, const MeshSections& m) {
  const float reach = m.bounds.radius * (1.0f + 1e-5f) + 1e-6f;
  return glm::distance(p, m.bounds.center) <= reach && glm::all(glm::greaterThanEqual(p, m.box.min)) &&
         glm::all(glm::lessThanEqual(p, m.box.max));
}

std::string vertexError(const Vertex& x) {
  if (std::string e = frameError(x.normal, glm::vec3(x.tangent)); !e.empty()) return e;
  if (x.tangent.w != 1.0f && x.tangent.w != -1.0f) return "handedness is not +1 or -1";
  return {};
}

// Key k's poses: finite, unit frames, inside the bounds, the last block's padding a copy.
std::string keyError(const MeshSections& m, size_t k) {
  const std::string key = "keyframe " + std::to_string(k);
  const SoaKeyView s = m.key(k);
  if (!finite(s.data)) return key + " holds a NaN or infinity";
  for (size_t n = 0; n < s.vertexCount; ++n) {
    const KeyVertex x = m.keyVertex(k, n);
    if (std::string e = frameError(x.normal, x.tangent); !e.empty()) return key + " vertex " + std::to_string(n) + ": " + e;
    if (!inside(x.position, m)) return key + " vertex " + std::to_string(n) + " lies outside the bounds";
  }
  const size_t last = s.vertexCount - 1, block = last / 4;
  for (size_t lane = last % 4 + 1; lane < 4; ++lane)
    for (size_t c = 0; c < 9; ++c)
      if (std::memcmp(&s.data[block * kSoaBlockFloats + c * 4 + lane], &s.data[block * kSoaBlockFloats + c * 4 + last % 4], 4) != 0)
        return key + ": its padding is not a copy of the last vertex";
  return {};
}
}  // namespace

SoaKeyframe toSoa(const Keyframe& key) {
  SoaKeyframe s;
  s.vertexCount = key.vertices.size();
  s.data.resize(soaBlocks(s.vertexCount) * kSoaBlockFloats);
  const float* flat = reinterpret_cast<const float*>(key.vertices.data());
  for (size_t block = 0; block < soaBlocks(s.vertexCount); ++block)
    for (size_t lane = 0; lane < 4; ++lane) {
      const size_t v = std::min(block * 4 + lane, s.vertexCount - 1);
      for (size_t c = 0; c < 9; ++c) s.data[block * kSoaBlockFloats + c * 4 + lane] = flat[v * 9 + c];
    }
  return s;
}

Keyframe toAos(SoaKeyView s, float time) {
  Keyframe k{time, std::vector<KeyVertex>(s.vertexCount)};
  float* flat = reinterpret_cast<float*>(k.vertices.data());
  for (size_t v = 0; v < s.vertexCount; ++v)
    for (size_t c = 0; c < 9; ++c) flat[v * 9 + c] = s.data[(v / 4) * kSoaBlockFloats + c * 4 + v % 4];
  return k;
}

SoaKeyView MeshSections::key(size_t k) const {
  const size_t v = mesh.vertices.size(), floats = soaBlocks(v) * kSoaBlockFloats;
  return {v, keyPoses.subspan(k * floats, floats)};
}

KeyVertex MeshSections::keyVertex(size_t k, size_t v) const {
  const float* block = key(k).data.data() + (v / 4) * kSoaBlockFloats + v % 4;
  const auto at = [&](size_t c) { return glm::vec3(block[4 * c], block[4 * (c + 1)], block[4 * (c + 2)]); };
  return {at(0), at(3), at(6)};
}

std::vector<uint8_t> encodeMesh(const MeshFile& f) {
  const size_t v = f.mesh.vertices.size();
  Layout l;
  if (!layoutFor(v, f.mesh.indices.size(), f.keyframes.size(), l)) throw std::invalid_argument("mesh too large to encode");
  Aabb box = computeAabb(f.mesh.vertices);
  for (const Keyframe& k : f.keyframes) {
    if (k.vertices.size() != v)
      throw std::invalid_argument("keyframe of " + std::to_string(k.vertices.size()) + " vertices for a mesh of " + std::to_string(v));
    for (const KeyVertex& x : k.vertices) box = {glm::min(box.min, x.position), glm::max(box.max, x.position)};
  }
  std::vector<uint8_t> out(l.fileSize, 0);
  std::memcpy(out.data(), kMeshMagic, 8);
  put(out, 8, kMeshVersion);
  put(out, 12, static_cast<uint32_t>(v));
  put(out, 16, static_cast<uint32_t>(f.mesh.indices.size()));
  put(out, 20, static_cast<uint32_t>(f.keyframes.size()));
  put(out, 24, glm::vec4(f.bounds.center, f.bounds.radius));
  put(out, 40, box);
  for (size_t s = 0; s < kHash; ++s) {
    put(out, kTableAt + 16 * s, l.offset[s]);
    put(out, kTableAt + 16 * s + 8, l.bytes[s]);
  }
  if (v > 0) std::memcpy(out.data() + l.offset[kVertices], f.mesh.vertices.data(), l.bytes[kVertices]);
  if (!f.mesh.indices.empty()) std::memcpy(out.data() + l.offset[kIndices], f.mesh.indices.data(), l.bytes[kIndices]);
  for (size_t k = 0; k < f.keyframes.size(); ++k) {
    put(out, l.offset[kKeyTimes] + 4 * k, f.keyframes[k].time);
    const SoaKeyframe s = toSoa(f.keyframes[k]);
    std::memcpy(out.data() + l.offset[kKeyPoses] + k * s.data.size() * 4, s.data.data(), s.data.size() * 4);
  }
  put(out, l.offset[kHash], xxh3(std::span(out).first(l.offset[kHash])));
  return out;
}

bool parseMesh(std::span<const uint8_t> bytes, const std::string& name, MeshSections& out, std::string& error) {
  std::string why;
  Layout l;
  if (reinterpret_cast<uintptr_t>(bytes.data()) % alignof(Vertex) != 0) why = "its bytes lie at an unaligned address";
  else if (checkStructure(bytes, l, why) && get<uint64_t>(bytes.data() + l.offset[kHash]) != xxh3(bytes.first(l.offset[kHash])))
    why = "checksum mismatch: the file is damaged";
  if (!why.empty()) return error = name + ": " + why, false;
  MeshSections m;
  m.mesh = {view<Vertex>(bytes, l.offset[kVertices], l.bytes[kVertices]), view<uint32_t>(bytes, l.offset[kIndices], l.bytes[kIndices])};
  const auto sphere = get<glm::vec4>(bytes.data() + 24);
  m.bounds = {glm::vec3(sphere), sphere.w};
  m.box = get<Aabb>(bytes.data() + 40);
  m.keyTimes = view<float>(bytes, l.offset[kKeyTimes], l.bytes[kKeyTimes]);
  m.keyPoses = view<float>(bytes, l.offset[kKeyPoses], l.bytes[kKeyPoses]);
  if (!checkLoad(m, why)) return error = name + ": " + why, false;
  out = m;
  return true;
}

bool checkMeshContent(std::span<const uint8_t> bytes, const MeshSections& m, const std::string& name, std::string& error) {
  const auto fail = [&](const std::string& why) { return error = name + ": " + why, false; };
  const auto at = [&](const void* p) { return static_cast<size_t>(static_cast<const uint8_t*>(p) - bytes.data()); };
  const size_t sectionEnds[] = {at(m.mesh.vertices.data() + m.mesh.vertices.size()), at(m.mesh.indices.data() + m.mesh.indices.size()),
                                at(m.keyTimes.data() + m.keyTimes.size()), at(m.keyPoses.data() + m.keyPoses.size())};
  for (size_t end : sectionEnds)
    for (size_t n = end; n % kMeshAlignment != 0 && n < bytes.size(); ++n)
      if (bytes[n] != 0) return fail("byte " + std::to_string(n) + ", between two sections, is not 0");
  const std::span<const Vertex> vs = m.mesh.vertices;
  if (!finite({reinterpret_cast<const float*>(vs.data()), vs.size() * sizeof(Vertex) / 4})) return fail("a vertex holds a NaN or infinity");
  for (size_t n = 0; n < vs.size(); ++n) {
    if (const std::string e = vertexError(vs[n]); !e.empty()) return fail("vertex " + std::to_string(n) + ": " + e);
    if (!inside(vs[n].position, m)) return fail("vertex " + std::to_string(n) + " lies outside the bounds");
  }
  for (size_t k = 0; k < m.keyCount(); ++k)
    if (const std::string e = keyError(m, k); !e.empty()) return fail(e);
  return true;
}

bool decodeMesh(std::span<const uint8_t> bytes, const std::string& name, MeshFile& out, std::string& error) {
  MeshSections m;
  if (!parseMesh(bytes, name, m, error) || !checkMeshContent(bytes, m, name, error)) return false;
  MeshFile f;
  f.mesh.vertices.assign(m.mesh.vertices.begin(), m.mesh.vertices.end());
  f.mesh.indices.assign(m.mesh.indices.begin(), m.mesh.indices.end());
  f.bounds = m.bounds;
  for (size_t k = 0; k < m.keyCount(); ++k) f.keyframes.push_back(toAos(m.key(k), m.keyTimes[k]));
  out = std::move(f);
  return true;
}

bool writeMeshFile(const std::filesystem::path& path, const MeshFile& file, std::string& error) {
  return writeFileAtomic(path, encodeMesh(file), error);
}

bool mapMeshFile(const std::filesystem::path& path, MappedMesh& out, std::string& error) {
  auto file = std::make_shared<MappedFile>();
  MappedMesh m;
  if (!file->open(path, error) || !parseMesh(file->bytes(), path.string(), m, error)) return false;
  m.file = std::move(file);
  out = std::move(m);
  return true;
}

bool loadMeshFile(const std::filesystem::path& path, MeshFile& out, std::string& error) {
  MappedFile file;
  return file.open(path, error) && decodeMesh(file.bytes(), path.string(), out, error);
}

MeshCheck checkMeshFile(const std::filesystem::path& path) {
  MappedFile file;
  MeshSections m;
  std::string error;
  if (!file.open(path, error) || !parseMesh(file.bytes(), path.string(), m, error) ||
      !checkMeshContent(file.bytes(), m, path.string(), error))
    return {false, error};
  char size[32];
  std::snprintf(size, sizeof size, "%.1f MB", static_cast<double>(file.bytes().size()) / 1e6);
  return {true, path.string() + ": " + std::to_string(m.mesh.vertices.size()) + " vertices, " +
                    std::to_string(m.mesh.indices.size() / 3) + " triangles, " + std::to_string(m.keyCount()) + " keyframes, " +
                    size + ", ok"};
}

size_t firstIndexAtLeastScalar(std::span<const uint32_t> indices, uint32_t limit) {
  for (size_t n = 0; n < indices.size(); ++n)
    if (indices[n] >= limit) return n;
  return indices.size();
}

#ifdef EW_INDEX_SIMD
// Both go a chunk at a time with no branch inside it, and let the scalar twin find the index in
// a chunk that holds one (and in the tail).
size_t firstIndexAtLeastSse2(std::span<const uint32_t> indices, uint32_t limit) {
  constexpr size_t kChunk = 16;
  // SSE2 compares signed only: with the sign bits flipped, x < limit unsigned is limit > x signed.
  const __m128i flip = _mm_set1_epi32(INT32_MIN), l = _mm_xor_si128(_mm_set1_epi32(static_cast<int>(limit)), flip);
  size_t n = 0;
  for (; n + kChunk <= indices.size(); n += kChunk) {
    __m128i below = _mm_set1_epi32(-1);
    for (size_t j = 0; j < kChunk; j += 4) {
      const __m128i x = _mm_loadu_si128(reinterpret_cast<const __m128i*>(indices.data() + n + j));
      below = _mm_and_si128(below, _mm_cmpgt_epi32(l, _mm_xor_si128(x, flip)));
    }
    if (_mm_movemask_epi8(below) != 0xffff) return n + firstIndexAtLeastScalar(indices.subspan(n, kChunk), limit);
  }
  return n + firstIndexAtLeastScalar(indices.subspan(n), limit);
}

__attribute__((target("avx2"))) size_t firstIndexAtLeastAvx2(std::span<const uint32_t> indices, uint32_t limit) {
  constexpr size_t kChunk = 32;
  const __m256i l = _mm256_set1_epi32(static_cast<int>(limit));
  size_t n = 0;
  for (; n + kChunk <= indices.size(); n += kChunk) {
    const auto* p = reinterpret_cast<const __m256i*>(indices.data() + n);
    const __m256i m = _mm256_max_epu32(_mm256_max_epu32(_mm256_loadu_si256(p), _mm256_loadu_si256(p + 1)),
                                       _mm256_max_epu32(_mm256_loadu_si256(p + 2), _mm256_loadu_si256(p + 3)));
    // max(m, limit) == m exactly where m >= limit.
    if (_mm256_movemask_epi8(_mm256_cmpeq_epi32(_mm256_max_epu32(m, l), m)) != 0)
      return n + firstIndexAtLeastScalar(indices.subspan(n, kChunk), limit);
  }
  return n + firstIndexAtLeastScalar(indices.subspan(n), limit);
}

bool avx2Available() {
  static const bool has = __builtin_cpu_supports("avx2");
  return has;
}
#else
size_t firstIndexAtLeastSse2(std::span<const uint32_t> indices, uint32_t limit) { return firstIndexAtLeastScalar(indices, limit); }
size_t firstIndexAtLeastAvx2(std::span<const uint32_t> indices, uint32_t limit) { return firstIndexAtLeastScalar(indices, limit); }
bool avx2Available() { return false; }
#endif

size_t firstIndexAtLeast(std::span<const uint32_t> indices, uint32_t limit) {
  return avx2Available() ? firstIndexAtLeastAvx2(indices, limit) : firstIndexAtLeastSse2(indices, limit);
}

}  // namespace ew
