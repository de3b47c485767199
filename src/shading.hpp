// The frame's formulas in C++, without GL: the light's shadow frustum, the Gaussian weights, the
// bright pass, the tonemap curves, sRGB and Blinn-Phong. The passes compute their uniforms with
// these, and the tests use them as the CPU reference for what the shaders compute
// (shaders/common/*.glsl hold the GLSL twins).
#pragma once
#include <glm/glm.hpp>

#include <array>
#include <string_view>

#include "common/bindings.h"

namespace ew {

struct Aabb {
  glm::vec3 min{0.0f}, max{0.0f};
};

struct PointLight {
  glm::vec3 position{0.0f};
  glm::vec3 color{1.0f};
  float intensity = 1.0f;
  glm::vec3 attenuation{1.0f, 0.0f, 0.0f};  // constant, linear, quadratic
};

struct LightView {
  glm::mat4 view{1.0f}, proj{1.0f}, viewProj{1.0f};
  float fovY = 0.0f;  // radians
  float nearZ = 0.0f, farZ = 0.0f;
};

// A square perspective frustum from the light looking straight down, just wide enough to hold
// every point of the room below the light's height: the floor, and what stands on it.
// The light must be inside the room.
LightView fitShadowFrustum(const PointLight& light, const Aabb& room);

// Normalised weights of a 5-tap Gaussian: centre, 1 and 2 texels away.
std::array<float, 3> gaussianWeights5(float sigma);

float luminance(glm::vec3 c);
glm::vec3 brightPass(glm::vec3 c, float threshold);

enum class Tonemap { Linear = TONEMAP_LINEAR, Reinhard = TONEMAP_REINHARD, Aces = TONEMAP_ACES };
glm::vec3 tonemap(glm::vec3 x, Tonemap op);
const char* tonemapName(Tonemap op);
bool parseTonemap(std::string_view name, Tonemap& op);

float srgbEncode(float linear);
float srgbDecode(float encoded);

glm::vec3 shadePoint(glm::vec3 P, glm::vec3 N, glm::vec3 albedo, float specular, float shininess,
                     glm::vec3 cameraPos, const PointLight& light, glm::vec3 ambient, float shadow);

}  // namespace ew
