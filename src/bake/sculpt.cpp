#include "sculpt.hpp"

#include "json_file.hpp"

#include <glm/gtc/matrix_transform.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ew::bake {

namespace {
using nlohmann::json;

// Polynomial smooth minimum (Quilez): equals min() when a and b differ by more than k.
float smin(float a, float b, float k) {
  if (k <= 0.0f) return std::min(a, b);
  const float h = std::max(k - std::abs(a - b), 0.0f) / k;
  return std::min(a, b) - h * h * k * 0.25f;
}
float smax(float a, float b, float k) { return -smin(-a, -b, k); }

float sdRoundCone(glm::vec3 p, glm::vec3 a, glm::vec3 b, float r1, float r2) {
  // Quilez's exact round cone between two spheres.
  const glm::vec3 ba = b - a;
  const float l2 = glm::dot(ba, ba), rr = r1 - r2, a2 = l2 - rr * rr, il2 = 1.0f / l2;
  const glm::vec3 pa = p - a;
  const float y = glm::dot(pa, ba), z = y - l2;
  const glm::vec3 xv = pa * l2 - ba * y;
  const float x2 = glm::dot(xv, xv), y2 = y * y * l2, z2 = z * z * l2;
  const float k = glm::sign(rr) * rr * rr * x2;
  if (glm::sign(z) * a2 * z2 > k) return std::sqrt(x2 + z2) * il2 - r2;
  if (glm::sign(y) * a2 * y2 < k) return std::sqrt(x2 + y2) * il2 - r1;
  return (std::sqrt(x2 * a2 * il2) + y * rr) * il2 - r1;
}

float sdEllipsoid(glm::vec3 p, glm::vec3 r) {
  const float k0 = glm::length(p / r), k1 = glm::length(p / (r * r));
  return k1 > 0.0f ? k0 * (k0 - 1.0f) / k1 : -std::min({r.x, r.y, r.z});
}

float sdBox(glm::vec3 p, glm::vec3 half, float round) {
  const glm::vec3 q = glm::abs(p) - (half - glm::vec3(round));
  return glm::length(glm::max(q, glm::vec3(0.0f))) + std::min(std::max({q.x, q.y, q.z}), 0.0f) - round;
}

float sdTorus(glm::vec3 p, float major, float minor) {
  const glm::vec2 q(glm::length(glm::vec2(p.x, p.z)) - major, p.y);
  return glm::length(q) - minor;
}

float shapeDistance(const Part& part, glm::vec3 p) {
  switch (part.shape) {
    case Shape::Sphere: return glm::length(p - part.center) - part.ra;
    case Shape::Ellipsoid: return sdEllipsoid(part.toLocal * (p - part.center), part.radii);
    case Shape::RoundCone: return sdRoundCone(p, part.a, part.b, part.ra, part.rb);
    case Shape::Box: return sdBox(part.toLocal * (p - part.center), part.radii, part.round);
    case Shape::Torus: return sdTorus(part.toLocal * (p - part.center), part.radii.x, part.radii.y);
  }
  return 1e9f;
}

}  // namespace

float partDistance(const Part& part, glm::vec3 p) {
  if (part.scale == glm::vec3(1.0f)) return shapeDistance(part, p);
  // A squashed distance field, scaled by the smallest factor so it never overestimates.
  const glm::vec3 pivot = part.shape == Shape::RoundCone ? part.a : part.center;
  const float shrink = std::min({part.scale.x, part.scale.y, part.scale.z});
  return shapeDistance(part, pivot + (p - pivot) / part.scale) * shrink;
}

