// The bake's keyframe poses: the animation section's errors, the deformers against closed-form
// results on a sphere, the weights' smoothness, and the baked raptor's keys against what its
// manifest says (read here with plain JSON, not through the baker's parser): still feet,
// a head turned by the stated angle about the stated pivot, a jaw that drops, a tail that sways,
// a seamless loop, normals that follow the surface, and the SSE blend equal to the scalar one.
#include <gtest/gtest.h>

#include <glm/gtc/matrix_inverse.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <random>

#include "animation.hpp"
#include "json_file.hpp"
#include "poses.hpp"
#include "reduce.hpp"

namespace ew::bake {
namespace {

using nlohmann::json;

const json kSpin = json::parse(R"({
  "deformers": [ { "name": "spin", "rotate": { "pivot": [0, 0, 0], "axis": [0, 1, 0] } } ],
  "keys": [ { "time": 0, "pose": {} }, { "time": 1, "pose": { "spin": 90 } }, { "time": 2, "pose": {} } ] })");

std::string animationError(const json& section, const Sculpt* sculpt = nullptr) {
  try {
    parseAnimation(section, "m.json.animation", sculpt);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

// kSpin with one field (a JSON pointer) set to `value`.
json with(const std::string& pointer, const json& value) {
  json j = kSpin;
  j[json::json_pointer(pointer)] = value;
  return j;
}

TEST(Poses, BadSectionsNameTheField) {
  EXPECT_EQ(animationError(kSpin), "");
  EXPECT_EQ(animationError(json::array()), "m.json.animation: expected an object");
  EXPECT_EQ(animationError(with("/deformers", json::array())), "m.json.animation.deformers: expected a non-empty list");
  EXPECT_EQ(animationError(with("/deformers/0/name", "")), "m.json.animation.deformers[0].name: expected a name");
  EXPECT_EQ(animationError(with("/deformers/0/scale", {{"center", {0, 0, 0}}, {"by", {1, 1, 1}}})),
            "m.json.animation.deformers[0]: needs exactly one of rotate or scale");
  EXPECT_EQ(animationError(with("/deformers/0/rotate/axis", {0, 0, 0})), "m.json.animation.deformers[0].rotate.axis: must not be zero");
  EXPECT_EQ(animationError(with("/deformers/0/rotate/pivot", {0, 0})), "m.json.animation.deformers[0].rotate.pivot: expected [x, y, z]");
  EXPECT_EQ(animationError(with("/deformers/0/weight", json::parse(R"([{"from": 0, "to": 1}])"))),
            "m.json.animation.deformers[0].weight[0]: needs exactly one of plane, point or parts");
  EXPECT_EQ(animationError(with("/deformers/0/weight", json::parse(R"([{"point": [0, 0, 0], "from": 1, "to": 1}])"))),
            "m.json.animation.deformers[0].weight[0]: from and to must differ (the weight ramps between them)");
  EXPECT_EQ(animationError(with("/deformers/0/weight", json::parse(R"([{"point": [0, 0, 0], "to": 1}])"))),
            "m.json.animation.deformers[0].weight[0].from: missing");
  EXPECT_EQ(animationError(with("/deformers/0/weight", json::parse(R"([{"plane": {"point": [0, 0, 0], "normal": [0, 0, 0]}, "from": 0, "to": 1}])"))),
            "m.json.animation.deformers[0].weight[0].plane.normal: must not be zero");
  EXPECT_EQ(animationError(with("/deformers/0/weight", json::parse(R"([{"parts": ["jaw"], "from": 0, "to": 1}])"))),
            "m.json.animation.deformers[0].weight[0].parts: the model has no sculpt to take parts from");
  const Sculpt ball = parseSculpt(std::string(R"({"parts": [{"name": "ball", "shape": "sphere", "center": [0, 0, 0], "radius": 1}]})"), "s.json");
  EXPECT_EQ(animationError(with("/deformers/0/weight", json::parse(R"([{"parts": ["jaw"], "from": 0, "to": 1}])")), &ball),
            "m.json.animation.deformers[0].weight[0].parts: the sculpt has no part named 'jaw'");
  json twice = kSpin;
  twice["deformers"].push_back(kSpin["deformers"][0]);
  EXPECT_EQ(animationError(twice), "m.json.animation.deformers[1].name: 'spin' is already a deformer's name");

  EXPECT_EQ(animationError(with("/keys", json::array({kSpin["keys"][0]}))), "m.json.animation.keys: expected a list of at least two keys");
  EXPECT_EQ(animationError(with("/keys/1/time", 0)), "m.json.animation.keys[1].time: must be after the key before");
  EXPECT_EQ(animationError(with("/keys/0/time", -1)), "m.json.animation.keys[0].time: must be a time in seconds from 0");
  EXPECT_EQ(animationError(with("/keys/1/time", "soon")), "m.json.animation.keys[1].time: expected a number");
  EXPECT_EQ(animationError(with("/keys/1/pose", json::parse(R"({"spn": 90})"))), "m.json.animation.keys[1].pose.spn: no deformer is named 'spn'");
  EXPECT_EQ(animationError(with("/keys/1/pose", json::parse(R"({"spin": "90"})"))), "m.json.animation.keys[1].pose.spin: expected a number");
  EXPECT_EQ(animationError(with("/keys/1/pose", 90)), "m.json.animation.keys[1].pose: expected an object");
  EXPECT_EQ(animationError(with("/keys/2/pose", json::parse(R"({"spin": 1})"))),
            "m.json.animation.keys: the last key's pose must repeat the first's, so the loop has no seam");
  json squash = with("/deformers/0", json::parse(R"({"name": "squash", "scale": {"center": [0, 0, 0], "by": [0.5, 1, 1]}})"));
  squash["keys"][1]["pose"] = {{"squash", 2.0}};  // 1 + 2 (0.5 - 1) = 0
  EXPECT_EQ(animationError(squash), "m.json.animation.keys[1].pose.squash: scales by zero or less");
  squash["keys"][1]["pose"] = {{"squash", -20.0}};  // 1 - 20 (0.5 - 1) = 11
  EXPECT_EQ(animationError(squash), "m.json.animation.keys[1].pose.squash: scales by more than 10");
  EXPECT_EQ(animationError(with("/keys/1/pose", json::parse(R"({"spin": 1e300})"))), "m.json.animation.keys[1].pose.spin: turns by more than a full turn");
  EXPECT_EQ(animationError(with("/deformers/0", json::parse(R"({"name": "s", "scale": {"center": [0, 0, 0], "by": [1, 0, 1]}})"))),
            "m.json.animation.deformers[0].scale.by: must be positive");
}

Animation parsed(const json& section, const Sculpt* sculpt = nullptr) { return parseAnimation(section, "t", sculpt); }

TEST(Poses, RotationTurnsPositionsNormalsAndTangents) {
  const MeshData sphere = makeSphere(0.5f, 24, 12);
  const Animation a = parsed(kSpin);
  const std::vector<Keyframe> keys = poseKeyframes(a, sphere, "t");
  ASSERT_EQ(keys.size(), 3u);
  EXPECT_EQ(keys[1].time, 1.0f);
  for (size_t i = 0; i < sphere.vertices.size(); ++i) {
    const Vertex& v = sphere.vertices[i];
    const KeyVertex& k = keys[1].vertices[i];
    // 90 degrees about +y: (x, y, z) -> (z, y, -x).
    const auto turned = [](glm::vec3 p) { return glm::vec3(p.z, p.y, -p.x); };
    EXPECT_NEAR(glm::distance(k.position, turned(v.position)), 0.0f, 1e-6f) << i;
    EXPECT_NEAR(glm::distance(k.normal, turned(v.normal)), 0.0f, 1e-6f) << i;
    EXPECT_NEAR(glm::distance(k.tangent, turned(glm::vec3(v.tangent))), 0.0f, 1e-6f) << i;
    EXPECT_EQ(0, std::memcmp(&keys[0].vertices[i], &v, sizeof(KeyVertex))) << "the rest key is the rest, bit for bit";
  }
}

TEST(Poses, ScaleTakesNormalsThroughTheInverseTranspose) {
  // A sphere scaled to an ellipsoid: its normal at q is along (qx / a^2, qy / b^2, qz / c^2).
  const MeshData sphere = makeSphere(1.0f, 32, 16);
  json j = kSpin;
  j["deformers"][0] = json::parse(R"({"name": "squash", "scale": {"center": [0, 0, 0], "by": [2, 1, 0.5]}})");
  j["keys"][1]["pose"] = {{"squash", 1.0}};
  const std::vector<Keyframe> keys = poseKeyframes(parsed(j), sphere, "t");
  const glm::vec3 radii(2, 1, 0.5f);
  for (size_t i = 0; i < sphere.vertices.size(); ++i) {
    const KeyVertex& k = keys[1].vertices[i];
    EXPECT_NEAR(glm::distance(k.position, sphere.vertices[i].position * radii), 0.0f, 1e-6f);
    const glm::vec3 expected = glm::normalize(k.position / (radii * radii));
    EXPECT_NEAR(glm::distance(k.normal, expected), 0.0f, 1e-5f) << i;
    EXPECT_NEAR(glm::length(k.tangent), 1.0f, 1e-6f);
    EXPECT_NEAR(glm::dot(k.tangent, k.normal), 0.0f, 1e-5f) << "the frame stays orthogonal";
  }
}

TEST(Poses, WeightFactorsAreSmoothsteps) {
  const Sculpt ball = parseSculpt(std::string(R"({"parts": [{"name": "ball", "shape": "sphere", "center": [0, 0, 3], "radius": 0.5}]})"), "s.json");
  json j = kSpin;
  j["deformers"][0]["weight"] = json::parse(R"([
      {"plane": {"point": [0, 0, 1], "normal": [0, 0, 2]}, "from": 0, "to": 0.5},
      {"point": [0, 0, 1], "from": 2, "to": 1},
      {"parts": ["ball"], "from": 0, "to": 1}])");
  const Deformer d = parsed(j, &ball).deformers[0];
  const auto ss = [](double t) { return t * t * (3 - 2 * t); };
  // Points where two of the factors are 1, the third ramping.
  EXPECT_NEAR(deformerWeight(d, {0, 0, 1.5}), 1.0, 1e-12);
  EXPECT_NEAR(deformerWeight(d, {0, 0, 1.0}), 0.0, 1e-12) << "on the plane";
  EXPECT_NEAR(deformerWeight(d, {0, 0, 1.25}), ss(0.5), 1e-9) << "half-way up the plane's ramp";
  EXPECT_NEAR(deformerWeight(d, {1.5, 0, 1.5}), ss(2.0 - std::sqrt(2.5)), 1e-9) << "sqrt(2.5) from the point, ramping down";
  EXPECT_NEAR(deformerWeight(d, {0, 0, 1.9}), ss(0.6), 1e-6) << "0.6 from the ball's surface";
}

TEST(Poses, DeformersApplyInOrderEachCarryingTheOnesBefore) {
  // A jaw-like hinge, then a turn that carries it: the hinge is taken in rest space.
  const json j = json::parse(R"({
    "deformers": [
      { "name": "hinge", "rotate": { "pivot": [0, 0, 1], "axis": [1, 0, 0] },
        "weight": [ { "plane": { "point": [0, 0, 1], "normal": [0, 0, 1] }, "from": 0, "to": 0.001 } ] },
      { "name": "turn", "rotate": { "pivot": [0, 0, 0], "axis": [0, 1, 0] } } ],
    "keys": [ { "time": 0, "pose": {} }, { "time": 1, "pose": { "hinge": 30, "turn": 40 } }, { "time": 2, "pose": {} } ] })");
  MeshData m;
  m.vertices.push_back({{0, 0, 2}, {0, 1, 0}, {1, 0, 0, 1}, {}});
  m.vertices.push_back({{0.3f, 0, 0.5f}, {0, 1, 0}, {1, 0, 0, 1}, {}});
  const std::vector<Keyframe> keys = poseKeyframes(parsed(j), m, "t");
  const glm::dmat4 hinge = glm::translate(glm::dmat4(1), {0, 0, 1}) * glm::rotate(glm::dmat4(1), glm::radians(30.0), {1, 0, 0}) *
                           glm::translate(glm::dmat4(1), {0, 0, -1});
  const glm::dmat4 turn = glm::rotate(glm::dmat4(1), glm::radians(40.0), {0, 1, 0});
  const glm::dvec3 tip = turn * hinge * glm::dvec4(0, 0, 2, 1), back = turn * glm::dvec4(0.3, 0, 0.5, 1);
  EXPECT_NEAR(glm::distance(glm::dvec3(keys[1].vertices[0].position), tip), 0.0, 1e-6);
  EXPECT_NEAR(glm::distance(glm::dvec3(keys[1].vertices[1].position), back), 0.0, 1e-6);
  EXPECT_NEAR(glm::distance(glm::dvec3(keys[1].vertices[0].normal), glm::dmat3(turn * hinge) * glm::dvec3(0, 1, 0)), 0.0, 1e-6);
}

// Where weights ramp, a vertex's normal and tangent go through the deformation's Jacobian, not just
// its rotation: checked against finite differences of the posed positions of six neighbours.
TEST(Poses, NormalsAndTangentsFollowTheJacobianWhereWeightsRamp) {
  const Sculpt ball = parseSculpt(std::string(R"({"parts": [{"name": "ball", "shape": "sphere", "center": [0.5, 0, 2], "radius": 0.5}]})"), "s.json");
  const json j = json::parse(R"({
    "deformers": [
      { "name": "bend", "rotate": { "pivot": [0, 0, 0], "axis": [0, 1, 0] },
        "weight": [ { "plane": { "point": [0, 0, 0], "normal": [0, 0, 1] }, "from": 0, "to": 1.5 } ] },
      { "name": "bulge", "scale": { "center": [0, 0, 1], "by": [1.3, 0.8, 1.1] },
        "weight": [ { "point": [0, 0.2, 1], "from": 1.2, "to": 0.2 }, { "parts": ["ball"], "from": 0, "to": 1.5 } ] } ],
    "keys": [ { "time": 0, "pose": {} }, { "time": 1, "pose": { "bend": 35, "bulge": 0.8 } }, { "time": 2, "pose": {} } ] })");
  const Animation a = parsed(j, &ball);
  const glm::vec3 n = glm::normalize(glm::vec3(0.3f, 0.8f, -0.5f));
  const glm::vec3 t = glm::normalize(glm::cross(n, glm::vec3(0, 0, 1)));
  const float h = 1e-3f;
  for (const glm::vec3 p : {glm::vec3(0.2f, 0.1f, 0.6f), glm::vec3(-0.3f, 0.4f, 1.1f), glm::vec3(0.1f, -0.2f, 0.9f)}) {
    MeshData m;
    m.vertices.push_back({p, n, glm::vec4(t, 1.0f), {}});
    for (int i = 0; i < 6; ++i) {
      glm::vec3 e(0.0f);
      e[i / 2] = i % 2 ? -h : h;
      m.vertices.push_back({p + e, n, glm::vec4(t, 1.0f), {}});
    }
    const std::vector<Keyframe> keys = poseKeyframes(a, m, "t");
    const std::vector<KeyVertex>& posed = keys[1].vertices;
    glm::dmat3 jacobian;
    for (int c = 0; c < 3; ++c) jacobian[c] = (glm::dvec3(posed[1 + 2 * c].position) - glm::dvec3(posed[2 + 2 * c].position)) / (2.0 * h);
    const glm::dvec3 wantN = glm::normalize(glm::inverseTranspose(jacobian) * glm::dvec3(n));
    const glm::dvec3 wantT = glm::normalize(jacobian * glm::dvec3(t));
    EXPECT_NEAR(glm::distance(glm::dvec3(posed[0].normal), wantN), 0.0, 1e-3) << p.x << " " << p.y << " " << p.z;
    EXPECT_NEAR(glm::distance(glm::dvec3(posed[0].tangent), wantT), 0.0, 1e-3);
    EXPECT_GT(glm::distance(glm::dvec3(posed[0].position), glm::dvec3(p)), 0.05) << "the point is in the ramps";
  }
}

