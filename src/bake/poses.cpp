#include "poses.hpp"

#include <glm/gtc/matrix_inverse.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "json_file.hpp"

namespace ew::bake {

namespace {
using nlohmann::json;

[[noreturn]] void fail(const std::string& where, const std::string& why) { throw std::runtime_error(where + ": " + why); }

double numberAt(const json& j, const char* key, const std::string& where) {
  if (!j.contains(key)) fail(where + "." + key, "missing");
  if (!j[key].is_number()) fail(where + "." + key, "expected a number");
  const double v = j[key].get<double>();
  if (!std::isfinite(v)) fail(where + "." + key, "not finite");
  return v;
}

const json& objectAt(const json& j, const char* key, const std::string& where) {
  if (!j.contains(key) || !j[key].is_object()) fail(where + "." + key, "expected an object");
  return j[key];
}

glm::dvec3 unitOf(const json& j, const std::string& where) {
  const glm::dvec3 v = vec3Of(j, where);
  if (glm::length(v) < 1e-9) fail(where, "must not be zero");
  return glm::normalize(v);
}

WeightFactor parseFactor(const json& j, const std::string& where, const Sculpt* sculpt) {
  if (!j.is_object()) fail(where, "expected an object");
  WeightFactor f;
  const int kinds = int(j.contains("plane")) + int(j.contains("point")) + int(j.contains("parts"));
  if (kinds != 1) fail(where, "needs exactly one of plane, point or parts");
  if (j.contains("plane")) {
    f.kind = WeightFactor::Kind::Plane;
    const json& plane = objectAt(j, "plane", where);
    f.point = vec3Of(plane.value("point", json()), where + ".plane.point");
    f.normal = unitOf(plane.value("normal", json()), where + ".plane.normal");
  } else if (j.contains("point")) {
    f.kind = WeightFactor::Kind::Point;
    f.point = vec3Of(j["point"], where + ".point");
  } else {
    f.kind = WeightFactor::Kind::Parts;
    const json& names = j["parts"];
    if (!names.is_array() || names.empty()) fail(where + ".parts", "expected a non-empty list of sculpt part names");
    if (!sculpt) fail(where + ".parts", "the model has no sculpt to take parts from");
    for (const json& n : names) {
      if (!n.is_string()) fail(where + ".parts", "expected names");
      const size_t before = f.parts.size();
      for (const Part& p : sculpt->parts)  // a mirrored part is there twice under one name
        if (p.name == n.get<std::string>()) f.parts.push_back(p);
      if (f.parts.size() == before) fail(where + ".parts", "the sculpt has no part named '" + n.get<std::string>() + "'");
    }
  }
  f.from = numberAt(j, "from", where);
  f.to = numberAt(j, "to", where);
  if (f.from == f.to) fail(where, "from and to must differ (the weight ramps between them)");
  return f;
}

Deformer parseDeformer(const json& j, const std::string& where, const Sculpt* sculpt) {
  if (!j.is_object()) fail(where, "expected an object");
  Deformer d;
  if (!j.contains("name") || !j["name"].is_string() || j["name"].get<std::string>().empty())
    fail(where + ".name", "expected a name");
  d.name = j["name"].get<std::string>();
  if (j.contains("rotate") == j.contains("scale")) fail(where, "needs exactly one of rotate or scale");
  if (j.contains("rotate")) {
    const json& r = objectAt(j, "rotate", where);
    d.kind = Deformer::Kind::Rotate;
    d.pivot = vec3Of(r.value("pivot", json()), where + ".rotate.pivot");
    d.axis = unitOf(r.value("axis", json()), where + ".rotate.axis");
  } else {
    const json& s = objectAt(j, "scale", where);
    d.kind = Deformer::Kind::Scale;
    d.pivot = vec3Of(s.value("center", json()), where + ".scale.center");
    d.scale = vec3Of(s.value("by", json()), where + ".scale.by");
    if (glm::any(glm::lessThanEqual(d.scale, glm::dvec3(0.0)))) fail(where + ".scale.by", "must be positive");
  }
  const json weight = j.value("weight", json::array());
  if (!weight.is_array()) fail(where + ".weight", "expected a list of factors");
  for (size_t i = 0; i < weight.size(); ++i)
    d.weight.push_back(parseFactor(weight[i], where + ".weight[" + std::to_string(i) + "]", sculpt));
  return d;
}

struct Weight {
  double value = 1.0;
  glm::dvec3 gradient{0.0};
};

// The factor's distance and its gradient.
std::pair<double, glm::dvec3> factorDistance(const WeightFactor& f, glm::dvec3 p) {
  switch (f.kind) {
    case WeightFactor::Kind::Plane: return {glm::dot(p - f.point, f.normal), f.normal};
    case WeightFactor::Kind::Point: {
      const double d = glm::distance(p, f.point);
      return {d, d > 0.0 ? (p - f.point) / d : glm::dvec3(0.0)};
    }
    case WeightFactor::Kind::Parts: {
      const auto distance = [&](glm::dvec3 x) {
        float d = 1e30f;
        for (const Part& part : f.parts) d = std::min(d, partDistance(part, glm::vec3(x)));
        return static_cast<double>(d);
      };
      // The parts' distances are float: a step well above their rounding.
      constexpr double h = 1e-4;
      glm::dvec3 g;
      for (int i = 0; i < 3; ++i) {
        glm::dvec3 e(0.0);
        e[i] = h;
        g[i] = (distance(p + e) - distance(p - e)) / (2.0 * h);
      }
      return {distance(p), g};
    }
  }
  return {0.0, glm::dvec3(0.0)};
}

// The product of the factors' smoothsteps, and its gradient by the product rule.
Weight weightAt(const Deformer& d, glm::dvec3 p) {
  Weight w;
  for (const WeightFactor& f : d.weight) {
    const auto [distance, gradient] = factorDistance(f, p);
    const double t = std::clamp((distance - f.from) / (f.to - f.from), 0.0, 1.0);
    const double value = t * t * (3.0 - 2.0 * t), slope = 6.0 * t * (1.0 - t) / (f.to - f.from);
    w.gradient = w.gradient * value + w.value * slope * gradient;
    w.value *= value;
  }
  return w;
}

// The deformer's linear map at `amount` (degrees, or the fraction of the scale).
glm::dmat3 linearMap(const Deformer& d, double amount) {
  if (d.kind == Deformer::Kind::Rotate) return glm::dmat3(glm::rotate(glm::dmat4(1.0), glm::radians(amount), d.axis));
  const glm::dvec3 s = glm::dvec3(1.0) + amount * (d.scale - glm::dvec3(1.0));
  return glm::dmat3(s.x, 0, 0, 0, s.y, 0, 0, 0, s.z);
}
}  // namespace

Animation parseAnimation(const json& j, const std::string& where, const Sculpt* sculpt) {
  if (!j.is_object()) fail(where, "expected an object");
  Animation a;
  if (!j.contains("deformers") || !j["deformers"].is_array() || j["deformers"].empty())
    fail(where + ".deformers", "expected a non-empty list");
  for (size_t i = 0; i < j["deformers"].size(); ++i) {
    const std::string at = where + ".deformers[" + std::to_string(i) + "]";
    Deformer d = parseDeformer(j["deformers"][i], at, sculpt);
    for (const Deformer& other : a.deformers)
      if (other.name == d.name) fail(at + ".name", "'" + d.name + "' is already a deformer's name");
    a.deformers.push_back(std::move(d));
  }

  if (!j.contains("keys") || !j["keys"].is_array() || j["keys"].size() < 2)
    fail(where + ".keys", "expected a list of at least two keys");
  for (size_t i = 0; i < j["keys"].size(); ++i) {
    const std::string at = where + ".keys[" + std::to_string(i) + "]";
    const json& kj = j["keys"][i];
    if (!kj.is_object()) fail(at, "expected an object");
    AnimationKey key;
    const double time = numberAt(kj, "time", at);
    key.time = static_cast<float>(time);
    if (time < 0.0 || !std::isfinite(key.time)) fail(at + ".time", "must be a time in seconds from 0");
    if (!a.keys.empty() && !(key.time > a.keys.back().time)) fail(at + ".time", "must be after the key before");
    key.amounts.assign(a.deformers.size(), 0.0);
    for (const auto& [name, value] : objectAt(kj, "pose", at).items()) {
      const std::string field = at + ".pose." + name;
      size_t d = 0;
      while (d < a.deformers.size() && a.deformers[d].name != name) ++d;
      if (d == a.deformers.size()) fail(field, "no deformer is named '" + name + "'");
      if (!value.is_number() || !std::isfinite(value.get<double>())) fail(field, "expected a number");
      key.amounts[d] = value.get<double>();
      if (a.deformers[d].kind == Deformer::Kind::Scale) {
        const glm::dvec3 s = glm::dvec3(1.0) + key.amounts[d] * (a.deformers[d].scale - glm::dvec3(1.0));
        if (glm::any(glm::lessThanEqual(s, glm::dvec3(0.0)))) fail(field, "scales by zero or less");
        if (glm::any(glm::greaterThan(s, glm::dvec3(10.0)))) fail(field, "scales by more than 10");
      } else if (std::abs(key.amounts[d]) > 360.0) {
        fail(field, "turns by more than a full turn");
      }
    }
    a.keys.push_back(std::move(key));
  }
  if (a.keys.front().amounts != a.keys.back().amounts)
    fail(where + ".keys", "the last key's pose must repeat the first's, so the loop has no seam");
  return a;
}

double deformerWeight(const Deformer& d, glm::dvec3 p) { return weightAt(d, p).value; }

std::vector<Keyframe> poseKeyframes(const Animation& a, const MeshData& mesh, const std::string& where) {
  const size_t count = mesh.vertices.size(), deformers = a.deformers.size();
  std::vector<Weight> weights(count * deformers);
  for (size_t v = 0; v < count; ++v)
    for (size_t d = 0; d < deformers; ++d) weights[v * deformers + d] = weightAt(a.deformers[d], mesh.vertices[v].position);

  std::vector<Keyframe> keys;
  for (size_t n = 0; n < a.keys.size(); ++n) {
    const AnimationKey& key = a.keys[n];
    Keyframe k{key.time, std::vector<KeyVertex>(count)};
    for (size_t v = 0; v < count; ++v) {
      const Vertex& base = mesh.vertices[v];
      KeyVertex& out = k.vertices[v];
      out = {base.position, base.normal, glm::vec3(base.tangent)};  // what does not move keeps its bits
      // q, and its Jacobian j with respect to the rest position: through each map, and through
      // the map's change with the weight, which changes across the mesh (a bend is more than
      // its cross-sections' rotation).
      glm::dvec3 q = base.position;
      glm::dmat3 j(1.0);
      bool moved = false;
      for (size_t d = 0; d < deformers; ++d) {
        const Weight& w = weights[v * deformers + d];
        const double amount = key.amounts[d] * w.value;
        if (amount == 0.0 && w.gradient == glm::dvec3(0.0)) continue;
        const Deformer& def = a.deformers[d];
        const glm::dmat3 l = linearMap(def, amount);
        const glm::dvec3 r = q - def.pivot, lr = l * r;
        // d(L r)/dw: a turn moves L r along axis x L r, a scale along (s - 1) r, times the amount per unit weight.
        const glm::dvec3 rate = def.kind == Deformer::Kind::Rotate ? glm::radians(key.amounts[d]) * glm::cross(def.axis, lr)
                                                                   : key.amounts[d] * (def.scale - glm::dvec3(1.0)) * r;
        j = l * j + glm::outerProduct(rate, w.gradient);
        q = def.pivot + lr;
        moved = moved || amount != 0.0 || rate != glm::dvec3(0.0);
      }
      if (!moved) continue;
      if (!(glm::determinant(j) > 0.0)) {
        char at[96];
        std::snprintf(at, sizeof at, "vertex %zu (%.3f, %.3f, %.3f)", v, base.position.x, base.position.y, base.position.z);
        fail(where + ".keys[" + std::to_string(n) + "]", std::string("the pose turns the surface inside out at ") + at +
                                                           ": a weight changes too fast for the amount");
      }
      out.position = glm::vec3(q);
      out.normal = glm::vec3(glm::normalize(glm::inverseTranspose(j) * glm::dvec3(base.normal)));
      out.tangent = glm::vec3(glm::normalize(j * glm::dvec3(glm::vec3(base.tangent))));
    }
    keys.push_back(std::move(k));
  }
  return keys;
}

}  // namespace ew::bake