namespace {

// Hash of an integer lattice point to [0, 1)^3, for the cell noises.
glm::vec3 hash3(glm::ivec3 c) {
  uint32_t h = static_cast<uint32_t>(c.x) * 73856093u ^ static_cast<uint32_t>(c.y) * 19349663u ^
               static_cast<uint32_t>(c.z) * 83492791u;
  glm::vec3 out;
  for (int i = 0; i < 3; ++i) {
    h ^= h >> 16;
    h *= 0x7feb352du;
    h ^= h >> 15;
    h *= 0x846ca68bu;
    h ^= h >> 16;
    out[i] = static_cast<float>(h & 0xffffffu) / 16777216.0f;
  }
  return out;
}

// Distances to the nearest and second-nearest jittered lattice points (Worley).
glm::vec2 worley(glm::vec3 p) {
  const glm::ivec3 base(glm::floor(p));
  float f1 = 1e9f, f2 = 1e9f;
  for (int z = -1; z <= 1; ++z)
    for (int y = -1; y <= 1; ++y)
      for (int x = -1; x <= 1; ++x) {
        const glm::ivec3 c = base + glm::ivec3(x, y, z);
        const glm::vec3 feature = glm::vec3(c) + 0.15f + 0.7f * hash3(c);
        const float d = glm::distance(p, feature);
        if (d < f1) {
          f2 = f1;
          f1 = d;
        } else if (d < f2) {
          f2 = d;
        }
      }
  return {f1, f2};
}

float valueNoise(glm::vec3 p) {
  const glm::ivec3 i(glm::floor(p));
  const glm::vec3 f = p - glm::floor(p);
  const glm::vec3 u = f * f * (3.0f - 2.0f * f);
  float v[2][2][2];
  for (int z = 0; z < 2; ++z)
    for (int y = 0; y < 2; ++y)
      for (int x = 0; x < 2; ++x) v[z][y][x] = hash3(i + glm::ivec3(x, y, z)).x;
  const auto lerp = [](float a, float b, float t) { return a + (b - a) * t; };
  return lerp(lerp(lerp(v[0][0][0], v[0][0][1], u.x), lerp(v[0][1][0], v[0][1][1], u.x), u.y),
              lerp(lerp(v[1][0][0], v[1][0][1], u.x), lerp(v[1][1][0], v[1][1][1], u.x), u.y), u.z);
}

float detailOffset(const Detail& d, glm::vec3 p) {
  float mask = 1.0f;
  if (d.regionRadius > 0.0f) {
    const float r = glm::distance(p, d.regionCenter) / d.regionRadius;
    mask = glm::clamp((1.0f - r) / 0.3f, 0.0f, 1.0f);
    if (mask <= 0.0f) return 0.0f;
  }
  switch (d.type) {
    case DetailType::Scales: {  // grooves along the borders between cells
      const glm::vec2 f = worley(p / d.size);
      const float edge = glm::clamp((f.y - f.x) / 0.25f, 0.0f, 1.0f);
      return mask * d.depth * (1.0f - edge * edge * (3.0f - 2.0f * edge));
    }
    case DetailType::Folds: {  // soft ridges across the axis, wandering a little
      const float phase = glm::dot(p, d.axis) / d.size * 6.2831853f + 2.0f * valueNoise(p / (3.0f * d.size));
      return mask * d.depth * 0.5f * (1.0f + std::sin(phase));
    }
    case DetailType::Chisel: {  // flat-bottomed dents where the noise is high
      const float n = valueNoise(p / d.size) * 0.6f + valueNoise(p / (0.37f * d.size)) * 0.4f;
      return mask * d.depth * glm::smoothstep(0.45f, 0.7f, n);
    }
  }
  return 0.0f;
}

float numberOf(const json& j, const char* key, float fallback, const std::string& where) {
  if (!j.contains(key)) return fallback;
  if (!j[key].is_number()) throw std::runtime_error(where + "." + key + ": expected a number");
  const float v = j[key].get<float>();
  if (!std::isfinite(v)) throw std::runtime_error(where + "." + key + ": not finite");
  return v;
}

glm::mat3 rotationOf(glm::vec3 degrees) {
  glm::mat4 m(1.0f);
  m = glm::rotate(m, glm::radians(degrees.z), glm::vec3(0, 0, 1));
  m = glm::rotate(m, glm::radians(degrees.y), glm::vec3(0, 1, 0));
  m = glm::rotate(m, glm::radians(degrees.x), glm::vec3(1, 0, 0));
  return glm::transpose(glm::mat3(m));  // the inverse of a rotation
}

void computeBound(Part& p) {
  const float grow = std::max({p.scale.x, p.scale.y, p.scale.z, 1.0f});
  switch (p.shape) {
    case Shape::Sphere: p.boundCenter = p.center, p.boundRadius = p.ra; break;
    case Shape::Ellipsoid: p.boundCenter = p.center, p.boundRadius = std::max({p.radii.x, p.radii.y, p.radii.z}); break;
    case Shape::Box: p.boundCenter = p.center, p.boundRadius = glm::length(p.radii); break;
    case Shape::Torus: p.boundCenter = p.center, p.boundRadius = p.radii.x + p.radii.y; break;
    case Shape::RoundCone:
      p.boundCenter = (p.a + p.b) * 0.5f;
      p.boundRadius = glm::distance(p.a, p.b) * 0.5f + std::max(p.ra, p.rb);
      break;
  }
  // Scaling moves points away from the pivot by at most `grow`; a cone's pivot is an end.
  const glm::vec3 pivot = p.shape == Shape::RoundCone ? p.a : p.center;
  p.boundRadius = (glm::distance(pivot, p.boundCenter) + p.boundRadius) * grow;
  p.boundCenter = pivot;
}
}  // namespace

