// The baker's pieces on small inputs: recipes, surface nets, PLY, the atlas, the normal-map bake
// against an independent ground truth, and the compressed textures.
#include <gtest/gtest.h>

#include <map>
#include <random>

#include "atlas.hpp"
#include "bake_maps.hpp"
#include "ply.hpp"
#include "reduce.hpp"
#include "surface_nets.hpp"
#include "textures.hpp"

namespace ew::bake {
namespace {

const char* kBumpySphere = R"({
  "name": "bumpy", "cell": 0.01,
  "materials": { "stone": { "albedo": [0.5, 0.4, 0.3], "specular": 0.5 } },
  "parts": [ { "shape": "sphere", "center": [0, 0.5, 0], "radius": 0.4 } ],
  "detail": [ { "type": "folds", "size": 0.08, "depth": 0.01, "axis": [0, 1, 0] } ] })";

std::string sculptError(const std::string& json) {
  try {
    parseSculpt(json, "t.json");
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(Sculpt, ErrorsNameTheFileAndField) {
  EXPECT_NE(sculptError("{").find("t.json: not valid JSON"), std::string::npos);
  EXPECT_EQ(sculptError(R"({"parts": []})"), "t.json.parts: expected a non-empty list");
  EXPECT_EQ(sculptError(R"({"parts": [{"shape": "blob"}]})"), "t.json.parts[0].shape: 'blob' is not sphere, ellipsoid, cone, box or torus");
  EXPECT_EQ(sculptError(R"({"parts": [{"shape": "sphere", "center": [0, 0], "radius": 1}]})"), "t.json.parts[0].center: expected [x, y, z]");
  EXPECT_EQ(sculptError(R"({"parts": [{"shape": "sphere", "center": [0, 0, 0], "radius": 1, "material": "gold"}]})"),
            "t.json.parts[0].material: unknown material 'gold'");
  EXPECT_EQ(sculptError(R"({"cell": 5, "parts": [{"shape": "sphere", "center": [0, 0, 0], "radius": 1}]})"),
            "t.json.cell: must be 0.0005 to 0.1 metres");
}

TEST(Sculpt, DistancesOfPrimitivesAndMirroring) {
  const Sculpt s = parseSculpt(R"({"parts": [
      {"shape": "sphere", "center": [0.5, 0, 0], "radius": 0.25, "mirror": true},
      {"shape": "box", "center": [0, 2, 0], "size": [1, 1, 1]}]})", "t.json");
  ASSERT_EQ(s.parts.size(), 3u);
  EXPECT_NEAR(evaluate(s, {0.5f, 0, 0}).distance, -0.25f, 1e-6f);
  EXPECT_NEAR(evaluate(s, {-0.5f, 0, 0}).distance, -0.25f, 1e-6f);
  EXPECT_NEAR(evaluate(s, {0, 0, 0}).distance, 0.25f, 1e-6f);
  EXPECT_NEAR(evaluate(s, {0, 2, 1}).distance, 0.5f, 1e-6f);
}

// Every edge of a closed surface belongs to exactly two triangles, once in each direction.
void expectClosedAndOutward(const MeshData& m, glm::vec3 centre) {
  std::map<std::pair<uint32_t, uint32_t>, int> directed;
  for (size_t t = 0; t < m.indices.size(); t += 3)
    for (int k = 0; k < 3; ++k) ++directed[{m.indices[t + static_cast<size_t>(k)], m.indices[t + static_cast<size_t>((k + 1) % 3)]}];
  for (const auto& [e, n] : directed) {
    ASSERT_EQ(n, 1) << "edge used twice in one direction";
    ASSERT_EQ(directed.count({e.second, e.first}), 1u) << "open edge";
  }
  size_t outward = 0;
  for (size_t t = 0; t < m.indices.size(); t += 3) {
    const glm::vec3 a = m.vertices[m.indices[t]].position, b = m.vertices[m.indices[t + 1]].position, c = m.vertices[m.indices[t + 2]].position;
    outward += glm::dot(glm::cross(b - a, c - a), (a + b + c) / 3.0f - centre) > 0.0f;
  }
  EXPECT_EQ(outward, m.indices.size() / 3) << "every face should point away from the centre";
}

