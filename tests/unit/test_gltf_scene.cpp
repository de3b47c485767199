// The glTF scene loader on small files written here (raw JSON and binary, so a test can break
// exactly one thing): transforms against GLM, every index type and primitive mode, computed
// normals and tangents, sparse and quantised accessors, images (PNG, JPEG, DDS; files, data URIs,
// GLB bufferViews), lights, the warnings for what it does not support, and bad input of every
// kind tinygltf 2.7 is known to mishandle. With the baked assets: the museum, from .ewmesh and
// from the glTF's own buffers, vertex for vertex.
#include <gtest/gtest.h>

#include <OpenImageIO/imageio.h>
#include <unistd.h>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>

#include "dds.hpp"
#include "gltf_scene.hpp"

namespace ew {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr int kFloat = 5126, kU8 = 5121, kU16 = 5123, kU32 = 5125, kI8 = 5120, kI16 = 5122;

// A directory of its own per test, removed afterwards.
class Gltf : public ::testing::Test {
protected:
  fs::path dir;
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir = fs::temp_directory_path() / ("ew_gltf_" + std::to_string(getpid()) + "_" + info->name());
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
};

void writeBytes(const fs::path& p, std::span<const uint8_t> b) {
  std::ofstream(p, std::ios::binary).write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
}
void writeText(const fs::path& p, const std::string& s) { std::ofstream(p, std::ios::binary) << s; }

std::vector<uint8_t> fileBytes(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), {}};
}

std::string base64(std::span<const uint8_t> in) {
  static const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (size_t i = 0; i < in.size(); i += 3) {
    const uint32_t v = uint32_t(in[i]) << 16 | (i + 1 < in.size() ? uint32_t(in[i + 1]) << 8 : 0) | (i + 2 < in.size() ? in[i + 2] : 0);
    out += t[v >> 18 & 63];
    out += t[v >> 12 & 63];
    out += i + 1 < in.size() ? t[v >> 6 & 63] : '=';
    out += i + 2 < in.size() ? t[v & 63] : '=';
  }
  return out;
}

// A glTF document and its binary buffer, built piece by piece.
struct Doc {
  json j = {{"asset", {{"version", "2.0"}}}};
  std::vector<uint8_t> bin;

  int push(const char* key, json value) {
    j[key].push_back(std::move(value));
    return static_cast<int>(j[key].size() - 1);
  }
  int view(const void* data, size_t bytes, size_t stride = 0) {
    while (bin.size() % 4) bin.push_back(0);
    json v = {{"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", bytes}};
    if (stride) v["byteStride"] = stride;
    bin.insert(bin.end(), static_cast<const uint8_t*>(data), static_cast<const uint8_t*>(data) + bytes);
    return push("bufferViews", v);
  }
  int accessor(int view, size_t offset, size_t count, int componentType, const char* type, bool normalized = false) {
    json a = {{"bufferView", view}, {"byteOffset", offset}, {"count", count}, {"componentType", componentType}, {"type", type}};
    if (normalized) a["normalized"] = true;
    return push("accessors", a);
  }
  template <class T>
  int data(const std::vector<T>& v, int componentType, const char* type, size_t components, bool normalized = false) {
    return accessor(view(v.data(), v.size() * sizeof(T)), 0, v.size() / components, componentType, type, normalized);
  }
  int positions(const std::vector<float>& p) { return data(p, kFloat, "VEC3", 3); }
  // A mesh of one primitive, placed by one node in the scene.
  int place(json primitive, json node = json::object()) {
    const int mesh = push("meshes", {{"primitives", json::array({primitive})}});
    node["mesh"] = mesh;
    const int n = push("nodes", node);
    if (!j.contains("scenes")) j["scenes"] = json::array({{{"nodes", json::array()}}});
    j["scenes"][0]["nodes"].push_back(n);
    return n;
  }

  // The buffer is NAME.bin unless the document names its buffers itself.
  fs::path write(const fs::path& dir, const std::string& name = "scene") const {
    json g = j;
    if (!bin.empty()) {
      if (!g.contains("buffers")) g["buffers"] = json::array({{{"uri", name + ".bin"}, {"byteLength", bin.size()}}});
      writeBytes(dir / (name + ".bin"), bin);
    }
    writeText(dir / (name + ".gltf"), g.dump());
    return dir / (name + ".gltf");
  }
  // The buffer is the BIN chunk unless the document names its buffers itself.
  std::vector<uint8_t> glb() const {
    json g = j;
    std::vector<uint8_t> b = bin;
    while (b.size() % 4) b.push_back(0);
    if (!b.empty() && !g.contains("buffers")) g["buffers"] = json::array({{{"byteLength", bin.size()}}});
    std::string text = g.dump();
    while (text.size() % 4) text += ' ';
    std::string out = "glTF";
    const auto u32 = [&](uint32_t v) { out.append(reinterpret_cast<const char*>(&v), 4); };
    u32(2);
    u32(static_cast<uint32_t>(12 + 8 + text.size() + (b.empty() ? 0 : 8 + b.size())));
    u32(static_cast<uint32_t>(text.size()));
    u32(0x4E4F534A);
    out += text;
    if (!b.empty()) {
      u32(static_cast<uint32_t>(b.size()));
      u32(0x004E4942);
      out.append(b.begin(), b.end());
    }
    return {out.begin(), out.end()};
  }
};

// A unit quad in the xy plane facing +z, two triangles, glTF's uv (origin top left: v down).
const std::vector<float> kQuad = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
const std::vector<float> kQuadUv = {0, 1, 1, 1, 1, 0, 0, 0};
const std::vector<uint32_t> kQuadIndices = {0, 1, 2, 0, 2, 3};

json quadPrimitive(Doc& d, bool normals = true) {
  json p = {{"attributes", {{"POSITION", d.positions(kQuad)}, {"TEXCOORD_0", d.data(kQuadUv, kFloat, "VEC2", 2)}}},
            {"indices", d.data(kQuadIndices, kU32, "SCALAR", 1)}};
  if (normals) p["attributes"]["NORMAL"] = d.data(std::vector<float>{0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1}, kFloat, "VEC3", 3);
  return p;
}

// Bytes this process has read so far (Linux's /proc/self/io), to see which files a load reads.
uint64_t bytesRead() {
  std::ifstream io("/proc/self/io");
  std::string key;
  uint64_t value = 0;
  while (io >> key >> value)
    if (key == "rchar:") return value;
  ADD_FAILURE() << "no rchar in /proc/self/io";
  return 0;
}

SceneData load(const fs::path& p, MeshSource source = MeshSource::GltfBuffers) {
  SceneData s;
  std::string error;
  GltfLoadOptions o;
  o.meshSource = source;
  EXPECT_TRUE(loadGltfScene(p, o, s, error)) << error;
  return s;
}

std::string loadError(const fs::path& p) {
  SceneData s;
  std::string error;
  EXPECT_FALSE(loadGltfScene(p, {}, s, error)) << "loaded " << p;
  return error;
}

#define EXPECT_HAS(text, part) EXPECT_NE(std::string(text).find(part), std::string::npos) << (text)

void expectNear(const glm::mat4& a, const glm::mat4& b) {
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) EXPECT_NEAR(a[c][r], b[c][r], 1e-5f) << "column " << c << " row " << r;
}

TEST(GltfConversions, BlinnPhongFromMetallicRoughness) {
  // roughness 0.5: alpha 0.25, n = 2 / 0.0625 - 2 = 30; dielectric F0 0.04: 0.04 * 38 / 8.
  BlinnPhong bp = blinnPhongFromMetallicRoughness(glm::vec3(0.5f), 0.0f, 0.5f);
  EXPECT_NEAR(bp.shininess, 30.0f, 1e-3f);
  EXPECT_NEAR(bp.specular, 0.19f, 1e-5f);
  // A rough metal: n clamps to 1; F0 = luminance(1, 0.2, 0.1) = 0.2126 + 0.14304 + 0.00722.
  bp = blinnPhongFromMetallicRoughness({1.0f, 0.2f, 0.1f}, 1.0f, 1.0f);
  EXPECT_EQ(bp.shininess, 1.0f);
  EXPECT_NEAR(bp.specular, 0.36286f * 9.0f / 8.0f, 1e-5f);
  // Half metal, roughness 0.6: alpha 0.36, n = 2 / 0.1296 - 2 = 13.432; F0 = (0.04 + 0.5) / 2.
  bp = blinnPhongFromMetallicRoughness(glm::vec3(0.5f), 0.5f, 0.6f);
  EXPECT_NEAR(bp.shininess, 13.4321f, 1e-3f);
  EXPECT_NEAR(bp.specular, 0.27f * (13.4321f + 8.0f) / 8.0f, 1e-4f);
  // Smooth: the exponent clamps to 255 and the intensity to 1.
  bp = blinnPhongFromMetallicRoughness(glm::vec3(1.0f), 1.0f, 0.0f);
  EXPECT_EQ(bp.shininess, 255.0f);
  EXPECT_EQ(bp.specular, 1.0f);
}