// A weight that ramps down steeply where its turn moves the surface into the ramp folds it over.
TEST(Poses, FoldingPosesAreRejected) {
  const json j = json::parse(R"({
    "deformers": [ { "name": "turn", "rotate": { "pivot": [0, 0, 0], "axis": [0, 1, 0] },
                     "weight": [ { "plane": { "point": [0, 0, 0], "normal": [-1, 0, 0] }, "from": 0, "to": 0.01 } ] } ],
    "keys": [ { "time": 0, "pose": {} }, { "time": 1, "pose": { "turn": 0.3 } }, { "time": 2, "pose": { "turn": 30 } }, { "time": 3, "pose": {} } ] })");
  MeshData m;
  m.vertices.push_back({{-0.005f, 0, 1}, {0, 0, 1}, {1, 0, 0, 1}, {}});
  try {
    poseKeyframes(parsed(j), m, "m.json.animation");
    ADD_FAILURE() << "a folded pose was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "m.json.animation.keys[2]: the pose turns the surface inside out at vertex 0 (-0.005, 0.000, 1.000): "
                           "a weight changes too fast for the amount");
  }
}

#ifdef EDELWEISS_ASSET_DIR

struct Raptor {
  MeshFile file;
  json manifest;
  Animation animation;
};

const Raptor& raptor() {
  static const Raptor r = [] {
    Raptor x;
    std::string error;
    if (!loadMeshFile(std::filesystem::path(EDELWEISS_ASSET_DIR) / "raptor.ewmesh", x.file, error)) throw std::runtime_error(error);
    const std::filesystem::path manifest = std::filesystem::path(EDELWEISS_SOURCE_DIR) / "assets/models/raptor.json";
    x.manifest = readJson(manifest);
    const Sculpt s = loadSculpt(manifest.parent_path() / x.manifest["sculpt"].get<std::string>());
    x.animation = parseAnimation(x.manifest["animation"], manifest.string(), &s);
    return x;
  }();
  return r;
}

