#include "mesh_format.hpp"

#include <cmath>
#include <cstring>

#include "file_io.hpp"

namespace ew {

namespace {
constexpr size_t kHeaderBytes = 40, kChecksumBytes = 8;

// Appends into a buffer sized up front.
struct Writer {
  std::vector<uint8_t>& out;
  size_t at = 0;
  void bytes(const void* p, size_t n) {
    std::memcpy(out.data() + at, p, n);
    at += n;
  }
  template <class T>
  void put(const T& v) { bytes(&v, sizeof(T)); }
  template <class T>
  void array(const std::vector<T>& v) { bytes(v.data(), v.size() * sizeof(T)); }
};

template <class T>
T get(const uint8_t* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  return v;
}

// Normals and tangents must be unit vectors: a zero one would turn into a NaN in the shaders.
std::string frameError(glm::vec3 normal, glm::vec3 tangent) {
  for (const auto& [v, what] : {std::pair{normal, "normal"}, std::pair{tangent, "tangent"}})
    if (const float l = glm::length(v); std::abs(l - 1.0f) > 1e-3f)
      return std::string(what) + " has length " + std::to_string(l) + ", not 1";
  return {};
}

bool finite(std::span<const float> values) {
  for (float f : values)
    if (!std::isfinite(f)) return false;
  return true;
}

// a * b + c, false on overflow.
bool mulAdd(uint64_t a, uint64_t b, uint64_t c, uint64_t& out) {
  uint64_t m = 0;
  return !__builtin_mul_overflow(a, b, &m) && !__builtin_add_overflow(m, c, &out);
}
}  // namespace

std::vector<uint8_t> encodeMesh(const MeshFile& f) {
  size_t size = kHeaderBytes + f.mesh.vertices.size() * sizeof(Vertex) + f.mesh.indices.size() * 4 + kChecksumBytes;
  for (const Keyframe& k : f.keyframes) size += 4 + k.vertices.size() * sizeof(KeyVertex);
  std::vector<uint8_t> out(size);
  Writer w{out};
  w.bytes(kMeshMagic, 8);
  w.put(kMeshVersion);
  w.put(static_cast<uint32_t>(f.mesh.vertices.size()));
  w.put(static_cast<uint32_t>(f.mesh.indices.size()));
  w.put(static_cast<uint32_t>(f.keyframes.size()));
  w.put(f.bounds.center);
  w.put(f.bounds.radius);
  w.array(f.mesh.vertices);
  w.array(f.mesh.indices);
  for (const Keyframe& k : f.keyframes) {
    w.put(k.time);
    w.array(k.vertices);
  }
  w.put(fnv1a64(std::span(out).first(w.at)));
  return out;
}

bool decodeMesh(std::span<const uint8_t> bytes, const std::string& name, MeshFile& out, std::string& error) {
  const auto fail = [&](const std::string& why) {
    error = name + ": " + why;
    return false;
  };
  if (bytes.size() < kHeaderBytes + kChecksumBytes)
    return fail("too short for a mesh header (" + std::to_string(bytes.size()) + " bytes)");
  if (std::memcmp(bytes.data(), kMeshMagic, 8) != 0) return fail("not an Edelweiss mesh (bad magic)");
  const uint8_t* p = bytes.data();
  const auto version = get<uint32_t>(p + 8);
  if (version != kMeshVersion)
    return fail("mesh format version " + std::to_string(version) + ", this build reads " + std::to_string(kMeshVersion));
  const uint64_t v = get<uint32_t>(p + 12), i = get<uint32_t>(p + 16), k = get<uint32_t>(p + 20);
  uint64_t size = kHeaderBytes + kChecksumBytes, keyBytes = 0;
  if (!mulAdd(v, sizeof(Vertex), size, size) || !mulAdd(i, 4, size, size) ||
      !mulAdd(v, sizeof(KeyVertex), 4, keyBytes) || !mulAdd(k, keyBytes, size, size))
    return fail("counts overflow (" + std::to_string(v) + " vertices, " + std::to_string(k) + " keyframes)");
  if (size != bytes.size())
    return fail("the header's counts (" + std::to_string(v) + " vertices, " + std::to_string(i) + " indices, " +
                std::to_string(k) + " keyframes) need " + std::to_string(size) + " bytes, the file has " +
                std::to_string(bytes.size()) + (bytes.size() < size ? " (truncated)" : ""));
  const uint64_t stored = get<uint64_t>(p + bytes.size() - kChecksumBytes);
  if (stored != fnv1a64(bytes.first(bytes.size() - kChecksumBytes))) return fail("checksum mismatch: the file is damaged");
  if (v == 0 || i == 0) return fail("empty mesh");
  if (i % 3 != 0) return fail(std::to_string(i) + " indices is not a whole number of triangles");

  const auto bounds = get<glm::vec4>(p + 24);
  if (!finite({&bounds.x, 4}) || bounds.w < 0.0f) return fail("bad bounding sphere");
  MeshFile f;
  f.bounds = {glm::vec3(bounds), bounds.w};
  f.mesh.vertices.resize(v);
  f.mesh.indices.resize(i);
  size_t at = kHeaderBytes;
  std::memcpy(f.mesh.vertices.data(), p + at, v * sizeof(Vertex));
  at += v * sizeof(Vertex);
  std::memcpy(f.mesh.indices.data(), p + at, i * 4);
  at += i * 4;
  if (!finite({reinterpret_cast<const float*>(f.mesh.vertices.data()), v * sizeof(Vertex) / 4}))
    return fail("a vertex holds a NaN or infinity");
  for (uint64_t n = 0; n < v; ++n) {
    const Vertex& x = f.mesh.vertices[n];
    if (const std::string e = frameError(x.normal, glm::vec3(x.tangent)); !e.empty())
      return fail("vertex " + std::to_string(n) + ": " + e);
    if (x.tangent.w != 1.0f && x.tangent.w != -1.0f) return fail("vertex " + std::to_string(n) + ": handedness is not +1 or -1");
  }
  for (uint64_t n = 0; n < i; ++n)
    if (f.mesh.indices[n] >= v)
      return fail("index " + std::to_string(n) + " is " + std::to_string(f.mesh.indices[n]) + ", past the " +
                  std::to_string(v) + " vertices");
  f.keyframes.resize(k);
  for (uint64_t n = 0; n < k; ++n) {
    Keyframe& key = f.keyframes[n];
    key.time = get<float>(p + at);
    at += 4;
    if (!std::isfinite(key.time) || (n > 0 && key.time <= f.keyframes[n - 1].time))
      return fail("keyframe " + std::to_string(n) + " time is not after the one before");
    key.vertices.resize(v);
    std::memcpy(key.vertices.data(), p + at, v * sizeof(KeyVertex));
    at += v * sizeof(KeyVertex);
    if (!finite({reinterpret_cast<const float*>(key.vertices.data()), v * sizeof(KeyVertex) / 4}))
      return fail("keyframe " + std::to_string(n) + " holds a NaN or infinity");
    for (uint64_t m = 0; m < v; ++m)
      if (const std::string e = frameError(key.vertices[m].normal, key.vertices[m].tangent); !e.empty())
        return fail("keyframe " + std::to_string(n) + " vertex " + std::to_string(m) + ": " + e);
  }
  out = std::move(f);
  return true;
}

bool writeMeshFile(const std::filesystem::path& path, const MeshFile& file, std::string& error) {
  return writeFileAtomic(path, encodeMesh(file), error);
}

bool loadMeshFile(const std::filesystem::path& path, MeshFile& out, std::string& error) {
  MappedFile file;
  return file.open(path, error) && decodeMesh(file.bytes(), path.string(), out, error);
}

}  // namespace ew