TEST(GltfConversions, DefaultLightAboveTheCentreGivesItThreeUnits) {
  const Aabb box{{-2, 0, -1}, {4, 2, 3}};
  const PointLight l = defaultLight(box);
  const float d = 0.5f * std::sqrt(36.0f + 4.0f + 16.0f);
  EXPECT_NEAR(l.position.x, 1.0f, 1e-6f);
  EXPECT_NEAR(l.position.y, 1.0f + d, 1e-5f);
  EXPECT_NEAR(l.position.z, 1.0f, 1e-6f);
  EXPECT_GE(l.position.y, box.max.y);
  const float dc = glm::distance(l.position, glm::vec3(1, 1, 1));
  EXPECT_NEAR(l.intensity / (l.attenuation.x + l.attenuation.y * dc + l.attenuation.z * dc * dc), 3.0f, 1e-4f);
}

TEST_F(Gltf, HierarchyOfTrsAndMatrixNodesMatchesGlm) {
  Doc d;
  const glm::quat q = glm::angleAxis(0.7f, glm::normalize(glm::vec3(1, 2, 3)));
  const glm::mat4 childMatrix = glm::rotate(glm::translate(glm::mat4(1), {0.5f, -1, 2}), 1.1f, glm::vec3(0, 1, 0));
  json matrix = json::array();
  for (int i = 0; i < 16; ++i) matrix.push_back(glm::value_ptr(childMatrix)[i]);
  const int mesh = d.push("meshes", {{"primitives", json::array({quadPrimitive(d)})}});
  // node 2 (TRS) -> node 0 (matrix) -> node 1 (TRS, scale only), listed children before parents.
  d.push("nodes", {{"matrix", matrix}, {"mesh", mesh}, {"children", {1}}, {"name", "child"}});
  d.push("nodes", {{"scale", {2, 3, 4}}, {"mesh", mesh}, {"name", "grandchild"}});
  d.push("nodes", {{"translation", {1, 2, 3}}, {"rotation", {q.x, q.y, q.z, q.w}}, {"scale", {2, 1, 3}}, {"mesh", mesh}, {"children", {0}}, {"name", "root"}});
  d.j["scenes"] = json::array({{{"nodes", {2}}}});
  const SceneData s = load(d.write(dir));
  ASSERT_EQ(s.instances.size(), 3u);
  ASSERT_EQ(s.meshes.size(), 1u);
  const glm::mat4 root = glm::translate(glm::mat4(1), {1, 2, 3}) * glm::mat4_cast(q) * glm::scale(glm::mat4(1), {2, 1, 3});
  std::map<std::string, glm::mat4> world;
  for (const InstanceData& i : s.instances) world[i.name] = i.world;
  expectNear(world.at("root"), root);
  expectNear(world.at("child"), root * childMatrix);
  expectNear(world.at("grandchild"), root * childMatrix * glm::scale(glm::mat4(1), {2, 3, 4}));
  // The bounds hold every transformed corner of the quad, and no more.
  glm::vec3 lo(1e9f), hi(-1e9f);
  for (const auto& [name, m] : world)
    for (int k = 0; k < 4; ++k) {
      const glm::vec3 p(m * glm::vec4(kQuad[k * 3], kQuad[k * 3 + 1], kQuad[k * 3 + 2], 1));
      lo = glm::min(lo, p), hi = glm::max(hi, p);
    }
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(s.bounds.min[k], lo[k], 1e-4f);
    EXPECT_NEAR(s.bounds.max[k], hi[k], 1e-4f);
  }
}

TEST_F(Gltf, EveryIndexTypeAndNoIndices) {
  for (int type : {kU8, kU16, kU32, 0}) {
    Doc d;
    json p = {{"attributes", {{"POSITION", d.positions(kQuad)}}}};
    if (type == kU8) p["indices"] = d.data(std::vector<uint8_t>{0, 1, 2, 0, 2, 3}, kU8, "SCALAR", 1);
    if (type == kU16) p["indices"] = d.data(std::vector<uint16_t>{0, 1, 2, 0, 2, 3}, kU16, "SCALAR", 1);
    if (type == kU32) p["indices"] = d.data(kQuadIndices, kU32, "SCALAR", 1);
    if (type == 0) p["attributes"]["POSITION"] = d.positions({0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 0, 0, 1, 1, 0, 0, 1, 0});
    d.place(p);
    const SceneData s = load(d.write(dir));
    const MeshData& m = s.meshes.at(0).primitives.at(0).mesh;
    // No NORMAL: flat normals, so three vertices per triangle, each facing +z.
    ASSERT_EQ(m.vertices.size(), 6u) << type;
    EXPECT_EQ(m.indices, (std::vector<uint32_t>{0, 1, 2, 3, 4, 5}));
    const std::vector<glm::vec3> corners = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    for (size_t i = 0; i < 6; ++i) {
      EXPECT_EQ(m.vertices[i].position, corners[i]) << type << " vertex " << i;
      EXPECT_EQ(m.vertices[i].normal, glm::vec3(0, 0, 1));
    }
  }
}

TEST_F(Gltf, StripsAndFansBecomeCounterClockwiseLists) {
  for (int mode : {5, 6}) {
    Doc d;
    // Strip 0 1 2 3 4 and fan 0 1 2 3 4 of points on the unit circle's upper half, seen from +z.
    std::vector<float> p;
    for (int i = 0; i < 5; ++i) {
      const float a = 0.5f * static_cast<float>(i);
      if (mode == 6) p.insert(p.end(), {std::cos(a), std::sin(a), 0.0f});
      else p.insert(p.end(), {static_cast<float>(i / 2), i % 2 ? 0.0f : 1.0f, 0.0f});  // a zigzag
    }
    d.place({{"attributes", {{"POSITION", d.positions(p)}}}, {"indices", d.data(std::vector<uint16_t>{0, 1, 2, 3, 4}, kU16, "SCALAR", 1)}, {"mode", mode}});
    const SceneData s = load(d.write(dir));
    const MeshData& m = s.meshes.at(0).primitives.at(0).mesh;
    ASSERT_EQ(m.indices.size(), 9u);
    // glTF: strip triangle i = (i, i + 1 + i % 2, i + 2 - i % 2); fan triangle i = (i + 1, i + 2, 0).
    const std::vector<int> expected = mode == 5 ? std::vector<int>{0, 1, 2, 1, 3, 2, 2, 3, 4} : std::vector<int>{1, 2, 0, 2, 3, 0, 3, 4, 0};
    for (size_t t = 0; t < 9; ++t)  // flat normals unweld them: compare positions
      EXPECT_EQ(m.vertices[m.indices[t]].position, glm::make_vec3(&p[static_cast<size_t>(expected[t]) * 3])) << mode << " " << t;
    for (const Vertex& v : m.vertices) EXPECT_GT(v.normal.z, 0.999f) << "counter-clockwise seen from +z";
  }
}

TEST_F(Gltf, ComputedTangentsFollowGltfsNormalMapConvention) {
  Doc d;
  d.place(quadPrimitive(d));
  const SceneData s = load(d.write(dir));
  // +u is +x; glTF's normal maps have +y up in the image, which is -v, here +y in space.
  for (const Vertex& v : s.meshes.at(0).primitives.at(0).mesh.vertices) {
    EXPECT_NEAR(v.tangent.x, 1.0f, 1e-6f);
    const glm::vec3 bitangent = v.tangent.w * glm::cross(v.normal, glm::vec3(v.tangent));
    EXPECT_NEAR(bitangent.y, 1.0f, 1e-6f);
  }
}