Sculpt parseSculpt(const std::string& text, const std::string& name) { return parseSculpt(parseJson(text, name), name); }

Sculpt parseSculpt(const nlohmann::json& j, const std::string& name) {
  Sculpt s;
  if (!j.is_object()) throw std::runtime_error(name + ": expected an object");
  s.name = j.value("name", std::filesystem::path(name).stem().string());
  s.cell = numberOf(j, "cell", s.cell, name);
  if (s.cell < 0.0005f || s.cell > 0.1f) throw std::runtime_error(name + ".cell: must be 0.0005 to 0.1 metres");

  const json materials = j.value("materials", json::object());
  for (const auto& [key, m] : materials.items()) {
    const std::string where = name + ".materials." + key;
    Material mat{key, m.contains("albedo") ? vec3Of(m["albedo"], where + ".albedo") : glm::vec3(0.5f),
                 numberOf(m, "specular", 0.2f, where), numberOf(m, "shininess", 32.0f, where)};
    s.materials.push_back(mat);
  }
  if (s.materials.empty()) s.materials.push_back({"default", glm::vec3(0.5f), 0.2f, 32.0f});
  const auto materialIndex = [&](const std::string& m, const std::string& where) {
    for (size_t i = 0; i < s.materials.size(); ++i)
      if (s.materials[i].name == m) return static_cast<int>(i);
    throw std::runtime_error(where + ": unknown material '" + m + "'");
  };

  if (!j.contains("parts") || !j["parts"].is_array() || j["parts"].empty())
    throw std::runtime_error(name + ".parts: expected a non-empty list");
  int index = 0;
  for (const auto& pj : j["parts"]) {
    const std::string where = name + ".parts[" + std::to_string(index++) + "]";
    if (!pj.is_object()) throw std::runtime_error(where + ": expected an object");
    Part p;
    p.name = pj.value("name", where);
    const std::string shape = pj.value("shape", "");
    const std::string op = pj.value("op", "union");
    if (op == "union") p.op = Op::Union;
    else if (op == "subtract") p.op = Op::Subtract;
    else if (op == "intersect") p.op = Op::Intersect;
    else throw std::runtime_error(where + ".op: '" + op + "' is not union, subtract or intersect");
    if (shape == "sphere") {
      p.shape = Shape::Sphere;
      p.center = vec3Of(pj.value("center", json()), where + ".center");
      p.ra = numberOf(pj, "radius", 0.0f, where);
    } else if (shape == "ellipsoid") {
      p.shape = Shape::Ellipsoid;
      p.center = vec3Of(pj.value("center", json()), where + ".center");
      p.radii = vec3Of(pj.value("radii", json()), where + ".radii");
    } else if (shape == "cone") {
      p.shape = Shape::RoundCone;
      p.a = vec3Of(pj.value("a", json()), where + ".a");
      p.b = vec3Of(pj.value("b", json()), where + ".b");
      p.ra = numberOf(pj, "ra", 0.0f, where);
      p.rb = numberOf(pj, "rb", p.ra, where);
      if (glm::distance(p.a, p.b) <= std::abs(p.ra - p.rb))
        throw std::runtime_error(where + ": a cone's ends must be further apart than its radii differ");
    } else if (shape == "box") {
      p.shape = Shape::Box;
      p.center = vec3Of(pj.value("center", json()), where + ".center");
      p.radii = vec3Of(pj.value("size", json()), where + ".size") * 0.5f;
      p.round = numberOf(pj, "round", 0.0f, where);
    } else if (shape == "torus") {
      p.shape = Shape::Torus;
      p.center = vec3Of(pj.value("center", json()), where + ".center");
      p.radii = {numberOf(pj, "major", 0.0f, where), numberOf(pj, "minor", 0.0f, where), 0.0f};
    } else {
      throw std::runtime_error(where + ".shape: '" + shape + "' is not sphere, ellipsoid, cone, box or torus");
    }
    if (p.ra < 0 || p.rb < 0 || glm::any(glm::lessThan(p.radii, glm::vec3(0))) || (p.shape == Shape::Sphere && p.ra <= 0))
      throw std::runtime_error(where + ": sizes must be positive");
    if (pj.contains("rotate")) p.toLocal = rotationOf(vec3Of(pj["rotate"], where + ".rotate"));
    if (pj.contains("scale")) {
      p.scale = vec3Of(pj["scale"], where + ".scale");
      if (glm::any(glm::lessThanEqual(p.scale, glm::vec3(0.0f)))) throw std::runtime_error(where + ".scale: must be positive");
    }
    p.blend = numberOf(pj, "blend", 0.0f, where);
    p.material = materialIndex(pj.value("material", s.materials[0].name), where + ".material");
    computeBound(p);
    s.parts.push_back(p);
    if (pj.value("mirror", false)) {  // the same part on the other side of x = 0
      Part m = p;
      const glm::mat3 flip(glm::vec3(-1, 0, 0), glm::vec3(0, 1, 0), glm::vec3(0, 0, 1));
      m.center.x = -m.center.x;
      m.a.x = -m.a.x;
      m.b.x = -m.b.x;
      m.toLocal = p.toLocal * flip;
      computeBound(m);
      s.parts.push_back(m);
    }
  }

  const json details = j.value("detail", json::array());
  for (const auto& dj : details) {
    const std::string where = name + ".detail";
    Detail d;
    const std::string type = dj.value("type", "");
    if (type == "scales") d.type = DetailType::Scales;
    else if (type == "folds") d.type = DetailType::Folds;
    else if (type == "chisel") d.type = DetailType::Chisel;
    else throw std::runtime_error(where + ".type: '" + type + "' is not scales, folds or chisel");
    d.size = numberOf(dj, "size", d.size, where);
    d.depth = numberOf(dj, "depth", d.depth, where);
    if (d.size <= 0.0f || d.depth < 0.0f) throw std::runtime_error(where + ": size must be positive, depth not negative");
    if (dj.contains("axis")) d.axis = glm::normalize(vec3Of(dj["axis"], where + ".axis"));
    if (dj.contains("region")) {
      d.regionCenter = vec3Of(dj["region"].value("center", json()), where + ".region.center");
      d.regionRadius = numberOf(dj["region"], "radius", 0.0f, where + ".region");
    }
    const json only = dj.value("materials", json::array());
    for (const auto& m : only) {
      if (!m.is_string()) throw std::runtime_error(where + ".materials: expected names");
      d.materials.push_back(materialIndex(m.get<std::string>(), where));
    }
    s.maxDisplacement += d.depth;
    s.details.push_back(d);
  }

  s.boundsMin = glm::vec3(1e9f);
  s.boundsMax = glm::vec3(-1e9f);
  for (const Part& p : s.parts) {
    if (p.op != Op::Union) continue;
    s.boundsMin = glm::min(s.boundsMin, p.boundCenter - p.boundRadius - p.blend);
    s.boundsMax = glm::max(s.boundsMax, p.boundCenter + p.boundRadius + p.blend);
  }
  return s;
}

