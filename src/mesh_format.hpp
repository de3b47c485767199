// The .ewmesh binary mesh format: what the baker writes and the renderer maps and hands to its
// buffers as it lies, one upload per buffer and no per-vertex work on the way. Little-endian;
// every section starts at a multiple of 64 bytes (kMeshAlignment), the gaps between them zero:
//
//   offset  size              field
//   0       8                 magic "EWMESH\x1a\n" (the \x1a\n catches text-mode and truncated copies)
//   8       4                 version, u32 = 2
//   12      4                 vertexCount V, u32 (> 0)
//   16      4                 indexCount I, u32 (a multiple of 3, > 0)
//   20      4                 keyframeCount K, u32
//   24      16                bounding sphere: centre xyz, radius (f32), holding the base and every pose
//   40      24                box: min xyz, max xyz (f32), holding the base and every pose
//   64      64                the sections' table, four times offset u64, bytes u64: vertices,
//                             indices, key times, key poses (empty ones at where they would start)
//   128     48 V              vertices as GpuMesh's vertex buffer takes them (Vertex): position
//                             xyz, normal xyz, tangent xyzw (w = handedness), uv
//   ...     4 I               indices, u32, each < V, the element buffer as it is
//   ...     4 K               key times (f32, seconds, increasing)
//   ...     K * 144 ceil(V/4) key poses as the SSE blend reads them (SoaKeyView): per key, per
//                             block of four vertices, 9 runs of 4 floats (px py pz nx ny nz tx
//                             ty tz), the last block padded with copies of the last vertex;
//                             handedness as in the base vertices
//   ...     8                 XXH3-64 of every byte before it
//
// Two levels of checks. A load (mapMeshFile, the renderer's) checks what costs no more than
// reading the bytes once: the structure in full (magic, version, counts, the table's every
// offset, size and alignment against the file size, with overflow-checked arithmetic), the hash,
// the bounds, the key times and every index (SIMD). The deep check (decodeMesh, loadMeshFile,
// checkMeshFile; the bake runs it on what it wrote) adds the per-vertex content: finite floats,
// unit normals and tangents, handedness +-1, the keys' padding, the bounds holding every vertex
// and pose, the gaps zero.
#pragma once
#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "mesh.hpp"

namespace ew {

class MappedFile;

struct KeyVertex {
  glm::vec3 position, normal, tangent;
};
static_assert(sizeof(KeyVertex) == 36);

struct Keyframe {
  float time = 0.0f;
  std::vector<KeyVertex> vertices;  // one per mesh vertex
};

// One key pose in the blocks the SSE blend reads (src/animation.hpp): per block of 4 vertices,
// 9 runs of 4 floats, kSoaBlockFloats floats a block.
inline constexpr size_t kSoaBlockFloats = 36;
inline constexpr size_t soaBlocks(size_t vertices) { return (vertices + 3) / 4; }
struct SoaKeyView {
  size_t vertexCount = 0;
  std::span<const float> data;  // soaBlocks(vertexCount) * kSoaBlockFloats
};
struct SoaKeyframe {
  size_t vertexCount = 0;
  std::vector<float> data;
  operator SoaKeyView() const { return {vertexCount, data}; }
};
SoaKeyframe toSoa(const Keyframe& key);
Keyframe toAos(SoaKeyView key, float time);  // toSoa's inverse

// A mesh as the bake makes it and the deep check reads it back: owned, base vertices and keys
// as plain arrays.
struct MeshFile {
  MeshData mesh;
  BoundingSphere bounds;
  std::vector<Keyframe> keyframes;
};

// A mesh file's sections where they lie (in a mapping or a buffer the caller keeps).
struct MeshSections {
  MeshView mesh;
  BoundingSphere bounds;
  Aabb box;
  std::span<const float> keyTimes;  // one per key
  std::span<const float> keyPoses;  // keyTimes.size() keys of soaBlocks(V) blocks
  size_t keyCount() const { return keyTimes.size(); }
  SoaKeyView key(size_t k) const;
  KeyVertex keyVertex(size_t k, size_t v) const;  // one vertex of one pose, for tools and tests
};

// A mapped file's sections: the mapping lives as long as any copy of this.
struct MappedMesh : MeshSections {
  std::shared_ptr<const MappedFile> file;
};

inline constexpr char kMeshMagic[8] = {'E', 'W', 'M', 'E', 'S', 'H', '\x1a', '\n'};
inline constexpr uint32_t kMeshVersion = 2;
inline constexpr size_t kMeshAlignment = 64, kMeshHeaderBytes = 128;

// The file's bytes; the box comes from the vertices and poses, the keys go into blocks here.
std::vector<uint8_t> encodeMesh(const MeshFile& file);

// The load's checks (above); `name` is what error messages call the data (the file's path).
bool parseMesh(std::span<const uint8_t> bytes, const std::string& name, MeshSections& out, std::string& error);
// The per-vertex checks on parsed sections; `bytes` are those parseMesh read (for the gaps).
bool checkMeshContent(std::span<const uint8_t> bytes, const MeshSections& mesh, const std::string& name, std::string& error);
// Both, then the content copied out.
bool decodeMesh(std::span<const uint8_t> bytes, const std::string& name, MeshFile& out, std::string& error);

bool writeMeshFile(const std::filesystem::path& path, const MeshFile& file, std::string& error);
// The renderer's load: mapped, the load's checks only.
bool mapMeshFile(const std::filesystem::path& path, MappedMesh& out, std::string& error);
// Mapped, checked in full, copied out (tools, tests).
bool loadMeshFile(const std::filesystem::path& path, MeshFile& out, std::string& error);

// Every check on one file, for `edelweiss check` and the bake: one line, either the figures
// ("raptor.ewmesh: 34626 vertices, 49997 triangles, 9 keyframes, 13.5 MB, ok") or the file's
// name and what is wrong.
struct MeshCheck {
  bool ok = false;
  std::string line;
};
MeshCheck checkMeshFile(const std::filesystem::path& path);

// The position of the first index >= limit, or indices.size() when all are below it. The
// dispatching one uses AVX2 where the CPU has it, else SSE2; the others are its twins, which
// the tests compare (avx2 only where avx2Available()).
size_t firstIndexAtLeast(std::span<const uint32_t> indices, uint32_t limit);
size_t firstIndexAtLeastScalar(std::span<const uint32_t> indices, uint32_t limit);
size_t firstIndexAtLeastSse2(std::span<const uint32_t> indices, uint32_t limit);
size_t firstIndexAtLeastAvx2(std::span<const uint32_t> indices, uint32_t limit);
bool avx2Available();

}  // namespace ew