const json& deformerNamed(const std::string& name) {
  for (const json& d : raptor().manifest["animation"]["deformers"])
    if (d["name"] == name) return d;
  throw std::runtime_error("no deformer " + name);
}

glm::dvec3 vec(const json& j) { return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()}; }

TEST(BakedRaptor, KeysAreTheManifestsAndLoop) {
  const Raptor& r = raptor();
  const json& keys = r.manifest["animation"]["keys"];
  ASSERT_EQ(r.file.keyframes.size(), keys.size());
  for (size_t k = 0; k < keys.size(); ++k) EXPECT_EQ(r.file.keyframes[k].time, keys[k]["time"].get<float>());
  const auto& first = r.file.keyframes.front().vertices;
  const auto& last = r.file.keyframes.back().vertices;
  EXPECT_EQ(0, std::memcmp(first.data(), last.data(), first.size() * sizeof(KeyVertex))) << "the loop's seam";
  for (const Keyframe& k : r.file.keyframes)
    for (const KeyVertex& v : k.vertices) {
      ASSERT_NEAR(glm::length(v.normal), 1.0f, 1e-5f);
      ASSERT_NEAR(glm::length(v.tangent), 1.0f, 1e-5f);
      ASSERT_NEAR(glm::dot(v.normal, v.tangent), 0.0f, 1e-4f);
      ASSERT_LE(glm::distance(v.position, r.file.bounds.center), r.file.bounds.radius * 1.0001f) << "bounds hold every pose";
    }
}

