// The .ewmesh binary mesh format: what the baker writes and the renderer loads with one read.
// Little-endian, no padding:
//
//   offset  size            field
//   0       8               magic "EWMESH\x1a\n" (the \x1a\n catches text-mode and truncated copies)
//   8       4               version, u32 = 1
//   12      4               vertexCount, u32 (> 0)
//   16      4               indexCount, u32 (a multiple of 3, > 0)
//   20      4               keyframeCount, u32
//   24      16              bounding sphere: centre xyz, radius (f32)
//   40      48 * V          vertices: position xyz, normal xyz, tangent xyzw (w = handedness), uv
//   ...     4 * I           indices, u32, each < V
//   ...     K * (4 + 36 V)  keyframes: time (f32, seconds, increasing), then per vertex
//                           position xyz, normal xyz, tangent xyz (handedness as in the base)
//   end-8   8               FNV-1a 64 of every byte before it
//
// The loader checks all of it before it allocates: sizes with overflow-checked arithmetic
// against the file size, the checksum, index ranges, finite floats.
#pragma once
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "mesh.hpp"

namespace ew {

struct KeyVertex {
  glm::vec3 position, normal, tangent;
};
static_assert(sizeof(KeyVertex) == 36);

struct Keyframe {
  float time = 0.0f;
  std::vector<KeyVertex> vertices;  // one per mesh vertex
};

struct MeshFile {
  MeshData mesh;
  BoundingSphere bounds;
  std::vector<Keyframe> keyframes;
};

inline constexpr char kMeshMagic[8] = {'E', 'W', 'M', 'E', 'S', 'H', '\x1a', '\n'};
inline constexpr uint32_t kMeshVersion = 1;

std::vector<uint8_t> encodeMesh(const MeshFile& file);
// `name` is what error messages call the data (the file's path).
bool decodeMesh(std::span<const uint8_t> bytes, const std::string& name, MeshFile& out, std::string& error);

bool writeMeshFile(const std::filesystem::path& path, const MeshFile& file, std::string& error);
bool loadMeshFile(const std::filesystem::path& path, MeshFile& out, std::string& error);

}  // namespace ew