TEST(SurfaceNets, MeshesASphereClosedOnTheSurface) {
  const Sculpt s = parseSculpt(R"({"cell": 0.02, "parts": [{"shape": "sphere", "center": [0, 0.5, 0], "radius": 0.4}]})", "t.json");
  for (int threads : {1, 2}) {
    const DetailedMesh d = meshSculpt(s, threads);
    ASSERT_GT(d.mesh.indices.size(), 3000u);
    expectClosedAndOutward(d.mesh, {0, 0.5f, 0});
    for (const Vertex& v : d.mesh.vertices) {
      ASSERT_NEAR(glm::distance(v.position, glm::vec3(0, 0.5f, 0)), 0.4f, 1e-3f) << "projected onto the surface";
      ASSERT_GT(glm::dot(v.normal, glm::normalize(v.position - glm::vec3(0, 0.5f, 0))), 0.999f);
    }
  }
  EXPECT_EQ(meshSculpt(s, 1).mesh.indices, meshSculpt(s, 2).mesh.indices) << "deterministic whatever the threads";
}

TEST(Ply, ReadsAsciiAndBinaryAndRejectsDamage) {
  const std::string ascii = "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
                            "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
                            "0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n";
  const PlyMesh a = parsePly(ascii, "a.ply");
  EXPECT_EQ(a.positions.size(), 4u);
  EXPECT_EQ(a.indices, (std::vector<uint32_t>{0, 1, 2, 0, 2, 3}));  // the quad as a fan

  std::string bin = "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                    "property float z\nproperty uchar red\nelement face 1\nproperty list uchar uint vertex_indices\nend_header\n";
  const size_t header = bin.size();
  for (int v = 0; v < 3; ++v) {
    const float p[3] = {static_cast<float>(v), static_cast<float>(v * v), 0.5f};
    bin.append(reinterpret_cast<const char*>(p), 12);
    bin.push_back('\x7f');
  }
  bin.push_back('\x03');
  for (uint32_t i : {0u, 1u, 2u}) bin.append(reinterpret_cast<const char*>(&i), 4);
  const PlyMesh b = parsePly(bin, "b.ply");
  EXPECT_EQ(b.positions[2], glm::vec3(2, 4, 0.5f));
  EXPECT_EQ(b.indices, (std::vector<uint32_t>{0, 1, 2}));
  for (size_t n = header; n < bin.size(); ++n) {
    try {
      parsePly(bin.substr(0, n), "b.ply");
      ADD_FAILURE() << "truncated at " << n << " was accepted";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("b.ply: "), std::string::npos);
    }
  }
  std::string bad = bin;
  const uint32_t far = 7;
  bad.replace(bad.size() - 4, 4, reinterpret_cast<const char*>(&far), 4);
  EXPECT_THROW(parsePly(bad, "b.ply"), std::runtime_error);
  EXPECT_THROW(parsePly("ply\nformat binary_big_endian 1.0\nend_header\n", "c.ply"), std::runtime_error);
}

struct Baked {
  Sculpt sculpt;
  DetailedMesh detailed;
  Atlas atlas;
  BakedMaps maps;
  float reach = 0;
};

const Baked& bumpyBake() {
  static const Baked b = [] {
    Baked x;
    x.sculpt = parseSculpt(kBumpySphere, "bumpy.json");
    x.detailed = meshSculpt(x.sculpt, 2);
    const Reduction r = reduceMesh(x.detailed.mesh, 1500);
    x.atlas = buildAtlas(r.mesh, 256, 4);
    x.reach = 0.04f;
    const DetailSource src{&x.detailed.mesh, &x.detailed.materials, &x.sculpt.materials};
    x.maps = bakeMaps(x.atlas.mesh, src, 256, x.reach, 2);
    return x;
  }();
  return b;
}

TEST(Atlas, HasNoOverlapsAndKeepsItsGutters) {
  const Baked& b = bumpyBake();
  const AtlasCheck c = checkAtlas(b.atlas, 256, 4);
  EXPECT_EQ(c.overlappingTexels, 0u);
  EXPECT_EQ(c.gutterViolations, 0u);
  EXPECT_GT(c.utilisation, 0.2f);
  for (const Vertex& v : b.atlas.mesh.vertices) {
    ASSERT_GE(v.uv.x, 0.0f);
    ASSERT_LE(v.uv.x, 1.0f);
    ASSERT_GE(v.uv.y, 0.0f);
    ASSERT_LE(v.uv.y, 1.0f);
  }
  EXPECT_EQ(b.atlas.mesh.indices.size(), b.atlas.chartOfTriangle.size() * 3);
}