TEST(BakedModels, OnlyTheRaptorIsAnimated) {
  for (const char* name : {"anubis", "pedestal", "dragon"}) {
    MeshFile f;
    std::string error;
    ASSERT_TRUE(loadMeshFile(std::filesystem::path(EDELWEISS_ASSET_DIR) / (std::string(name) + ".ewmesh"), f, error)) << error;
    EXPECT_TRUE(f.keyframes.empty()) << name << ": its manifest has no animation";
  }
}

TEST(BakedRaptor, FeetAndLegsStayPut) {
  const Raptor& r = raptor();
  size_t still = 0;
  for (const Keyframe& k : r.file.keyframes)
    for (size_t i = 0; i < k.vertices.size(); ++i) {
      const Vertex& v = r.file.mesh.vertices[i];
      if (v.position.y >= 0.55f) continue;  // shins, feet and claws: nothing reaches them
      ++still;
      ASSERT_EQ(k.vertices[i].position, v.position) << "vertex " << i << " at time " << k.time;
      ASSERT_EQ(k.vertices[i].normal, v.normal);
    }
  EXPECT_GT(still, 2000u * r.file.keyframes.size());
}

TEST(BakedRaptor, HeadTurnsByTheStatedAngleAboutTheStatedPivot) {
  const Raptor& r = raptor();
  const json& turn = deformerNamed("head turn");
  const glm::dvec3 pivot = vec(turn["rotate"]["pivot"]), axis = glm::normalize(vec(turn["rotate"]["axis"]));
  const json& keys = r.manifest["animation"]["keys"];
  size_t checked = 0;
  for (size_t k = 0; k < keys.size(); ++k) {
    const double degrees = keys[k]["pose"].value("head turn", 0.0);
    const glm::dmat3 rot(glm::rotate(glm::dmat4(1), glm::radians(degrees), axis));
    double largest = 0;
    for (size_t i = 0; i < r.file.mesh.vertices.size(); ++i) {
      const Vertex& v = r.file.mesh.vertices[i];
      if (v.position.z < 1.3f || v.position.y < 1.6f) continue;  // the top of the head: the turn alone moves it
      const KeyVertex& got = r.file.keyframes[k].vertices[i];
      const glm::dvec3 want = pivot + rot * (glm::dvec3(v.position) - pivot);
      ASSERT_NEAR(glm::distance(glm::dvec3(got.position), want), 0.0, 1e-5) << "vertex " << i << " key " << k;
      ASSERT_NEAR(glm::distance(glm::dvec3(got.normal), rot * glm::dvec3(v.normal)), 0.0, 1e-5);
      largest = std::max(largest, glm::distance(glm::dvec3(got.position), glm::dvec3(v.position)));
      ++checked;
    }
    // A 3.9 m raptor turning its head by ~20 degrees moves its snout some 20 cm.
    if (std::abs(degrees) > 20) EXPECT_GT(largest, 0.15) << "key " << k;
    if (std::abs(degrees) > 20) EXPECT_LT(largest, 0.4) << "key " << k;
  }
  EXPECT_GT(checked, 500u);
}

