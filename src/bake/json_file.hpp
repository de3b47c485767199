// The baker's JSON inputs (recipes, manifests, the scene layout): reading one whole, and the
// one field shape they all share, with errors that name the file and the field.
#pragma once
#include <glm/vec3.hpp>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>

namespace ew::bake {

// Throws std::runtime_error "PATH: cannot open" or "PATH: not valid JSON (...)".
nlohmann::json readJson(const std::filesystem::path& path);
nlohmann::json parseJson(const std::string& text, const std::string& name);

// [x, y, z] of finite numbers; throws "WHERE: expected [x, y, z]".
glm::vec3 vec3Of(const nlohmann::json& j, const std::string& where);

}  // namespace ew::bake