// Ground truth without the detailed mesh: sphere-trace the recipe's own distance function along
// the bake's ray and take its gradient there. The map, decoded from DXT5_NM and taken through
// the reduced mesh's tangent frame, must agree within the stated angles; without the map the
// reduced normal must be clearly worse.
TEST(NormalBake, DecodedMapMatchesTheSculptedSurface) {
  const Baked& b = bumpyBake();
  const int size = b.maps.size;
  const DdsImage dds = compressNormalMap(b.maps.normal, size, 2);
  const std::vector<uint8_t> texels = decompressLevel(dds, 0);
  const MeshData& low = b.atlas.mesh;
  std::mt19937 rng(1);
  double sumMap = 0, sumPlain = 0;
  int n = 0, within = 0;
  for (uint32_t t = 0; t < low.indices.size() / 3; t += 7) {
    const Vertex &va = low.vertices[low.indices[t * 3]], &vb = low.vertices[low.indices[t * 3 + 1]], &vc = low.vertices[low.indices[t * 3 + 2]];
    std::uniform_real_distribution<float> u(0.2f, 0.6f);
    glm::vec3 w(u(rng), u(rng), 0);
    w.z = 1 - w.x - w.y;
    if (w.z < 0.1f) continue;
    const glm::vec2 uv = va.uv * w.x + vb.uv * w.y + vc.uv * w.z;
    const glm::ivec2 px(uv * static_cast<float>(size));
    // Use the texel centre's own barycentrics, so map and truth describe the same point.
    const glm::vec2 centre = (glm::vec2(px) + 0.5f) / static_cast<float>(size);
    const glm::vec2 e1 = vb.uv - va.uv, e2 = vc.uv - va.uv, d = centre - va.uv;
    const float det = e1.x * e2.y - e2.x * e1.y;
    const float wb = (d.x * e2.y - e2.x * d.y) / det, wc = (e1.x * d.y - d.x * e1.y) / det;
    w = glm::vec3(1 - wb - wc, wb, wc);
    if (glm::any(glm::lessThan(w, glm::vec3(0.05f)))) continue;
    const glm::vec3 P = va.position * w.x + vb.position * w.y + vc.position * w.z;
    const glm::vec3 N = glm::normalize(va.normal * w.x + vb.normal * w.y + vc.normal * w.z);
    const glm::vec4 T4 = va.tangent * w.x + vb.tangent * w.y + vc.tangent * w.z;
    // Sphere tracing from the cage inwards.
    glm::vec3 p = P + N * b.reach;
    for (int i = 0; i < 200; ++i) p -= N * evaluate(b.sculpt, p).distance;
    const glm::vec3 truth = glm::normalize(gradient(b.sculpt, p, nullptr, 1e-4f));
    const glm::vec3 ts = decodeNormal(&texels[(static_cast<size_t>(px.y) * static_cast<size_t>(size) + static_cast<size_t>(px.x)) * 4]);
    const glm::vec3 T = glm::normalize(glm::vec3(T4) - N * glm::dot(N, glm::vec3(T4)));
    const glm::vec3 B = (T4.w < 0 ? -1.0f : 1.0f) * glm::cross(N, T);
    const glm::vec3 mapped = glm::normalize(T * ts.x + B * ts.y + N * ts.z);
    const double aMap = glm::degrees(std::acos(std::clamp(glm::dot(mapped, truth), -1.0f, 1.0f)));
    sumMap += aMap;
    sumPlain += glm::degrees(std::acos(std::clamp(glm::dot(N, truth), -1.0f, 1.0f)));
    within += aMap < 6.0;
    ++n;
  }
  ASSERT_GT(n, 50);
  EXPECT_LT(sumMap / n, 3.0) << "mean angle with the map";
  EXPECT_GT(static_cast<double>(within) / n, 0.95) << "texels within 6 degrees";
  EXPECT_GT(sumPlain / n, 2.0 * sumMap / n) << "the map should be clearly closer than the plain normal";
  EXPECT_EQ(b.maps.missed, 0u);
}