TEST_F(Gltf, GivenTangentsStridesAndQuantisedAttributesAreReadAsStored) {
  Doc d;
  // Interleaved: position (3 floats), normal (3 i8 normalised + pad), uv (2 u16 normalised), 24 bytes.
  struct V {
    float p[3];
    int8_t n[4];
    uint16_t uv[2];
    float pad;
  };
  static_assert(sizeof(V) == 24);
  std::vector<V> vs(4);
  for (int i = 0; i < 4; ++i) {
    std::copy_n(&kQuad[static_cast<size_t>(i) * 3], 3, vs[static_cast<size_t>(i)].p);
    vs[static_cast<size_t>(i)].n[0] = 0, vs[static_cast<size_t>(i)].n[1] = -127, vs[static_cast<size_t>(i)].n[2] = 0;
    vs[static_cast<size_t>(i)].uv[0] = static_cast<uint16_t>(i * 20000);
    vs[static_cast<size_t>(i)].uv[1] = 65535;
  }
  const int view = d.view(vs.data(), vs.size() * sizeof(V), sizeof(V));
  const std::vector<float> tangents = {1, 0, 0, -1, 1, 0, 0, -1, 0, 0, 1, 1, 0, 0, 1, 1};
  d.place({{"attributes", {{"POSITION", d.accessor(view, 0, 4, kFloat, "VEC3")}, {"NORMAL", d.accessor(view, 12, 4, kI8, "VEC3", true)},
                           {"TEXCOORD_0", d.accessor(view, 16, 4, kU16, "VEC2", true)}, {"TANGENT", d.data(tangents, kFloat, "VEC4", 4)}}},
           {"indices", d.data(kQuadIndices, kU32, "SCALAR", 1)}});
  const SceneData s = load(d.write(dir));
  const MeshData& m = s.meshes.at(0).primitives.at(0).mesh;
  ASSERT_EQ(m.vertices.size(), 4u);
  for (size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(m.vertices[i].position, glm::make_vec3(&kQuad[i * 3]));
    EXPECT_EQ(m.vertices[i].normal, glm::vec3(0, -1, 0));
    EXPECT_FLOAT_EQ(m.vertices[i].uv.x, static_cast<float>(i * 20000) / 65535.0f);
    EXPECT_EQ(m.vertices[i].uv.y, 1.0f);
    EXPECT_EQ(m.vertices[i].tangent, glm::make_vec4(&tangents[i * 4]));
  }
  EXPECT_EQ(m.indices, kQuadIndices);
}

// KHR_mesh_quantization's component types for an attribute, normalised or not, against the
// spec's mappings worked out in double: unsigned c / (2^n - 1), signed max(c / (2^(n-1) - 1), -1),
// and un-normalised integers by value. 8-bit elements padded to a 4-byte stride, as the spec asks.
TEST_F(Gltf, EveryComponentTypeMapsAsTheSpecSays) {
  struct Case {
    int type;
    bool normalized;
    std::vector<int> values;  // 4 uv pairs
    double scale;             // what a normalised value is divided by
  };
  const Case cases[] = {
      {kU8, true, {0, 51, 128, 255, 254, 1, 200, 77}, 255.0},       {kI8, true, {-128, -127, 0, 64, 127, 1, -1, 100}, 127.0},
      {kU16, true, {0, 65535, 32768, 13107, 1, 65534, 40000, 7}, 65535.0},
      {kI16, true, {-32768, -32767, 16384, 32767, 1, -1, 0, 1000}, 32767.0},
      {kU8, false, {0, 3, 7, 255, 1, 2, 100, 9}, 1.0},               {kI8, false, {-128, 5, 0, 127, -1, 2, 3, 4}, 1.0},
      {kU16, false, {0, 65535, 300, 2, 1, 5, 6, 7}, 1.0},             {kI16, false, {-32768, 32767, -300, 2, 1, 0, 9, 8}, 1.0}};
  for (const Case& c : cases) {
    const size_t bytes = c.type == kU8 || c.type == kI8 ? 1 : 2;
    std::vector<uint8_t> raw(4 * 4, 0);  // 4 elements, 4 bytes apart
    for (size_t e = 0; e < 4; ++e)
      for (size_t k = 0; k < 2; ++k) {
        const int v = c.values[e * 2 + k];
        const uint16_t bits = static_cast<uint16_t>(v);
        std::memcpy(&raw[e * 4 + k * bytes], &bits, bytes);  // little-endian: the low byte first
      }
    Doc d;
    json p = quadPrimitive(d);
    p["attributes"]["TEXCOORD_0"] = d.accessor(d.view(raw.data(), raw.size(), 4), 0, 4, c.type, "VEC2", c.normalized);
    d.place(p);
    const SceneData s = load(d.write(dir));
    const MeshData& m = s.meshes.at(0).primitives.at(0).mesh;
    ASSERT_EQ(m.vertices.size(), 4u);
    for (size_t e = 0; e < 4; ++e)
      for (int k = 0; k < 2; ++k) {
        const double v = c.values[e * 2 + static_cast<size_t>(k)];
        const double want = c.normalized ? std::max(v / c.scale, -1.0) : v;
        EXPECT_FLOAT_EQ(m.vertices[e].uv[k], static_cast<float>(want)) << "type " << c.type << (c.normalized ? " normalised" : "") << ", value " << v;
      }
  }
}

TEST_F(Gltf, SparseAccessorsOverrideTheirBase) {
  Doc d;
  const int pos = d.positions(kQuad);
  const std::vector<uint8_t> which = {1, 3};
  const std::vector<float> values = {5, 0, 0, 0, 7, 0};
  d.j["accessors"][static_cast<size_t>(pos)]["sparse"] = {{"count", 2}, {"indices", {{"bufferView", d.view(which.data(), 2)}, {"componentType", kU8}}},
                                                           {"values", {{"bufferView", d.view(values.data(), 24)}}}};
  // And one with no bufferView at all: zeros, then the sparse values.
  const std::vector<uint16_t> which16 = {0, 2};
  const std::vector<float> uvs = {0.25f, 0.5f, 0.75f, 1.0f};
  json zeros = {{"count", 4}, {"componentType", kFloat}, {"type", "VEC2"},
                {"sparse", {{"count", 2}, {"indices", {{"bufferView", d.view(which16.data(), 4)}, {"componentType", kU16}}}, {"values", {{"bufferView", d.view(uvs.data(), 16)}}}}}};
  const int uv = d.push("accessors", zeros);
  d.place({{"attributes", {{"POSITION", pos}, {"TEXCOORD_0", uv}}}, {"indices", d.data(kQuadIndices, kU32, "SCALAR", 1)}});
  const SceneData s = load(d.write(dir));
  const MeshData& m = s.meshes.at(0).primitives.at(0).mesh;  // flat normals: 6 corners
  const std::vector<glm::vec3> corners = {{0, 0, 0}, {5, 0, 0}, {1, 1, 0}, {0, 0, 0}, {1, 1, 0}, {0, 7, 0}};
  const std::vector<glm::vec2> uvAt = {{0.25f, 0.5f}, {0, 0}, {0.75f, 1}, {0.25f, 0.5f}, {0.75f, 1}, {0, 0}};
  ASSERT_EQ(m.vertices.size(), 6u);
  for (size_t i = 0; i < 6; ++i) {
    EXPECT_EQ(m.vertices[i].position, corners[i]) << i;
    EXPECT_EQ(m.vertices[i].uv, uvAt[i]) << i;
  }
}

TEST_F(Gltf, ReadsTheSameFromGlbAsFromGltf) {
  Doc d;
  d.place(quadPrimitive(d), {{"translation", {1, 2, 3}}});
  const SceneData a = load(d.write(dir));
  writeBytes(dir / "scene.glb", d.glb());
  const SceneData b = load(dir / "scene.glb");
  ASSERT_EQ(b.meshes.size(), 1u);
  const MeshData &ma = a.meshes[0].primitives[0].mesh, &mb = b.meshes[0].primitives[0].mesh;
  ASSERT_EQ(ma.vertices.size(), mb.vertices.size());
  EXPECT_EQ(0, std::memcmp(ma.vertices.data(), mb.vertices.data(), ma.vertices.size() * sizeof(Vertex)));
  EXPECT_EQ(ma.indices, mb.indices);
  expectNear(b.instances[0].world, glm::translate(glm::mat4(1), {1, 2, 3}));
}