Sculpt loadSculpt(const std::filesystem::path& path) { return parseSculpt(readJson(path), path.string()); }

void partsNear(const Sculpt& s, glm::vec3 p, float radius, std::vector<int>& out) {
  out.clear();
  for (size_t i = 0; i < s.parts.size(); ++i) {
    const Part& part = s.parts[i];
    // A union part can lower the distance only within its blend radius of its surface.
    if (glm::distance(p, part.boundCenter) - part.boundRadius - part.blend <= radius || part.op == Op::Intersect)
      out.push_back(static_cast<int>(i));
  }
}

Sample evaluate(const Sculpt& s, glm::vec3 p, const std::vector<int>* parts) {
  float d = 1e9f;
  int material = 0;
  float best = 1e9f;
  const auto step = [&](const Part& part) {
    const float pd = partDistance(part, p);
    switch (part.op) {
      case Op::Union:
        d = smin(d, pd, part.blend);
        if (pd < best) best = pd, material = part.material;
        break;
      case Op::Subtract:
        d = smax(d, -pd, part.blend);
        if (-pd > d - 1e-4f && pd < part.blend) material = part.material;  // the carved face
        break;
      case Op::Intersect: d = smax(d, pd, part.blend); break;
    }
  };
  if (parts)
    for (int i : *parts) step(s.parts[static_cast<size_t>(i)]);
  else
    for (const Part& part : s.parts) step(part);
  // Detail only near the surface: far away it cannot matter and costs the most.
  if (std::abs(d) < 4.0f * s.maxDisplacement + s.cell * 2.0f)
    for (const Detail& det : s.details)
      if (det.materials.empty() || std::find(det.materials.begin(), det.materials.end(), material) != det.materials.end())
        d += detailOffset(det, p);
  return {d, material};
}

glm::vec3 gradient(const Sculpt& s, glm::vec3 p, const std::vector<int>* parts, float h) {
  // Tetrahedral differences: four evaluations instead of six.
  const glm::vec3 k0(1, -1, -1), k1(-1, -1, 1), k2(-1, 1, -1), k3(1, 1, 1);
  return k0 * evaluate(s, p + k0 * h, parts).distance + k1 * evaluate(s, p + k1 * h, parts).distance +
         k2 * evaluate(s, p + k2 * h, parts).distance + k3 * evaluate(s, p + k3 * h, parts).distance;
}

}  // namespace ew::bake