TEST(Textures, FullMipChainsThatRoundTrip) {
  const Baked& b = bumpyBake();
  for (const DdsImage& img : {compressNormalMap(b.maps.normal, 256, 2), compressColour(b.maps.albedo, 256, true, 1),
                              compressGrey(b.maps.specular, 256, 2)}) {
    EXPECT_EQ(img.levels, 9);
    EXPECT_EQ(img.data.size(), levelOffset(img, 9));
    DdsImage back;
    std::string error;
    ASSERT_TRUE(decodeDds(encodeDds(img), "t.dds", back, error)) << error;
    EXPECT_EQ(back.data, img.data);
    EXPECT_EQ(back.normalMap, img.format == BlockFormat::Dxt5);
  }
  EXPECT_EQ(compressGrey(b.maps.specular, 256, 1).data, compressGrey(b.maps.specular, 256, 2).data) << "independent of threads";
  // A flat normal survives DXT5_NM nearly exactly.
  const std::vector<glm::vec3> flat(16 * 16, glm::vec3(0, 0, 1));
  const auto px = decompressLevel(compressNormalMap(flat, 16, 1), 0);
  EXPECT_GT(decodeNormal(px.data()).z, 0.9999f);
}

}  // namespace
}  // namespace ew::bake

#ifdef EDELWEISS_SOURCE_DIR
#include "materials.hpp"

namespace ew::bake {
namespace {

// The square repeats without a seam: the step across the wrap is no larger than the steps
// inside; the joints sit below the faces; normals tilt only where the height changes.
TEST(RoomMaterials, TileSeamlesslyWithJointsBelowTheFaces) {
  for (const char* name : {"floor", "walls", "ceiling"}) {
    const SurfaceMaps m = makeSurface(std::string(EDELWEISS_SOURCE_DIR) + "/assets/materials/" + name + ".json");
    const int n = m.size;
    const auto h = [&](int x, int y) { return m.height[static_cast<size_t>(y) * static_cast<size_t>(n) + static_cast<size_t>(x)]; };
    float inside = 0, across = 0;
    for (int y = 0; y < n; ++y) {
      for (int x = 0; x + 1 < n; ++x) inside = std::max(inside, std::abs(h(x + 1, y) - h(x, y)));
      across = std::max(across, std::abs(h(0, y) - h(n - 1, y)));
    }
    EXPECT_LE(across, inside + 1e-6f) << name << ": a seam where the square wraps";
    float lo = 1, hi = 0;
    for (float v : m.height) lo = std::min(lo, v), hi = std::max(hi, v);
    EXPECT_GE(lo, 0.0f);
    EXPECT_LE(hi, 1.0f);
    for (const glm::vec3& v : m.normal) ASSERT_NEAR(glm::length(v), 1.0f, 1e-4f);
    if (std::string(name) != "ceiling") {
      EXPECT_LT(h(0, 0), 0.2f) << name << ": the corner of the square is a joint";
      EXPECT_GT(h(n / 4, n / 8 + 1), 0.5f) << name << ": inside a tile";
    }
  }
}

}  // namespace
}  // namespace ew::bake
#endif

#ifdef EDELWEISS_ASSET_DIR
#include <filesystem>

#include "mesh_format.hpp"

namespace ew::bake {
namespace {

// What the build baked loads back through the renderer's own loaders.
TEST(BakedAssets, LoadWithTheRuntimeLoaders) {
  const std::filesystem::path dir = EDELWEISS_ASSET_DIR;
  for (const char* name : {"raptor", "anubis", "pedestal", "dragon"}) {
    MeshFile mesh;
    std::string error;
    ASSERT_TRUE(loadMeshFile(dir / (std::string(name) + ".ewmesh"), mesh, error)) << error;
    EXPECT_GT(mesh.mesh.indices.size() / 3, 10000u) << name;
    EXPECT_LE(mesh.mesh.indices.size() / 3, 50000u) << name;
    for (const Vertex& v : mesh.mesh.vertices) ASSERT_TRUE(v.uv.x >= 0 && v.uv.x <= 1 && v.uv.y >= 0 && v.uv.y <= 1) << name;
    for (const char* map : {"_normal.dds", "_albedo.dds", "_specular.dds"}) {
      DdsImage img;
      ASSERT_TRUE(loadDdsFile(dir / (std::string(name) + map), img, error)) << error;
      EXPECT_EQ(img.levels, fullMipCount(img.width, img.height)) << name << map;
      EXPECT_EQ(img.normalMap, std::string(map) == "_normal.dds");
    }
  }
  for (const char* name : {"floor", "walls", "ceiling"})
    for (const char* map : {"_albedo.dds", "_normal.dds", "_height.dds", "_specular.dds"}) {
      DdsImage img;
      std::string error;
      ASSERT_TRUE(loadDdsFile(dir / (std::string(name) + map), img, error)) << error;
      EXPECT_EQ(img.width, 1024);
      EXPECT_EQ(img.levels, 11);
    }
}

}  // namespace
}  // namespace ew::bake
#endif
