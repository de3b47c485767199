// A PLY reader for scanned meshes (the Stanford dragon): ASCII or binary little-endian, plain or
// gzip-compressed, vertex x y z as float or double, faces as index lists (triangles, or polygons
// fanned into triangles). Other vertex properties are skipped.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

namespace ew::bake {

struct PlyMesh {
  std::vector<glm::vec3> positions;
  std::vector<uint32_t> indices;
};

// Throws std::runtime_error naming the file and what is wrong.
PlyMesh loadPly(const std::filesystem::path& path);
PlyMesh parsePly(const std::string& bytes, const std::string& name);

}  // namespace ew::bake