TEST_F(Gltf, MeshesNamingAnEwmeshLoadFromItWithTheirKeyframes) {
  MeshFile file;
  file.mesh = makeBox({1, 2, 3});
  computeTangents(file.mesh);
  file.bounds = computeBoundingSphere(file.mesh.vertices);
  for (int k = 0; k < 2; ++k) {
    Keyframe key{0.5f * static_cast<float>(k), {}};
    for (const Vertex& v : file.mesh.vertices) key.vertices.push_back({v.position * (1.0f + 0.1f * static_cast<float>(k)), v.normal, glm::vec3(v.tangent)});
    file.keyframes.push_back(key);
  }
  std::string error;
  ASSERT_TRUE(writeMeshFile(dir / "box.ewmesh", file, error)) << error;
  // The glTF holds the same box in its buffers, as the baker writes it.
  Doc d;
  std::vector<float> pos, nrm, tan, uv;
  for (const Vertex& v : file.mesh.vertices) {
    pos.insert(pos.end(), {v.position.x, v.position.y, v.position.z});
    nrm.insert(nrm.end(), {v.normal.x, v.normal.y, v.normal.z});
    tan.insert(tan.end(), {v.tangent.x, v.tangent.y, v.tangent.z, v.tangent.w});
    uv.insert(uv.end(), {v.uv.x, v.uv.y});
  }
  d.place({{"attributes", {{"POSITION", d.positions(pos)}, {"NORMAL", d.data(nrm, kFloat, "VEC3", 3)}, {"TANGENT", d.data(tan, kFloat, "VEC4", 4)},
                           {"TEXCOORD_0", d.data(uv, kFloat, "VEC2", 2)}}},
           {"indices", d.data(file.mesh.indices, kU32, "SCALAR", 1)}});
  d.j["meshes"][0]["extras"] = {{"ewmesh", "box.ewmesh"}};
  d.bin.resize(d.bin.size() + (1 << 20));  // a large .bin, so whether it is read shows
  const fs::path scene = d.write(dir);
  const uint64_t before = bytesRead();
  const SceneData a = load(scene, MeshSource::Ewmesh);
  const uint64_t between = bytesRead();
  const SceneData b = load(scene, MeshSource::GltfBuffers);
  EXPECT_LT(between - before, 100000u) << "with meshes from .ewmesh files the .bin is not read";
  EXPECT_GT(bytesRead() - between, 1u << 20);
  const PrimitiveData &pa = a.meshes.at(0).primitives.at(0), &pb = b.meshes.at(0).primitives.at(0);
  ASSERT_EQ(pa.ewmesh.keyCount(), 2u);
  EXPECT_EQ(pa.ewmesh.keyVertex(1, 5).position, file.keyframes[1].vertices[5].position);
  EXPECT_FALSE(pb.animated());
  EXPECT_TRUE(pa.mesh.vertices.empty()) << "the vertices stay in the mapped file";
  ASSERT_EQ(pa.view().vertices.size(), pb.mesh.vertices.size());
  EXPECT_EQ(0, std::memcmp(pa.view().vertices.data(), pb.mesh.vertices.data(), pb.mesh.vertices.size() * sizeof(Vertex)));
  EXPECT_TRUE(std::ranges::equal(pa.view().indices, pb.mesh.indices));
  EXPECT_EQ(pa.bounds.radius, file.bounds.radius);
  EXPECT_TRUE(a.warnings.empty());
  // A damaged .ewmesh is an error naming both files; a stale one (other vertex count) a warning.
  std::vector<uint8_t> bytes = fileBytes(dir / "box.ewmesh");
  bytes[200] ^= 1;  // in a vertex
  writeBytes(dir / "box.ewmesh", bytes);
  std::string e = loadError(scene);
  EXPECT_HAS(e, "scene.gltf: mesh 0: ");
  EXPECT_HAS(e, "box.ewmesh: checksum mismatch");
  file.mesh = makeBox({1, 1, 1});
  file.mesh.vertices.pop_back();
  file.mesh.indices.resize(file.mesh.indices.size() - 6);
  file.keyframes.clear();
  ASSERT_TRUE(writeMeshFile(dir / "box.ewmesh", file, error)) << error;
  const SceneData stale = load(scene, MeshSource::Ewmesh);
  ASSERT_EQ(stale.warnings.size(), 1u);
  EXPECT_HAS(stale.warnings[0], "its .ewmesh has 23 vertices, the glTF's POSITION 24");
  d.j["meshes"][0]["extras"]["ewmesh"] = "../box.ewmesh";
  EXPECT_HAS(loadError(d.write(dir)), "mesh 0 extras.ewmesh uri '../box.ewmesh' leaves the scene's directory");
}

// ---- lights, materials, images ----------------------------------------------------------------

