#include "shading.hpp"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace ew {

LightView fitShadowFrustum(const PointLight& light, std::span<const BoundingSphere> casters, const Aabb& receivers) {
  const glm::vec3 p = light.position;
  const float maxAngle = glm::radians(kMaxShadowHalfAngleDegrees);
  // View space: x = world x, y = world -z, depth = height below the light.
  const auto toView = [&](glm::vec3 w) { return glm::vec3(w.x - p.x, p.z - w.z, p.y - w.y); };
  // Largest angle from the axis towards +x, -x, +y, -y (view) that the fit must reach.
  float angle[4] = {-maxAngle, -maxAngle, -maxAngle, -maxAngle};
  // The receivers hold the casters, so their lowest point is the deepest anything can be.
  float nearest = std::numeric_limits<float>::max();
  const float deepest = p.y - receivers.min.y;
  const auto reach = [&](glm::vec3 v, float radius) {
    const float along[4] = {v.x, -v.x, v.y, -v.y};
    for (int side = 0; side < 4; ++side) {
      // In the plane of the side's axis and the view axis: the sphere's centre at angle phi, and
      // the tangent through the light radius / distance further out.
      const float rho = std::sqrt(along[side] * along[side] + v.z * v.z);
      const float spread = radius >= rho ? maxAngle : std::asin(radius / rho);
      angle[side] = std::max(angle[side], std::min(std::atan2(along[side], v.z) + spread, maxAngle));
    }
    nearest = std::min(nearest, v.z - radius);
  };
  for (const BoundingSphere& s : casters) reach(toView(s.center), s.radius);
  if (casters.empty())  // then the receivers below the light
    for (int i = 0; i < 8; ++i) {
      const glm::vec3 corner((i & 1 ? receivers.max : receivers.min).x, receivers.min.y,
                             (i & 2 ? receivers.max : receivers.min).z);
      reach(toView(corner), 0.0f);
    }
  LightView v;
  v.right = std::tan(angle[0]);
  v.left = -std::tan(angle[1]);
  v.top = std::tan(angle[2]);
  v.bottom = -std::tan(angle[3]);
  // Depth precision is set by near / far: as far out as the nearest caster allows.
  v.nearZ = std::clamp(nearest * 0.99f, 0.05f, deepest * 0.5f);
  v.farZ = 1.01f * deepest;
  v.view = glm::lookAt(p, p - glm::vec3(0, 1, 0), glm::vec3(0, 0, -1));
  v.proj = glm::frustum(v.left * v.nearZ, v.right * v.nearZ, v.bottom * v.nearZ, v.top * v.nearZ, v.nearZ, v.farZ);
  v.viewProj = v.proj * v.view;
  return v;
}

std::array<float, 3> gaussianWeights5(float sigma) {
  std::array<float, 3> w{};
  float sum = 0.0f;
  for (int i = 0; i < 3; ++i) {
    w[i] = std::exp(-static_cast<float>(i * i) / (2.0f * sigma * sigma));
    sum += i == 0 ? w[i] : 2.0f * w[i];
  }
  for (float& x : w) x /= sum;
  return w;
}

float luminance(glm::vec3 c) { return glm::dot(c, glm::vec3(0.2126f, 0.7152f, 0.0722f)); }

glm::vec3 brightPass(glm::vec3 c, float threshold, float knee) {
  const float l = luminance(c);
  float soft = std::clamp(l - threshold + knee, 0.0f, 2.0f * knee);
  soft = soft * soft / std::max(4.0f * knee, 1e-4f);
  return c * (std::max(soft, l - threshold) / std::max(l, 1e-4f));
}

glm::vec3 tonemap(glm::vec3 x, Tonemap op) {
  switch (op) {
    case Tonemap::Reinhard: return x / (1.0f + x);
    case Tonemap::Aces:
      return glm::clamp((x * (2.51f * x + 0.03f)) / (x * (2.43f * x + 0.59f) + 0.14f), 0.0f, 1.0f);
    case Tonemap::Linear: break;
  }
  return glm::clamp(x, 0.0f, 1.0f);
}

const char* tonemapName(Tonemap op) {
  switch (op) {
    case Tonemap::Linear: return "linear";
    case Tonemap::Reinhard: return "reinhard";
    case Tonemap::Aces: return "aces";
  }
  return "?";
}

bool parseTonemap(std::string_view name, Tonemap& op) {
  for (Tonemap t : {Tonemap::Linear, Tonemap::Reinhard, Tonemap::Aces})
    if (name == tonemapName(t)) {
      op = t;
      return true;
    }
  return false;
}

float srgbEncode(float c) {
  c = std::clamp(c, 0.0f, 1.0f);
  return c < 0.0031308f ? c * 12.92f : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
}

float srgbDecode(float c) { return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f); }

glm::vec3 shadePoint(glm::vec3 P, glm::vec3 N, glm::vec3 albedo, float specular, float shininess,
                     glm::vec3 cameraPos, const PointLight& light, glm::vec3 ambient, float shadow) {
  const glm::vec3 toLight = light.position - P;
  const float d = glm::length(toLight);
  const glm::vec3 L = toLight / d;
  const glm::vec3 V = glm::normalize(cameraPos - P);
  const glm::vec3 H = glm::normalize(L + V);
  const float ndl = std::max(glm::dot(N, L), 0.0f);
  const glm::vec3 a = light.attenuation;
  const float att = 1.0f / (a.x + a.y * d + a.z * d * d);
  const float spec = ndl > 0.0f ? specular * std::pow(std::max(glm::dot(N, H), 0.0f), shininess) : 0.0f;
  const glm::vec3 direct = (albedo * ndl + glm::vec3(spec)) * light.color * (light.intensity * att);
  return ambient * albedo + shadow * direct;
}

