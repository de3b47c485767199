// Procedural sculpts: a recipe (assets/sculpts/*.json) is a list of parts, each a primitive
// (sphere, ellipsoid, round cone, rounded box, torus) placed, optionally mirrored across x = 0,
// and combined with the shape so far by smooth union, smooth subtraction or intersection; then
// detail layers (scales, folds, chisel marks) displace the surface. The result is a signed
// distance function: negative inside, positive outside, in metres. Convention for every statue:
// +Y up, facing +Z, symmetric in X, standing on y = 0.
#pragma once
#include <glm/glm.hpp>
#include <nlohmann/json_fwd.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace ew::bake {

struct Material {
  std::string name;
  glm::vec3 albedo{0.5f};
  float specular = 0.2f, shininess = 32.0f;
};

enum class Shape { Sphere, Ellipsoid, RoundCone, Box, Torus };
enum class Op { Union, Subtract, Intersect };

struct Part {
  std::string name;
  Shape shape = Shape::Sphere;
  Op op = Op::Union;
  glm::vec3 center{0.0f};        // sphere, ellipsoid, box, torus
  glm::vec3 radii{0.1f};         // ellipsoid radii; box half size; torus (major, minor, -)
  glm::vec3 a{0.0f}, b{0.0f};    // round cone ends
  float ra = 0.1f, rb = 0.1f;    // round cone radii at a and b; sphere radius is ra
  float round = 0.0f;            // box edge rounding
  glm::mat3 toLocal{1.0f};       // inverse rotation (from "rotate": degrees about x, y, z)
  glm::vec3 scale{1.0f};         // squash about the part's centre (a cone's end a): flat ears, blades
  float blend = 0.0f;            // smooth-min radius with what came before
  int material = 0;
  // Bounding sphere of the part, for skipping it far away.
  glm::vec3 boundCenter{0.0f};
  float boundRadius = 0.0f;
};

enum class DetailType { Scales, Folds, Chisel };

struct Detail {
  DetailType type = DetailType::Scales;
  float size = 0.01f;   // feature size in metres
  float depth = 0.001f;  // displacement amplitude in metres
  glm::vec3 axis{0, 1, 0};  // folds: the direction across the folds
  // Only inside this sphere (fading over its outer 30%); radius 0 = everywhere.
  glm::vec3 regionCenter{0.0f};
  float regionRadius = 0.0f;
  std::vector<int> materials;  // only on these materials; empty = all
};

struct Sculpt {
  std::string name;
  float cell = 0.005f;  // grid spacing of the detailed mesh, metres
  std::vector<Part> parts;
  std::vector<Detail> details;
  std::vector<Material> materials;
  glm::vec3 boundsMin{0.0f}, boundsMax{0.0f};
  float maxDisplacement = 0.0f;  // sum of detail depths: how far detail can move the surface
};

// Reads a recipe; throws std::runtime_error naming the file and the offending field.
Sculpt loadSculpt(const std::filesystem::path& path);
Sculpt parseSculpt(const std::string& json, const std::string& name);
Sculpt parseSculpt(const nlohmann::json& json, const std::string& name);

struct Sample {
  float distance;
  int material;
};

// The distance to one part's own shape (before it is combined with the others): negative inside.
float partDistance(const Part& part, glm::vec3 p);
// The parts that can matter within `radius` of `p`, as indices in order.
void partsNear(const Sculpt& s, glm::vec3 p, float radius, std::vector<int>& out);
// The distance at p, using only `parts` (all parts when null).
Sample evaluate(const Sculpt& s, glm::vec3 p, const std::vector<int>* parts = nullptr);
glm::vec3 gradient(const Sculpt& s, glm::vec3 p, const std::vector<int>* parts, float h);

}  // namespace ew::bake