TEST(BakedRaptor, JawDropsAndTailSways) {
  const Raptor& r = raptor();
  const json& jaw = deformerNamed("jaw");
  const glm::dvec3 hinge = vec(jaw["rotate"]["pivot"]);
  const json& keys = r.manifest["animation"]["keys"];
  for (size_t k = 0; k < keys.size(); ++k) {
    // The head turns about a vertical axis, which leaves heights alone: the jaw's tip drops
    // exactly as its hinge says.
    const double open = glm::radians(keys[k]["pose"].value("jaw", 0.0));
    const double tail = keys[k]["pose"].value("tail", 0.0) + keys[k]["pose"].value("tail tip", 0.0);
    size_t tips = 0, tailTips = 0;
    for (size_t i = 0; i < r.file.mesh.vertices.size(); ++i) {
      const glm::dvec3 p = r.file.mesh.vertices[i].position, q = r.file.keyframes[k].vertices[i].position;
      if (p.z > 1.5 && p.y < 1.52) {  // well below the slit and the upper teeth
        const double y = hinge.y + (p.y - hinge.y) * std::cos(open) - (p.z - hinge.z) * std::sin(open);
        ASSERT_NEAR(q.y, y, 1e-5) << "jaw vertex " << i << " key " << k;
        ++tips;
      }
      if (p.z < -2.0) {  // the tail's tip: turned about vertical axes, sideways only
        ASSERT_NEAR(q.y, p.y, 1e-5);
        if (std::abs(tail) > 10) ASSERT_GT(std::abs(q.x - p.x), 0.2) << "tail vertex " << i << " key " << k;
        if (std::abs(tail) > 10) ASSERT_EQ(q.x > p.x, tail < 0) << "sways the way the angles say";
        ++tailTips;
      }
    }
    EXPECT_GT(tips, 50u);
    EXPECT_GT(tailTips, 20u);
  }
}