glm::vec3 clampViewAngle(glm::vec3 v) {
  constexpr float minSin = 0.5f;  // sin 30 degrees
  if (v.z >= minSin) return v;
  const float l = glm::length(glm::vec2(v));
  const glm::vec2 d = l > 1e-6f ? glm::vec2(v) / l : glm::vec2(1.0f, 0.0f);
  return glm::vec3(d * 0.8660254f, minSin);
}

float rayPixels(glm::vec2 ray, glm::vec2 dx, glm::vec2 dy) {
  const float det = dx.x * dy.y - dx.y * dy.x;
  if (!(std::abs(det) > 1e-20f)) return 1e9f;  // no footprint: the angle alone decides
  // inf - inf where the footprint is infinite: NaN, whose int conversion is undefined.
  const float pixels = glm::length(glm::vec2(dy.y * ray.x - dy.x * ray.y, dx.x * ray.y - dx.y * ray.x) / det);
  return pixels < 1e9f ? pixels : 1e9f;
}

int parallaxLayers(glm::vec3 v, float depth, glm::vec2 dx, glm::vec2 dy) {
  v = clampViewAngle(v);
  const int byAngle = static_cast<int>(glm::mix(32.0f, 8.0f, std::clamp(v.z, 0.0f, 1.0f)));
  const float pixels = std::min(rayPixels(glm::vec2(v) / v.z * depth, dx, dy), 64.0f);
  return std::min(byAngle, std::max(4, static_cast<int>(std::ceil(pixels))));
}

glm::vec2 parallaxOffset(glm::vec2 uv, glm::vec3 v, float depth, const std::function<float(glm::vec2)>& below) {
  v = clampViewAngle(v);
  return uv - glm::vec2(v) / v.z * depth * below(uv);
}

glm::vec2 parallaxOcclusion(glm::vec2 uv, glm::vec3 v, float depth, const std::function<float(glm::vec2)>& below, int layers) {
  v = clampViewAngle(v);
  const float step = 1.0f / static_cast<float>(layers);
  const glm::vec2 delta = -glm::vec2(v) / v.z * depth * step;
  glm::vec2 at = uv, before = uv;
  float d = 0.0f, surface = below(uv), beforeGap = surface;
  for (int i = 0; i < layers && d < surface; ++i) {
    before = at;
    beforeGap = surface - d;
    at += delta;
    d += step;
    surface = below(at);
  }
  const float afterGap = surface - d;
  const float t = beforeGap - afterGap > 1e-6f ? beforeGap / (beforeGap - afterGap) : 0.0f;
  return at == uv ? uv : glm::mix(before, at, std::clamp(t, 0.0f, 1.0f));
}

glm::vec3 decodeNormalMap(glm::vec4 texel, bool dxt5nm, float scale) {
  glm::vec3 n;
  if (dxt5nm) {
    n.x = texel.w * 2.0f - 1.0f;  // alpha
    n.y = texel.y * 2.0f - 1.0f;  // green
    n.z = std::sqrt(std::max(1.0f - n.x * n.x - n.y * n.y, 0.0f));
  } else {
    n = glm::vec3(texel) * 2.0f - 1.0f;
  }
  n.x *= scale;
  n.y *= scale;
  const float l2 = glm::dot(n, n);
  return l2 > 1e-12f ? n / std::sqrt(l2) : glm::vec3(0, 0, 1);
}

ShadowLookup shadowLookup(const glm::mat4& lightViewProj, glm::vec3 P, float bias, int size,
                          const std::function<float(glm::ivec2)>& stored) {
  ShadowLookup r;
  r.clip = lightViewProj * glm::vec4(P, 1.0f);
  if (r.clip.w <= 0.0f) return r;
  r.window = glm::vec3(r.clip) / r.clip.w * 0.5f + 0.5f;
  if (glm::any(glm::lessThan(r.window, glm::vec3(0.0f))) || glm::any(glm::greaterThan(r.window, glm::vec3(1.0f)))) return r;
  r.inside = true;
  r.reference = r.window.z - bias;
  const float n = static_cast<float>(size);
  r.texel = glm::clamp(glm::ivec2(glm::floor(glm::vec2(r.window) * n)), glm::ivec2(0), glm::ivec2(size - 1));
  r.lit = 0;
  for (int dy = -1, i = 0; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx, ++i) {
      // As the shader: the tap's uv moves a whole texel, then nearest filtering picks the texel.
      const glm::vec2 uv = glm::vec2(r.window) + glm::vec2(dx, dy) / n;
      const glm::ivec2 t = glm::clamp(glm::ivec2(glm::floor(uv * n)), glm::ivec2(0), glm::ivec2(size - 1));
      r.taps[i] = stored(t);
      r.lit += r.reference <= r.taps[i];
    }
  r.factor = static_cast<float>(r.lit) / 9.0f;
  return r;
}

}  // namespace ew
