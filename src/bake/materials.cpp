#include "materials.hpp"

#include "json_file.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <stdexcept>

namespace ew::bake {

namespace {
float hash(int x, int y, int salt) {
  uint32_t h = static_cast<uint32_t>(x) * 374761393u + static_cast<uint32_t>(y) * 668265263u + static_cast<uint32_t>(salt) * 2246822519u;
  h = (h ^ (h >> 13)) * 1274126177u;
  return static_cast<float>((h ^ (h >> 16)) & 0xffffff) / 16777216.0f;
}

// Value noise on a lattice of `cells` per side that wraps, so the square tiles seamlessly.
float periodicNoise(glm::vec2 uv, int cells, int salt) {
  const glm::vec2 p = uv * static_cast<float>(cells);
  const glm::ivec2 i(glm::floor(p));
  const glm::vec2 f = p - glm::floor(p), s = f * f * (3.0f - 2.0f * f);
  const auto at = [&](int x, int y) { return hash(((x % cells) + cells) % cells, ((y % cells) + cells) % cells, salt); };
  const float a = at(i.x, i.y), b = at(i.x + 1, i.y), c = at(i.x, i.y + 1), d = at(i.x + 1, i.y + 1);
  return glm::mix(glm::mix(a, b, s.x), glm::mix(c, d, s.x), s.y);
}

float fbm(glm::vec2 uv, int cells, int salt) {
  return 0.55f * periodicNoise(uv, cells, salt) + 0.3f * periodicNoise(uv, cells * 2, salt + 1) +
         0.15f * periodicNoise(uv, cells * 4, salt + 2);
}

}  // namespace

SurfaceMaps makeSurface(const std::filesystem::path& path) {
  const nlohmann::json j = readJson(path);
  SurfaceMaps m;
  const std::string where = path.string();
  try {
    m.name = j.at("name").get<std::string>();
    m.size = j.at("texture").get<int>();
    m.period = {j.at("period")[0].get<float>(), j.at("period")[1].get<float>()};
    m.depth = j.at("depth").get<float>();
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(where + ": " + e.what());
  }
  if (m.size < 16 || m.size > 8192 || (m.size & (m.size - 1))) throw std::runtime_error(where + ".texture: a power of two from 16 to 8192");
  if (m.period.x <= 0 || m.period.y <= 0 || m.depth < 0) throw std::runtime_error(where + ": period must be positive, depth not negative");
  const int cols = j.at("tiles")[0].get<int>(), rows = j.at("tiles")[1].get<int>();
  const float rowOffset = j.value("rowOffset", 0.0f), mortar = j.value("mortar", 0.0f), bevel = j.value("bevel", 0.0f);
  const float variation = j.value("colourVariation", 0.0f), roughness = j.value("roughness", 0.3f);
  const int cells = std::max(1, j.value("noiseCells", 16));
  const glm::vec3 colour = vec3Of(j.value("colour", nlohmann::json()), where + ".colour");
  const glm::vec3 mortarColour = vec3Of(j.value("mortarColour", nlohmann::json()), where + ".mortarColour");
  const float spec = j.value("specular", 0.2f), mortarSpec = j.value("mortarSpecular", 0.05f);

  const size_t n = static_cast<size_t>(m.size) * static_cast<size_t>(m.size);
  m.height.resize(n);
  m.albedo.resize(n);
  m.specular.resize(n);
  m.normal.resize(n);
  for (int y = 0; y < m.size; ++y)
    for (int x = 0; x < m.size; ++x) {
      const glm::vec2 uv((x + 0.5f) / m.size, (y + 0.5f) / m.size);
      const size_t i = static_cast<size_t>(y) * static_cast<size_t>(m.size) + static_cast<size_t>(x);
      float onTile = 1.0f;
      glm::ivec2 tile(0);
      if (cols > 0 && rows > 0) {
        const float fy = uv.y * static_cast<float>(rows);
        const int row = static_cast<int>(std::floor(fy));
        const float fx = uv.x * static_cast<float>(cols) + (row % 2 ? rowOffset : 0.0f);
        tile = glm::ivec2(static_cast<int>(std::floor(fx)) % cols, row);
        // Distance to the nearest joint, in metres.
        const glm::vec2 tileSize = m.period / glm::vec2(static_cast<float>(cols), static_cast<float>(rows));
        const glm::vec2 local = glm::vec2(fx - std::floor(fx), fy - std::floor(fy)) * tileSize;
        const float edge = std::min({local.x, tileSize.x - local.x, local.y, tileSize.y - local.y});
        onTile = glm::smoothstep(0.5f * mortar, 0.5f * mortar + std::max(bevel, 1e-4f), edge);
      }
      const float rough = fbm(uv, cells, 1 + tile.x * 7 + tile.y * 13);
      m.height[i] = onTile * (1.0f - roughness * rough) + (1.0f - onTile) * 0.15f * fbm(uv, cells * 4, 99);
      const float shade = 1.0f + variation * (hash(tile.x, tile.y, 5) - 0.5f) * 2.0f;
      const glm::vec3 stone = colour * shade * (0.88f + 0.24f * fbm(uv, cells * 2, 31));
      m.albedo[i] = glm::clamp(glm::mix(mortarColour * (0.9f + 0.2f * rough), stone, onTile), 0.0f, 1.0f);
      m.specular[i] = glm::mix(mortarSpec, spec * (0.6f + 0.8f * (1.0f - rough)), onTile);
    }
  // Normals from the height's slope (wrapping at the edges, as the texture does).
  const glm::vec2 texel = m.period / static_cast<float>(m.size);
  for (int y = 0; y < m.size; ++y)
    for (int x = 0; x < m.size; ++x) {
      const auto h = [&](int xx, int yy) {
        return m.height[static_cast<size_t>((yy + m.size) % m.size) * static_cast<size_t>(m.size) + static_cast<size_t>((xx + m.size) % m.size)];
      };
      const float dx = (h(x + 1, y) - h(x - 1, y)) * m.depth / (2.0f * texel.x);
      const float dy = (h(x, y + 1) - h(x, y - 1)) * m.depth / (2.0f * texel.y);
      m.normal[static_cast<size_t>(y) * static_cast<size_t>(m.size) + static_cast<size_t>(x)] = glm::normalize(glm::vec3(-dx, -dy, 1.0f));
    }
  return m;
}

}  // namespace ew::bake
