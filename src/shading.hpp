// The frame's formulas in C++, without GL: the light's shadow frustum, the Gaussian weights, the
// bright pass, the tonemap curves, sRGB and Blinn-Phong. The passes compute their uniforms with
// these, and the tests use them as the CPU reference for what the shaders compute
// (shaders/common/*.glsl hold the GLSL twins).
#pragma once
#include <glm/glm.hpp>

#include <array>
#include <functional>
#include <span>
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

struct BoundingSphere {
  glm::vec3 center{0.0f};
  float radius = 0.0f;
};

struct LightView {
  glm::mat4 view{1.0f}, proj{1.0f}, viewProj{1.0f};
  // The frustum's sides as tangents of their angles from the axis (straight down), at unit depth:
  // left (-x), right (+x), bottom (+z in the world), top (-z in the world).
  float left = 0.0f, right = 0.0f, bottom = 0.0f, top = 0.0f;
  float nearZ = 0.0f, farZ = 0.0f;
};

// The widest a side of the shadow frustum may open, from straight down: parts of a caster beyond
// it (reaching above the light's horizon) would need a cube map, and count as lit.
inline constexpr float kMaxShadowHalfAngleDegrees = 80.0f;

// A perspective frustum from the light looking straight down, fitted to the shadow casters as the
// light sees them: each side is the plane through the light tangent to the outermost caster's
// bounding sphere, so every point a caster can shadow lies inside (a shadow is the caster's cone
// seen from the light, and the cone stays inside every plane through the apex that holds the
// sphere). Near: the nearest caster; far: the farthest receiver (the receiver box's lowest point).
// Without casters, the frustum holds the receivers below the light.
LightView fitShadowFrustum(const PointLight& light, std::span<const BoundingSphere> casters, const Aabb& receivers);

// Normalised weights of a 5-tap Gaussian: centre, 1 and 2 texels away.
std::array<float, 3> gaussianWeights5(float sigma);

float luminance(glm::vec3 c);
// The part of c above the threshold, hue kept, faded in over threshold -+ knee (color.glsl).
glm::vec3 brightPass(glm::vec3 c, float threshold, float knee);

enum class Tonemap { Linear = TONEMAP_LINEAR, Reinhard = TONEMAP_REINHARD, Aces = TONEMAP_ACES };
glm::vec3 tonemap(glm::vec3 x, Tonemap op);
const char* tonemapName(Tonemap op);
bool parseTonemap(std::string_view name, Tonemap& op);

float srgbEncode(float linear);
float srgbDecode(float encoded);

// Parallax mapping, as shaders/common/parallax.glsl: `v` the direction to the eye in tangent
// space, `depth` the height map's depth in uv units, `below(uv)` how far under the surface the
// height field lies there, 0..1 (1 - the height map's value).
glm::vec3 clampViewAngle(glm::vec3 v);  // to at least 30 degrees above the surface
glm::vec2 parallaxOffset(glm::vec2 uv, glm::vec3 v, float depth, const std::function<float(glm::vec2)>& below);
// The occlusion search's layers for the view `v` (clamped first): 8 looking straight down to 20 at the
// 30-degree clamp, but no more than one per pixel the ray spans on screen, and at least 4. `dx` and
// `dy` are the uv's change from one pixel to the next (dFdx, dFdy). rayPixels is 1e9 (the angle
// decides) where the footprint is degenerate or not finite (a quad's helper pixels can make it so).
float rayPixels(glm::vec2 ray, glm::vec2 dx, glm::vec2 dy);
int parallaxLayers(glm::vec3 v, float depth, glm::vec2 dx, glm::vec2 dy);
glm::vec2 parallaxOcclusion(glm::vec2 uv, glm::vec3 v, float depth, const std::function<float(glm::vec2)>& below, int layers);

// A normal-map texel (0..1 per channel) to a unit tangent-space normal, as normal_map.glsl.
glm::vec3 decodeNormalMap(glm::vec4 texel, bool dxt5nm, float scale);

// A case where N, L, V and H all differ, worked out by hand (tests/unit/test_shading.cpp shows the
// arithmetic): the surface at the origin facing +y, the light at (1, 2, 0), the camera at
// (-1, 1, 1). The CPU formula and the lighting pass are both held to these numbers.
struct HandShadingCase {
  glm::vec3 P{0, 0, 0}, N{0, 1, 0}, cameraPos{-1, 1, 1};
  PointLight light{{1, 2, 0}, {1.0f, 0.9f, 0.8f}, 5.0f, {1.0f, 0.1f, 0.05f}};
  glm::vec3 albedo{0.5f, 0.4f, 0.3f}, ambient{0.02f, 0.03f, 0.04f};
  float specular = 0.8f, shininess = 16.0f;
  glm::vec3 lit{2.3457226f, 1.8410162f, 1.3950063f};  // shadow = 1
  glm::vec3 half{1.1778613f, 0.9265081f, 0.7035032f};  // shadow = 0.5
};

// The lighting pass's shadow lookup (shadowFactor in shaders/common/shadow.glsl) on the CPU, over
// a stored size x size map (`stored(texel)`, rows bottom-up): P projected by the light, 3x3 taps
// of a GL_LEQUAL comparison with nearest filtering and clamped edges. Outside the frustum: lit.
struct ShadowLookup {
  glm::vec4 clip{0.0f};     // lightViewProj * P
  glm::vec3 window{0.0f};   // clip / w * 0.5 + 0.5: map uv and depth
  bool inside = false;      // within the light's frustum (else lit, no taps)
  float reference = 0.0f;   // window.z - bias, what each tap compares with
  glm::ivec2 texel{0};      // the centre tap's texel
  float taps[9] = {};       // stored depths, rows bottom-up from (-1, -1)
  int lit = 9;              // taps with reference <= stored
  float factor = 1.0f;      // lit / 9, or 1 outside
};
ShadowLookup shadowLookup(const glm::mat4& lightViewProj, glm::vec3 P, float bias, int size,
                          const std::function<float(glm::ivec2)>& stored);

glm::vec3 shadePoint(glm::vec3 P, glm::vec3 N, glm::vec3 albedo, float specular, float shininess,
                     glm::vec3 cameraPos, const PointLight& light, glm::vec3 ambient, float shadow);

}  // namespace ew