// Weights change no faster than their smoothsteps allow, and the posed surface stretches a little
// where regions meet: no edge of the body, neck or tail more than 40% longer or shorter.
TEST(BakedRaptor, WeightsAreSmoothAndTheSurfaceHolds) {
  const Raptor& r = raptor();
  const MeshData& m = r.file.mesh;
  for (const Deformer& d : r.animation.deformers) {
    double bound = 0;  // |grad w| <= sum of the factors' steepest slopes: 1.5 / |to - from|
    for (const WeightFactor& f : d.weight) bound += 1.5 / std::abs(f.to - f.from);
    for (size_t t = 0; t < m.indices.size(); ++t) {
      const glm::dvec3 a = m.vertices[m.indices[t]].position, b = m.vertices[m.indices[t % 3 == 2 ? t - 2 : t + 1]].position;
      const double change = std::abs(deformerWeight(d, a) - deformerWeight(d, b));
      ASSERT_LE(change, bound * glm::distance(a, b) * 1.01 + 1e-9) << d.name << " at edge " << t;
    }
  }
  for (const Keyframe& k : r.file.keyframes) {
    size_t over = 0;
    for (size_t t = 0; t < m.indices.size(); ++t) {
      const uint32_t i = m.indices[t], j = m.indices[t % 3 == 2 ? t - 2 : t + 1];
      const double rest = glm::distance(m.vertices[i].position, m.vertices[j].position);
      const double posed = glm::distance(k.vertices[i].position, k.vertices[j].position);
      if (rest < 1e-5) continue;
      const double stretch = std::max(posed / rest, rest / posed);
      if (m.vertices[i].position.z < 1.35f && m.vertices[j].position.z < 1.35f)
        ASSERT_LT(stretch, 1.4) << "edge " << t << " at time " << k.time;
      over += stretch > 3.0;  // in the mouth the upper teeth part from the lower jaw they touch
    }
    EXPECT_LT(over, m.indices.size() / 1000) << "at time " << k.time;
  }
}

