// The room's tiling materials, made from recipes (assets/materials/*.json): tiles or blocks in
// courses with mortar joints, or plain plaster, and periodic noise so the square repeats without
// a seam. Height is generated first; the normal map is its slope; albedo and specular follow the
// same tiles. Each map covers `period` metres.
#pragma once
#include <filesystem>
#include <vector>

#include <glm/glm.hpp>

namespace ew::bake {

struct SurfaceMaps {
  std::string name;
  int size = 0;
  glm::vec2 period{1.0f};         // metres the square covers
  std::vector<float> height;      // 0 (mortar) .. 1 (tile face)
  std::vector<glm::vec3> normal;  // tangent space: x along u, y along v
  std::vector<glm::vec3> albedo;
  std::vector<float> specular;
  float depth = 0.0f;             // metres between height 0 and 1
};

// Throws std::runtime_error naming the file and field.
SurfaceMaps makeSurface(const std::filesystem::path& recipe);

}  // namespace ew::bake