TEST_F(Gltf, PunctualLightsAndTheDefault) {
  Doc d;
  d.place(quadPrimitive(d));
  const fs::path unlit = d.write(dir, "unlit");
  const SceneData none = load(unlit);
  ASSERT_EQ(none.lights.size(), 1u);
  EXPECT_EQ(none.lights[0].position, defaultLight(none.bounds).position);
  EXPECT_TRUE(none.warnings.empty());

  d.j["extensionsUsed"] = {"KHR_lights_punctual"};
  d.j["extensions"]["KHR_lights_punctual"]["lights"] = {{{"type", "point"}, {"intensity", 40}, {"color", {1, 0.5, 0.25}}},
                                                       {{"type", "point"}, {"intensity", 6}, {"extras", {{"attenuation", {1, 0.09, 0.032}}}}}};
  const int parent = d.push("nodes", {{"translation", {0, 3, 0}}, {"children", {d.push("nodes", {{"translation", {1, 0, 0}}, {"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}})}}});
  const int second = d.push("nodes", {{"translation", {0, 4.5, 0}}, {"extensions", {{"KHR_lights_punctual", {{"light", 1}}}}}});
  d.j["scenes"][0]["nodes"].push_back(parent);
  d.j["scenes"][0]["nodes"].push_back(second);
  const SceneData s = load(d.write(dir));
  ASSERT_EQ(s.lights.size(), 2u);
  EXPECT_EQ(s.lights[0].position, glm::vec3(1, 3, 0));
  EXPECT_EQ(s.lights[0].color, glm::vec3(1, 0.5f, 0.25f));
  EXPECT_EQ(s.lights[0].intensity, 40.0f);  // candela, as the renderer's intensity
  EXPECT_EQ(s.lights[0].attenuation, glm::vec3(kLightCore, 0, 1));
  EXPECT_EQ(s.lights[1].attenuation, glm::vec3(1, 0.09f, 0.032f));
  EXPECT_EQ(s.lights[1].intensity, 6.0f);
  EXPECT_TRUE(s.warnings.empty());
}

// Pixels with a value per texel and channel, so a swapped row or channel shows.
std::vector<uint8_t> pattern(int w, int h, int channels) {
  std::vector<uint8_t> px(static_cast<size_t>(w * h * channels));
  for (size_t i = 0; i < px.size(); ++i) px[i] = static_cast<uint8_t>(i * 37 + 11);
  return px;
}

void writePicture(const fs::path& p, int w, int h, int channels, const std::vector<uint8_t>& px) {
  auto out = OIIO::ImageOutput::create(p.string());
  ASSERT_TRUE(out);
  ASSERT_TRUE(out->open(p.string(), OIIO::ImageSpec(w, h, channels, OIIO::TypeDesc::UINT8)));
  ASSERT_TRUE(out->write_image(OIIO::TypeDesc::UINT8, px.data()));
  ASSERT_TRUE(out->close());
}

TEST_F(Gltf, PngTexturesFromAFileADataUriAndAGlbBufferView) {
  const std::vector<uint8_t> rgb = pattern(5, 3, 3), grey = pattern(4, 2, 1);
  writePicture(dir / "albedo.png", 5, 3, 3, rgb);
  writePicture(dir / "normal.png", 4, 2, 1, grey);
  const std::vector<uint8_t> normalPng = fileBytes(dir / "normal.png");
  for (int variant = 0; variant < 2; ++variant) {
    Doc d;
    d.push("images", {{"uri", "albedo.png"}});
    if (variant == 0) d.push("images", {{"uri", "data:image/png;base64," + base64(normalPng)}});
    else d.push("images", {{"bufferView", d.view(normalPng.data(), normalPng.size())}, {"mimeType", "image/png"}});
    d.push("textures", {{"source", 0}});
    d.push("textures", {{"source", 1}});
    d.push("materials", {{"name", "m"}, {"pbrMetallicRoughness", {{"baseColorFactor", {0.5, 0.25, 1, 1}}, {"baseColorTexture", {{"index", 0}}}, {"metallicFactor", 0}, {"roughnessFactor", 0.5}}},
                         {"normalTexture", {{"index", 1}, {"scale", 0.5}}}});
    json p = quadPrimitive(d);
    p["material"] = 0;
    d.place(p);
    fs::path file = d.write(dir);
    if (variant == 1) {
      writeBytes(dir / "scene.glb", d.glb());
      file = dir / "scene.glb";
    }
    const SceneData s = load(file);
    ASSERT_EQ(s.materials.size(), 1u);
    const MaterialData& m = s.materials[0];
    EXPECT_EQ(m.baseColor, glm::vec4(0.5f, 0.25f, 1, 1));
    EXPECT_NEAR(m.shininess, 30.0f, 1e-3f);
    EXPECT_NEAR(m.specular, 0.19f, 1e-5f);
    EXPECT_EQ(m.normalScale, 0.5f);
    ASSERT_GE(m.albedoImage, 0);
    ASSERT_GE(m.normalImage, 0);
    const ImageData& a = s.images[static_cast<size_t>(m.albedoImage)];
    const ImageData& n = s.images[static_cast<size_t>(m.normalImage)];
    EXPECT_TRUE(a.srgb);
    EXPECT_FALSE(n.srgb);
    EXPECT_EQ(a.path, fs::canonical(dir / "albedo.png"));
    EXPECT_TRUE(n.path.empty());
    ASSERT_EQ(a.width, 5);
    ASSERT_EQ(a.height, 3);
    ASSERT_EQ(n.width, 4);
    for (size_t i = 0; i < 15; ++i) {
      EXPECT_EQ(a.rgba[i * 4], rgb[i * 3]);
      EXPECT_EQ(a.rgba[i * 4 + 1], rgb[i * 3 + 1]);
      EXPECT_EQ(a.rgba[i * 4 + 2], rgb[i * 3 + 2]);
      EXPECT_EQ(a.rgba[i * 4 + 3], 255);
    }
    for (size_t i = 0; i < 8; ++i)
      for (int c = 0; c < 3; ++c) EXPECT_EQ(n.rgba[i * 4 + static_cast<size_t>(c)], grey[i]);
    EXPECT_TRUE(s.warnings.empty());
  }
}

TEST_F(Gltf, JpegAndDdsTexturesAndAMetallicRoughnessMap) {
  // A flat colour survives JPEG within a few steps.
  std::vector<uint8_t> flat(8 * 8 * 3);
  for (size_t i = 0; i < flat.size(); ++i) flat[i] = i % 3 == 0 ? 200 : i % 3 == 1 ? 100 : 50;
  writePicture(dir / "albedo.jpg", 8, 8, 3, flat);
  // Metallic-roughness: 2x1, texel 0 rough dielectric, texel 1 smooth metal.
  writePicture(dir / "mr.png", 2, 1, 3, {0, 255, 0, 0, 64, 255});
  DdsImage dds;
  dds.format = BlockFormat::Dxt5;
  dds.normalMap = true;
  dds.width = dds.height = 8;
  dds.levels = fullMipCount(8, 8);
  dds.data.resize(levelOffset(dds, dds.levels));
  for (size_t i = 0; i < dds.data.size(); ++i) dds.data[i] = static_cast<uint8_t>(i);
  writeBytes(dir / "normal.dds", encodeDds(dds));

  Doc d;
  d.j["extensionsUsed"] = {"MSFT_texture_dds"};
  d.push("images", {{"uri", "albedo.jpg"}});
  d.push("images", {{"uri", "mr.png"}});
  d.push("images", {{"uri", "normal.dds"}, {"mimeType", "image/vnd-ms.dds"}});
  d.push("images", {{"uri", "albedo.jpg"}});
  d.push("textures", {{"source", 0}});
  d.push("textures", {{"source", 1}});
  d.push("textures", {{"source", 3}, {"extensions", {{"MSFT_texture_dds", {{"source", 2}}}}}});  // DDS preferred, JPEG the fallback
  d.push("materials", {{"pbrMetallicRoughness", {{"baseColorFactor", {1, 0.2, 0.1, 1}}, {"baseColorTexture", {{"index", 0}}}, {"metallicFactor", 1}, {"roughnessFactor", 1},
                                                 {"metallicRoughnessTexture", {{"index", 1}}}}},
                       {"normalTexture", {{"index", 2}}}});
  json p = quadPrimitive(d);
  p["material"] = 0;
  d.place(p);
  const SceneData s = load(d.write(dir));
  ASSERT_EQ(s.materials.size(), 1u);
  const MaterialData& m = s.materials[0];
  const ImageData& a = s.images.at(static_cast<size_t>(m.albedoImage));
  ASSERT_EQ(a.width, 8);
  for (size_t i = 0; i < 64; ++i) {
    EXPECT_NEAR(a.rgba[i * 4], 200, 4);
    EXPECT_NEAR(a.rgba[i * 4 + 1], 100, 4);
    EXPECT_NEAR(a.rgba[i * 4 + 2], 50, 4);
  }
  const ImageData& n = s.images.at(static_cast<size_t>(m.normalImage));
  ASSERT_TRUE(n.dds);
  EXPECT_TRUE(n.dds->file) << "a DDS file is mapped";
  EXPECT_TRUE(std::ranges::equal(n.dds->blocks(), dds.data));
  EXPECT_TRUE(m.normalIsDxt5nm);
  EXPECT_FALSE(n.srgb);
  // The specular map: per texel the formula's intensity; the exponent from the mean roughness.
  const ImageData& sp = s.images.at(static_cast<size_t>(m.specularImage));
  ASSERT_EQ(sp.width, 2);
  const glm::vec3 base(1, 0.2f, 0.1f);
  EXPECT_EQ(sp.rgba[0], std::lround(255 * blinnPhongFromMetallicRoughness(base, 0, 1).specular));
  EXPECT_EQ(sp.rgba[4], std::lround(255 * blinnPhongFromMetallicRoughness(base, 1, 64 / 255.0f).specular));
  EXPECT_EQ(sp.rgba[1], sp.rgba[0]);
  EXPECT_EQ(sp.rgba[3], 255);
  EXPECT_EQ(m.specular, 1.0f);
  EXPECT_NEAR(m.shininess, blinnPhongFromMetallicRoughness(base, 1, (1 + 64 / 255.0f) / 2).shininess, 1e-3f);
  // Only what materials use becomes a scene image: albedo, normal, specular (not the raw map).
  EXPECT_EQ(s.images.size(), 3u);
  EXPECT_TRUE(s.warnings.empty()) << s.warnings[0];
}

TEST_F(Gltf, MaterialExtrasCarryBlinnPhongTermsAndMaps) {
  writePicture(dir / "spec.png", 2, 2, 1, {10, 20, 30, 40});
  writePicture(dir / "height.png", 2, 2, 1, {50, 60, 70, 80});
  Doc d;
  d.push("images", {{"uri", "spec.png"}});
  d.push("images", {{"uri", "height.png"}});
  d.push("textures", {{"source", 0}});
  d.push("textures", {{"source", 1}});
  // Explicit terms win over the metallic-roughness ones; a specular map alone means intensity 1.
  d.push("materials", {{"name", "explicit"}, {"pbrMetallicRoughness", {{"metallicFactor", 1}, {"roughnessFactor", 0.2}}},
                       {"extras", {{"specularTexture", 0}, {"heightTexture", 1}, {"parallaxDepth", 0.02}, {"specular", 0.3}, {"shininess", 77}}}});
  d.push("materials", {{"name", "map only"}, {"pbrMetallicRoughness", {{"metallicFactor", 0}, {"roughnessFactor", 0.5}}}, {"extras", {{"specularTexture", 0}}}});
  for (int k = 0; k < 2; ++k) {
    json p = quadPrimitive(d);
    p["material"] = k;
    d.place(p);
  }
  const SceneData s = load(d.write(dir));
  ASSERT_EQ(s.materials.size(), 2u);
  const MaterialData &a = s.materials[0], &b = s.materials[1];
  EXPECT_EQ(a.specular, 0.3f);
  EXPECT_EQ(a.shininess, 77.0f);
  EXPECT_FLOAT_EQ(a.parallaxDepth, 0.02f);
  ASSERT_GE(a.specularImage, 0);
  ASSERT_GE(a.heightImage, 0);
  EXPECT_EQ(s.images[static_cast<size_t>(a.specularImage)].rgba[4], 20);
  EXPECT_EQ(s.images[static_cast<size_t>(a.heightImage)].rgba[8], 70);
  EXPECT_FALSE(s.images[static_cast<size_t>(a.specularImage)].srgb);
  EXPECT_EQ(b.specular, 1.0f);
  EXPECT_NEAR(b.shininess, 30.0f, 1e-3f);  // from roughness 0.5
  EXPECT_EQ(b.specularImage, a.specularImage) << "one image, loaded once";
  EXPECT_EQ(b.heightImage, -1);
  EXPECT_EQ(s.images.size(), 2u);
  // A metal's intensity (F0 (n + 8) / 8) above 1 is kept, up to the largest any exponent allows.
  d.j["materials"][0]["extras"]["specular"] = 8.1;
  EXPECT_EQ(load(d.write(dir)).materials[0].specular, 8.1f);
  d.j["materials"][0]["extras"]["specular"] = 100;
  EXPECT_EQ(load(d.write(dir)).materials[0].specular, kMaxSpecular);
  d.j["materials"][1]["extras"]["specularTexture"] = 9;
  EXPECT_HAS(loadError(d.write(dir)), "material 1 extras.specularTexture names texture 9, which does not exist");
  d.j["materials"][1]["extras"]["specularTexture"] = "spec.png";
  EXPECT_HAS(loadError(d.write(dir)), "material 1 extras.specularTexture is not a texture index");
}

TEST_F(Gltf, ABrokenImageIsAWarningAndTheMaterialGoesWithoutIt) {
  writeText(dir / "bad.png", "\x89PNG\r\n\x1a\n this is not a png");
  Doc d;
  d.push("images", {{"uri", "bad.png"}});
  d.push("images", {{"uri", "missing.png"}});
  d.push("textures", {{"source", 0}});
  d.push("textures", {{"source", 1}});
  d.push("materials", {{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}, {"normalTexture", {{"index", 1}}}});
  json p = quadPrimitive(d);
  p["material"] = 0;
  d.place(p);
  const SceneData s = load(d.write(dir));
  EXPECT_EQ(s.materials.at(0).albedoImage, -1);
  EXPECT_EQ(s.materials.at(0).normalImage, -1);
  ASSERT_EQ(s.warnings.size(), 2u);
  EXPECT_HAS(s.warnings[0], "image 0 ('bad.png'): cannot decode it");
  EXPECT_HAS(s.warnings[0], "(drawn without it)");
  EXPECT_HAS(s.warnings[1], "missing.png': no such file");
}

TEST_F(Gltf, EachUnsupportedFeatureGivesExactlyOneWarningLine) {
  Doc d;
  d.j["extensionsUsed"] = {"KHR_lights_punctual", "KHR_materials_clearcoat", "KHR_texture_transform"};
  d.j["extensions"]["KHR_lights_punctual"]["lights"] = {{{"type", "spot"}, {"spot", json::object()}}, {{"type", "directional"}}};
  d.push("materials", {{"extensions", {{"KHR_materials_clearcoat", json::object()}}}, {"alphaMode", "BLEND"}});
  d.push("materials", {{"extensions", {{"KHR_materials_clearcoat", json::object()}}}, {"alphaMode", "MASK"}});
  for (int k = 0; k < 2; ++k) {
    json tri = quadPrimitive(d);
    tri["material"] = k;
    d.place(tri, {{"skin", 0}});
    d.place({{"attributes", {{"POSITION", d.positions(kQuad)}}}, {"mode", 0}});  // points
  }
  for (int light : {0, 0, 1}) {
    const int n = d.push("nodes", {{"extensions", {{"KHR_lights_punctual", {{"light", light}}}}}});
    d.j["scenes"][0]["nodes"].push_back(n);
  }
  d.j["skins"] = {{{"joints", {0}}}};
  d.j["animations"] = json::array();
  const SceneData s = load(d.write(dir));
  ASSERT_EQ(s.instances.size(), 4u);
  ASSERT_EQ(s.lights.size(), 2u);  // the spot light (twice) as a point light, not the directional one
  std::map<std::string, int> seen;
  for (const std::string& w : s.warnings) {
    EXPECT_EQ(w.find('\n'), std::string::npos);
    EXPECT_EQ(w.rfind((dir / "scene.gltf").string() + ": ", 0), 0u) << w;
    for (const char* what : {"skins", "points", "KHR_materials_clearcoat", "KHR_texture_transform", "alphaMode", "spot", "directional"})
      seen[what] += w.find(what) != std::string::npos;
  }
  for (const auto& [what, count] : seen) EXPECT_EQ(count, 1) << what;
  EXPECT_EQ(s.warnings.size(), 7u);
}

// ---- bad input ----------------------------------------------------------------------------------

TEST_F(Gltf, AccessorsOutsideTheirBufferViewOrBuffer) {
  Doc d;
  d.place(quadPrimitive(d));
  const json good = d.j;
  const fs::path file = dir / "scene.gltf";
  const auto with = [&](auto&& change) {
    d.j = good;
    change(d.j);
    d.write(dir);
    return loadError(file);
  };
  // POSITION is accessor 0 in bufferView 0 (48 bytes).
  EXPECT_HAS(with([](json& j) { j["accessors"][0]["count"] = 5; }), "scene.gltf: accessor 0 (mesh 0 primitive 0 POSITION) reads past the end of bufferView 0");
  EXPECT_HAS(with([](json& j) { j["accessors"][0]["byteOffset"] = 1; }), "accessor 0 (mesh 0 primitive 0 POSITION) reads past the end of bufferView 0");
  const size_t binBytes = d.bin.size();  // one byte too far:
  EXPECT_HAS(with([&](json& j) { j["bufferViews"][0]["byteOffset"] = binBytes - 47; }), "bufferView 0 reads past the end of buffer 0");
  EXPECT_HAS(with([](json& j) { j["accessors"][0]["count"] = uint64_t(1) << 62; }), "accessor 0 (mesh 0 primitive 0 POSITION) reads past the end of bufferView 0");
  EXPECT_HAS(with([](json& j) { j["accessors"][2]["count"] = uint64_t(1) << 62; }), "accessor 2 (mesh 0 primitive 0 indices) reads past the end of bufferView 2");
  EXPECT_HAS(with([](json& j) { j["accessors"][3]["count"] = (uint64_t(1) << 62) + 4; }), "accessor 3 (mesh 0 primitive 0 NORMAL) reads past the end of bufferView 3");
  EXPECT_HAS(with([](json& j) { j["bufferViews"][0]["byteLength"] = 4000; }), "bufferView 0 reads past the end of buffer 0");
  EXPECT_HAS(with([](json& j) { j["bufferViews"][0]["byteOffset"] = uint64_t(1) << 63; }), "bufferView 0 reads past the end of buffer 0");
  EXPECT_HAS(with([](json& j) { j["bufferViews"][0]["byteStride"] = 8; }), "bufferView 0's byteStride 8 is shorter than an element");
  EXPECT_HAS(with([](json& j) { j["accessors"][0]["bufferView"] = 17; }), "names bufferView 17, which does not exist");
  EXPECT_HAS(with([](json& j) { j["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = 40; }), "names accessor 40, which does not exist");
  EXPECT_HAS(with([](json& j) { j["accessors"][0]["type"] = "VEC2"; }), "has 2 components per element, expected 3");
  EXPECT_HAS(with([](json& j) { j["accessors"][0]["componentType"] = kU32; }), "component type 5125, not one a vertex attribute may have");
  EXPECT_HAS(with([](json& j) { j["accessors"][2]["componentType"] = kFloat; }), "accessor 2 (mesh 0 primitive 0 indices) has component type 5126, not u8, u16 or u32");
  EXPECT_HAS(with([](json& j) { j["accessors"][2]["count"] = 5; }), "5 vertex indices, not a whole number of triangles");
  EXPECT_HAS(with([](json& j) { j["accessors"][3]["count"] = 3; }), "NORMAL has 3 elements, POSITION 4");
  EXPECT_HAS(with([](json& j) { j["nodes"][0]["mesh"] = 3; }), "node 0 names mesh 3, which does not exist");
  EXPECT_HAS(with([](json& j) { j["meshes"][0]["primitives"][0]["material"] = 0; }), "names material 0, which does not exist");
  EXPECT_HAS(with([](json& j) { j["nodes"][0]["rotation"] = {0, 0, 0, 0}; }), "node 0 has a rotation that is not a unit quaternion");
  EXPECT_HAS(with([](json& j) { j["nodes"][0]["scale"] = {1, 1}; }), "node 0 has a scale of 2 numbers");
}

TEST_F(Gltf, IndicesPastTheVerticesAndNonFiniteValues) {
  Doc d;
  const int pos = d.positions({0, 0, 0, 1, 0, 0, 1, 1, 0, 0, std::numeric_limits<float>::quiet_NaN(), 0});
  d.place({{"attributes", {{"POSITION", pos}}}, {"indices", d.data(std::vector<uint16_t>{0, 1, 2}, kU16, "SCALAR", 1)}});
  EXPECT_HAS(loadError(d.write(dir)), "scene.gltf: accessor 0 (mesh 0 primitive 0 POSITION) holds a NaN or infinity");
  Doc e;
  e.place({{"attributes", {{"POSITION", e.positions(kQuad)}}}, {"indices", e.data(std::vector<uint8_t>{0, 1, 2, 0, 2, 4}, kU8, "SCALAR", 1)}});
  EXPECT_HAS(loadError(e.write(dir)), "scene.gltf: mesh 0 primitive 0: index 5 is 4, past the 4 vertices");
  Doc f;
  f.place(quadPrimitive(f), {{"translation", {0, 1e39, 0}}});  // overflows float: infinite
  EXPECT_HAS(loadError(f.write(dir)), "bounds are not finite");
  Doc h;
  const int bad = h.data(std::vector<float>{0, 0, 1, 0, 0, 1, std::numeric_limits<float>::infinity(), 0, 1, 0, 0, 1}, kFloat, "VEC3", 3);
  json p = quadPrimitive(h);
  p["attributes"]["NORMAL"] = bad;
  h.place(p);
  EXPECT_HAS(loadError(h.write(dir)), "NORMAL) holds a NaN or infinity");
}

TEST_F(Gltf, NodeCyclesAndSharedChildren) {
  Doc d;
  d.place(quadPrimitive(d));
  d.push("nodes", {{"children", {2}}});
  d.push("nodes", {{"children", {1}}});
  EXPECT_HAS(loadError(d.write(dir)), "scene.gltf: node 1 is its own ancestor (a cycle in the node hierarchy)");
  d.j["nodes"][2]["children"] = {2};
  EXPECT_HAS(loadError(d.write(dir)), "node 2 is its own child");
  d.j["nodes"][2]["children"] = {0};
  d.j["nodes"][1]["children"] = {0};
  EXPECT_HAS(loadError(d.write(dir)), "node 0 is a child of both node 1 and node 2");
  d.j["nodes"][1]["children"] = json::array();
  EXPECT_HAS(loadError(d.write(dir)), "scene 0 names node 0, a child of node 2");
}

TEST_F(Gltf, PathsStayInTheScenesDirectory) {
  fs::create_directories(dir / "scene" / "textures.png");
  writeText(dir / "outside.bin", std::string(48, '\0'));
  Doc d;
  d.place(quadPrimitive(d));
  d.j["buffers"] = json::array({{{"uri", "scene.bin"}, {"byteLength", d.bin.size()}}});
  const fs::path file = d.write(dir / "scene");
  const json good = d.j;
  const auto withBuffer = [&](const std::string& uri) {
    d.j = good;
    d.j["buffers"][0]["uri"] = uri;
    writeText(file, d.j.dump());
    return loadError(file);
  };
  EXPECT_HAS(withBuffer("../outside.bin"), "buffer 0 uri '../outside.bin' leaves the scene's directory");
  EXPECT_HAS(withBuffer("%2e%2e/outside.bin"), "leaves the scene's directory");
  EXPECT_HAS(withBuffer("sub/../../outside.bin"), "leaves the scene's directory");
  EXPECT_HAS(withBuffer("/etc/passwd"), "buffer 0 uri '/etc/passwd' is not a relative path inside the scene's directory");
  EXPECT_HAS(withBuffer("file:///etc/passwd"), "is not a relative path");
  EXPECT_HAS(withBuffer("http://example.com/x.bin"), "is not a relative path");
  EXPECT_HAS(withBuffer("textures.png"), "buffer 0 uri 'textures.png' names a directory");
  EXPECT_HAS(withBuffer("."), "names a directory (the scene's)");
  EXPECT_HAS(withBuffer("a%zz.bin"), "has a bad percent escape");
  EXPECT_HAS(withBuffer("nothing.bin"), "buffer 0 uri 'nothing.bin': no such file");
  fs::create_symlink(dir / "outside.bin", dir / "scene" / "link.bin");
  EXPECT_HAS(withBuffer("link.bin"), "buffer 0 uri 'link.bin' leads outside the scene's directory");
  // Images the same: a traversal is an error, not a missing texture.
  d.j = good;
  d.push("images", {{"uri", "../../etc/passwd"}});
  writeText(file, d.j.dump());
  EXPECT_HAS(loadError(file), "image 0 uri '../../etc/passwd' leaves the scene's directory");
  d.j["images"][0]["uri"] = "/etc/passwd";
  writeText(file, d.j.dump());
  EXPECT_HAS(loadError(file), "image 0 uri '/etc/passwd' is not a relative path");
}

uint32_t le32At(const std::vector<uint8_t>& b, size_t at) {
  uint32_t v;
  std::memcpy(&v, b.data() + at, 4);
  return v;
}

TEST_F(Gltf, GlbContainersTinygltfMishandles) {
  Doc d;
  d.place(quadPrimitive(d));
  std::vector<uint8_t> good = d.glb();
  const fs::path file = dir / "scene.glb";
  writeBytes(file, good);
  load(file);
  // A zero-length buffer with the BIN chunk there (tinygltf 2.7 throws std::out_of_range on it).
  Doc zero = d;
  zero.j["buffers"] = json::array({{{"byteLength", 0}}});
  writeBytes(file, zero.glb());
  EXPECT_HAS(loadError(file), "scene.glb: buffer 0 has byteLength 0");
  // The header's length, the chunk types and lengths.
  const auto patched = [&](size_t at, uint32_t v) {
    std::vector<uint8_t> b = good;
    std::memcpy(b.data() + at, &v, 4);
    writeBytes(file, b);
    return loadError(file);
  };
  EXPECT_HAS(patched(4, 1), "GLB version 1, expected 2");
  EXPECT_HAS(patched(8, static_cast<uint32_t>(good.size() + 4)), "the GLB header says " + std::to_string(good.size() + 4) + " bytes");
  EXPECT_HAS(patched(12, 0xfffffff0u), "JSON chunk (4294967280 bytes) does not fit");
  EXPECT_HAS(patched(16, 0x12345678u), "first chunk is not JSON");
  const size_t bin = 20 + le32At(good, 12);
  EXPECT_HAS(patched(bin, 0xfffffff0u), "BIN chunk (4294967280 bytes) runs past the end");
  EXPECT_HAS(patched(bin, 0), "BIN chunk is empty");
  EXPECT_HAS(patched(bin + 4, 0x12345678u), "second chunk is not BIN");
}

TEST_F(Gltf, EveryTruncationOfAGlbOrGltfIsAnError) {
  Doc d;
  d.place(quadPrimitive(d));
  const std::vector<uint8_t> glb = d.glb();
  const fs::path file = dir / "t.glb";
  for (size_t n = 0; n < glb.size(); ++n) {
    writeBytes(file, std::span(glb).first(n));
    SceneData s;
    std::string error;
    ASSERT_FALSE(loadGltfScene(file, {}, s, error)) << n;
    ASSERT_EQ(error.rfind(file.string() + ": ", 0), 0u) << error;
  }
  d.write(dir);
  const std::vector<uint8_t> full = fileBytes(dir / "scene.gltf");
  const std::string text(full.begin(), full.end());
  for (size_t n = 0; n < text.size(); ++n) {
    writeText(dir / "t.gltf", text.substr(0, n));
    SceneData s;
    std::string error;
    ASSERT_FALSE(loadGltfScene(dir / "t.gltf", {}, s, error)) << n;
  }
  // The .bin cut short.
  const std::vector<uint8_t> bin = fileBytes(dir / "scene.bin");
  writeBytes(dir / "scene.bin", std::span(bin).first(bin.size() - 1));
  EXPECT_HAS(loadError(dir / "scene.gltf"), "scene.gltf: buffer 0 uri 'scene.bin' is " + std::to_string(bin.size() - 1) + " bytes, its byteLength " + std::to_string(bin.size()));
}

TEST_F(Gltf, DeepNestingIsRefusedBeforeTinygltfRecursesIntoIt) {
  Doc d;
  d.place(quadPrimitive(d));
  std::string deep;
  for (int i = 0; i < 100000; ++i) deep += "[";
  for (int i = 0; i < 100000; ++i) deep += "]";
  d.j["extras"] = "PLACEHOLDER";
  std::string text = d.j.dump();
  text.replace(text.find("\"PLACEHOLDER\""), 13, deep);
  d.write(dir);
  writeText(dir / "scene.gltf", text);
  EXPECT_HAS(loadError(dir / "scene.gltf"), "scene.gltf: JSON nested deeper than 64 levels");
  // Brackets inside strings do not count.
  d.j["extras"] = std::string(1000, '[');
  d.write(dir);
  load(dir / "scene.gltf");
}

TEST_F(Gltf, ImageBufferViewsPastTheirBuffer) {
  Doc d;
  d.place(quadPrimitive(d));
  d.push("images", {{"bufferView", d.push("bufferViews", {{"buffer", 0}, {"byteOffset", 0}, {"byteLength", 100000000}})}, {"mimeType", "image/png"}});
  writeBytes(dir / "scene.glb", d.glb());
  EXPECT_HAS(loadError(dir / "scene.glb"), "scene.glb: bufferView 4 (of image 0) reads past the end of buffer 0");
  d.j["images"][0]["bufferView"] = 99;
  writeBytes(dir / "scene.glb", d.glb());
  EXPECT_HAS(loadError(dir / "scene.glb"), "image 0 names bufferView 99, which does not exist");
}

TEST_F(Gltf, OtherFileLevelErrors) {
  EXPECT_HAS(loadError(dir / "none.gltf"), "none.gltf: ");
  writeText(dir / "x.gltf", "{\"asset\": {\"version\": \"2.0\"}, ");
  EXPECT_HAS(loadError(dir / "x.gltf"), "x.gltf: not valid JSON");
  writeText(dir / "x.gltf", "[1, 2]");
  EXPECT_HAS(loadError(dir / "x.gltf"), "x.gltf: the JSON is not an object");
  writeText(dir / "x.gltf", R"({"asset": {"version": "2.0"}})");
  EXPECT_HAS(loadError(dir / "x.gltf"), "x.gltf: the scene places no meshes");
  Doc d;
  d.place({{"attributes", {{"POSITION", d.positions(kQuad)}}}, {"mode", 1}});
  EXPECT_HAS(loadError(d.write(dir)), "the scene has no triangles to draw");
  GltfLoadOptions small;
  small.maxFileBytes = 10;
  SceneData s;
  std::string error;
  EXPECT_FALSE(loadGltfScene(dir / "scene.gltf", small, s, error));
  EXPECT_HAS(error, "bytes, over the limit of 10");
}

// ---- the museum ----------------------------------------------------------------------------------

#ifdef EDELWEISS_ASSET_DIR
TEST(Museum, LoadsFromEwmeshAndFromTheGltfBuffersAlike) {
  const fs::path assets = EDELWEISS_ASSET_DIR, file = assets / "museum.gltf";
  uint64_t files = fs::file_size(file);
  for (const auto& entry : fs::directory_iterator(assets))
    if (entry.path().extension() == ".dds" || entry.path().extension() == ".ewmesh") files += entry.file_size();
  const uint64_t before = bytesRead();
  const SceneData a = load(file, MeshSource::Ewmesh);
  const uint64_t between = bytesRead();
  const SceneData b = load(file, MeshSource::GltfBuffers);
  // The Ewmesh load reads the scene, the DDS and .ewmesh files once each and not museum.bin.
  EXPECT_LE(between - before, files + 65536);
  EXPECT_GE(bytesRead() - between, fs::file_size(assets / "museum.bin"));
  for (const SceneData* s : {&a, &b}) {
    EXPECT_TRUE(s->warnings.empty()) << s->warnings.at(0);
    EXPECT_EQ(s->instances.size(), 14u);
    EXPECT_EQ(s->meshes.size(), 5u);
    ASSERT_EQ(s->lights.size(), 1u);
    EXPECT_EQ(s->lights[0].position, glm::vec3(0, 4.5f, 0));
    EXPECT_EQ(s->lights[0].attenuation, glm::vec3(0.01f, 0, 1));  // as assets/scene.json says
    EXPECT_EQ(s->lights[0].intensity, 50.0f);
    EXPECT_EQ(s->ambient, glm::vec3(0.07f, 0.065f, 0.06f));
    for (const MeshGroupData& g : s->meshes) EXPECT_EQ(g.roomShell, g.name == "room") << g.name;
    EXPECT_EQ(s->lights[0].color, glm::vec3(1.0f, 0.93f, 0.82f));
    EXPECT_EQ(s->bounds.min, glm::vec3(-10, 0, -7));
    EXPECT_EQ(s->bounds.max, glm::vec3(10, 6, 7));
    ASSERT_EQ(s->materials.size(), 7u);
    for (const MaterialData& m : s->materials) {
      const bool room = m.name == "floor" || m.name == "walls" || m.name == "ceiling";
      ASSERT_GE(m.albedoImage, 0) << m.name;
      ASSERT_GE(m.normalImage, 0) << m.name;
      ASSERT_GE(m.specularImage, 0) << m.name;
      EXPECT_EQ(m.heightImage >= 0, room) << m.name;
      EXPECT_EQ(m.parallaxDepth > 0, room) << m.name;
      EXPECT_TRUE(m.normalIsDxt5nm) << m.name;
      // The maps hold intensity / the bake's scale: the recipes' metals, gold and bronze, peak above 1.
      EXPECT_EQ(m.specular, m.name == "anubis" ? 8.1f : m.name == "dragon" ? 6.3f : 1.0f) << m.name;
      const ImageData& albedo = s->images[static_cast<size_t>(m.albedoImage)];
      EXPECT_TRUE(albedo.srgb);
      ASSERT_TRUE(albedo.dds) << m.name;
      EXPECT_EQ(albedo.path.filename(), m.name + "_albedo.dds");
      EXPECT_EQ(s->images[static_cast<size_t>(m.normalImage)].path.filename(), m.name + "_normal.dds");
      EXPECT_FALSE(s->images[static_cast<size_t>(m.specularImage)].srgb);
    }
    EXPECT_EQ(s->images.size(), 7u * 3 + 3);
  }
  std::map<std::string, int> placed;
  for (const InstanceData& i : a.instances) ++placed[a.meshes[static_cast<size_t>(i.mesh)].name];
  EXPECT_EQ(placed, (std::map<std::string, int>{{"room", 1}, {"raptor", 1}, {"pedestal", 6}, {"anubis", 4}, {"dragon", 2}}));
  // The same meshes, vertex for vertex (the baker normalises normals and tangents it writes
  // to the glTF, so those agree to rounding), in the same places.
  ASSERT_EQ(a.meshes.size(), b.meshes.size());
  for (size_t m = 0; m < a.meshes.size(); ++m) {
    ASSERT_EQ(a.meshes[m].name, b.meshes[m].name);
    ASSERT_EQ(a.meshes[m].primitives.size(), b.meshes[m].primitives.size());
    for (size_t p = 0; p < a.meshes[m].primitives.size(); ++p) {
      const PrimitiveData &pa = a.meshes[m].primitives[p], &pb = b.meshes[m].primitives[p];
      EXPECT_EQ(pa.name, pb.name);
      EXPECT_TRUE(std::ranges::equal(pa.view().indices, pb.mesh.indices)) << pa.name;
      ASSERT_EQ(pa.view().vertices.size(), pb.mesh.vertices.size()) << pa.name;
      for (size_t v = 0; v < pb.mesh.vertices.size(); ++v) {
        const Vertex &va = pa.view().vertices[v], &vb = pb.mesh.vertices[v];
        ASSERT_EQ(va.position, vb.position) << pa.name << " " << v;
        ASSERT_EQ(va.uv, vb.uv) << pa.name << " " << v;
        ASSERT_LT(glm::distance(va.normal, vb.normal), 1e-6f) << pa.name << " " << v;
        ASSERT_LT(glm::distance(va.tangent, vb.tangent), 1e-6f) << pa.name << " " << v;
      }
      EXPECT_NEAR(pa.bounds.radius, pb.bounds.radius, 1e-5f);
      EXPECT_FALSE(pb.animated()) << "glTF buffers carry no keyframes";
      if (pa.name.rfind("raptor", 0) == 0) {
        MeshFile raptor;
        std::string error;
        ASSERT_TRUE(loadMeshFile(fs::path(EDELWEISS_ASSET_DIR) / "raptor.ewmesh", raptor, error)) << error;
        EXPECT_EQ(pa.ewmesh.keyCount(), raptor.keyframes.size());
        // The .ewmesh's box holds every pose, the glTF's the base one.
        EXPECT_TRUE(glm::all(glm::lessThanEqual(pa.box.min, pb.box.min)) && glm::all(glm::greaterThanEqual(pa.box.max, pb.box.max)));
      } else {
        EXPECT_FALSE(pa.animated()) << pa.name;
        EXPECT_EQ(pa.box.min, pb.box.min);
        EXPECT_EQ(pa.box.max, pb.box.max);
      }
    }
  }
  for (size_t i = 0; i < a.instances.size(); ++i) EXPECT_EQ(a.instances[i].world, b.instances[i].world);
}
#endif

}  // namespace
}  // namespace ew