// The posed normals are the posed surface's: against area-weighted face normals of each pose
// they are as close as the rest normals are to the rest's (the atlas seams and the smoothing
// keep neither at zero). Where weights ramp (the neck, the tail) that takes the Jacobian: only
// rotating the normals by each vertex's own turn is 1 to 2 degrees further off on average. The
// head is left out: the open mouth stretches slivers whose face normals mean little.
TEST(BakedRaptor, NormalsFollowTheSurface) {
  const Raptor& r = raptor();
  const auto meanAngle = [&](const std::vector<glm::vec3>& positions, const std::vector<glm::vec3>& normals,
                             const std::vector<bool>& which) {
    MeshData posed = r.file.mesh;
    for (size_t i = 0; i < positions.size(); ++i) posed.vertices[i].position = positions[i];
    computeSmoothNormals(posed);
    double sum = 0;
    size_t n = 0;
    for (size_t i = 0; i < positions.size(); ++i)
      if (which[i]) sum += std::acos(std::clamp(double(glm::dot(posed.vertices[i].normal, normals[i])), -1.0, 1.0)), ++n;
    return glm::degrees(sum / std::max<size_t>(n, 1));
  };
  std::vector<glm::vec3> restP, restN;
  for (const Vertex& v : r.file.mesh.vertices) restP.push_back(v.position), restN.push_back(v.normal);
  for (const Keyframe& k : r.file.keyframes) {
    std::vector<glm::vec3> p, n;
    std::vector<bool> moved;
    size_t count = 0;
    for (size_t i = 0; i < k.vertices.size(); ++i) {
      p.push_back(k.vertices[i].position), n.push_back(k.vertices[i].normal);
      moved.push_back(glm::distance(k.vertices[i].position, restP[i]) > 0.01f && restP[i].z < 1.35f);
      count += moved.back();
    }
    if (count < 500) continue;
    const double rest = meanAngle(restP, restN, moved), posed = meanAngle(p, n, moved);
    EXPECT_LT(posed, rest + 0.25) << "at time " << k.time << ": " << posed << " degrees off, " << rest << " at rest";
  }
}

TEST(BakedRaptor, SseBlendEqualsScalarOverTheLoop) {
  const KeyframeTrack track(raptor().file.keyframes);
  std::vector<KeyVertex> sse(track.vertexCount()), scalar(track.vertexCount());
  for (double t = -0.3; t < 2 * track.period(); t += 0.1) {
    track.evaluate(t, sse);
    track.evaluateScalar(t, scalar);
    const float* a = reinterpret_cast<const float*>(sse.data());
    const float* b = reinterpret_cast<const float*>(scalar.data());
    float worst = 0;
    for (size_t i = 0; i < sse.size() * 9; ++i) worst = std::max(worst, std::abs(a[i] - b[i]));
    ASSERT_LE(worst, 1e-6f) << "t = " << t;
    for (const KeyVertex& v : sse) {
      ASSERT_NEAR(glm::length(v.normal), 1.0f, 1e-6f);
      ASSERT_NEAR(glm::length(v.tangent), 1.0f, 1e-6f);
    }
  }
}

#endif

}  // namespace
}  // namespace ew::bake
