// edelweiss-bake: makes the museum's assets from what assets/ describes.
//   edelweiss-bake model assets/models/raptor.json --out DIR [--cache DIR]
// sculpts (or reads the PLY of) the detailed mesh, reduces it, lays out its atlas, bakes the
// normal, albedo and specular maps from the detailed surface, poses the keyframes its
// "animation" section describes (src/bake/poses.hpp), and writes NAME.ewmesh,
// NAME_normal.dds, NAME_albedo.dds, NAME_specular.dds, NAME.bake.json (the figures),
// NAME_fidelity.png (the fidelity views, src/bake/fidelity.hpp) and NAME_atlas.png (the charts
// over the normal map, src/bake/atlas.hpp);
//   edelweiss-bake material assets/materials/floor.json --out DIR
// makes a room material's albedo, normal, height and specular maps (src/bake/materials.hpp);
//   edelweiss-bake scene assets/scene.json --models DIR --out DIR/museum.gltf
// writes the glTF scene that places them, with its two .bin files beside it.
#include <CLI/CLI.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <optional>
#include <thread>

#include "atlas.hpp"
#include "bake_maps.hpp"
#include "fidelity.hpp"
#include "json_file.hpp"
#include "materials.hpp"
#include "file_io.hpp"
#include "image_io.hpp"
#include "mesh_format.hpp"
#include "ply.hpp"
#include "poses.hpp"
#include "reduce.hpp"
#include "scene_gltf.hpp"
#include "surface_nets.hpp"
#include "textures.hpp"

namespace {

using Clock = std::chrono::steady_clock;
constexpr int kFidelityPixels = 256;  // per side of each fidelity view
constexpr int kGutter = 4;            // no texel within 4 of two charts: 8 texels between them, clean to mip level 3
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

void writeOut(const std::filesystem::path& dir, const std::string& file, const std::vector<uint8_t>& bytes) {
  std::string error;
  if (!ew::writeFileAtomic(dir / file, bytes, error)) throw std::runtime_error(error);
}

nlohmann::json spreadFigures(const ew::bake::Spread& s) {
  return {{"pixels", s.count}, {"mean", s.mean}, {"median", s.median}, {"p95", s.p95}, {"max", s.max}};
}

nlohmann::json viewFigures(const ew::bake::ViewFidelity& v) {
  return {{"direction", {v.direction.x, v.direction.y, v.direction.z}},
          {"degreesWithMap", spreadFigures(v.withMap)},
          {"degreesWithoutMap", spreadFigures(v.withoutMap)},
          {"onlyDetailed", v.onlyDetailed},
          {"onlyReduced", v.onlyReduced}};
}

struct Detailed {
  ew::MeshData mesh;
  std::vector<int> materials;
  std::vector<ew::bake::Material> table;
};

// A PLY scan, scaled to `length` metres along its longest horizontal extent, turned about y,
// centred over the origin with its lowest point on y = 0.
Detailed loadScan(const std::filesystem::path& path, const nlohmann::json& m) {
  const ew::bake::PlyMesh ply = ew::bake::loadPly(path);
  Detailed d;
  glm::vec3 lo(1e30f), hi(-1e30f);
  for (const glm::vec3& p : ply.positions) lo = glm::min(lo, p), hi = glm::max(hi, p);
  const float length = m.value("length", 1.0f);
  const float scale = length / std::max(hi.x - lo.x, hi.z - lo.z);
  const glm::mat4 turn = glm::rotate(glm::mat4(1.0f), glm::radians(m.value("rotateY", 0.0f)), glm::vec3(0, 1, 0));
  const glm::vec3 centre((lo.x + hi.x) * 0.5f, lo.y, (lo.z + hi.z) * 0.5f);
  for (const glm::vec3& p : ply.positions)
    d.mesh.vertices.push_back({glm::vec3(turn * glm::vec4((p - centre) * scale, 1.0f)), glm::vec3(0), glm::vec4(0), glm::vec2(0)});
  d.mesh.indices = ply.indices;
  ew::bake::computeSmoothNormals(d.mesh);
  const auto& mat = m.value("material", nlohmann::json::object());
  const auto albedo = mat.value("albedo", std::vector<float>{0.5f, 0.5f, 0.5f});
  if (albedo.size() != 3) throw std::runtime_error("material.albedo: expected [r, g, b]");
  d.table.push_back({"scan", {albedo[0], albedo[1], albedo[2]}, mat.value("specular", 0.5f), mat.value("shininess", 32.0f)});
  return d;
}

// The detailed mesh the manifest names (a sculpt, or a PLY scan from the cache), and its
// animation, read before the long steps so a bad one fails fast.
Detailed loadDetailed(const nlohmann::json& m, const std::filesystem::path& manifest, const std::filesystem::path& cache, int threads,
                      std::optional<ew::bake::Animation>& animation) {
  const auto readAnimation = [&](const ew::bake::Sculpt* s) {
    if (m.contains("animation")) animation = ew::bake::parseAnimation(m["animation"], manifest.string() + ".animation", s);
  };
  if (m.contains("sculpt")) {
    const ew::bake::Sculpt s = ew::bake::loadSculpt(manifest.parent_path() / m["sculpt"].get<std::string>());
    readAnimation(&s);
    ew::bake::DetailedMesh dm = ew::bake::meshSculpt(s, threads);
    return {std::move(dm.mesh), std::move(dm.materials), s.materials};
  }
  if (m.contains("ply")) {
    const std::filesystem::path ply = cache / m["ply"].get<std::string>();
    if (!std::filesystem::exists(ply))
      throw std::runtime_error(ply.string() + " is missing: the build fetches it with `npm pack`; without network, "
                               "configure with -DEDELWEISS_DRAGON_PLY=/path/to/dragon_vrip.ply(.gz)");
    readAnimation(nullptr);
    return loadScan(ply, m);
  }
  throw std::runtime_error(manifest.string() + ": names neither a sculpt nor a ply");
}

// Everything one model's bake makes and measures, for its files and its figures.
struct ModelBake {
  std::string name;
  int texture = 0;
  Detailed detailed;
  float reductionError = 0.0f, reach = 0.0f, specularScale = 1.0f, largestMovement = 0.0f;
  ew::bake::Atlas atlas;  // its mesh moves into `low` once the maps are baked
  ew::bake::AtlasCheck check;
  ew::bake::BakedMaps maps;
  size_t mirrored = 0;  // in the whole level 0, gutters included
  ew::bake::Fidelity fidelity;
  ew::MeshFile low;
  double detailSeconds = 0, reduceSeconds = 0, atlasSeconds = 0, bakeSeconds = 0, compressSeconds = 0, fidelitySeconds = 0;
};

// The reduced mesh, its atlas and its poses (a pose that folds the surface stops the bake here,
// before any file is written); the keyframes go into b.low.
void reduceAndLayOut(ModelBake& b, const nlohmann::json& m, const std::filesystem::path& manifest,
                     const std::optional<ew::bake::Animation>& animation) {
  auto t = Clock::now();
  const ew::bake::Reduction r = ew::bake::reduceMesh(b.detailed.mesh, m.value("triangles", 50000u));
  b.reduceSeconds = since(t);
  b.reductionError = r.relativeError;
  glm::vec3 lo(1e30f), hi(-1e30f);
  for (const ew::Vertex& v : b.detailed.mesh.vertices) lo = glm::min(lo, v.position), hi = glm::max(hi, v.position);
  const float extent = glm::length(hi - lo);
  b.reach = std::max(4.0f * r.relativeError * extent, 0.01f * extent);  // how far round the reduced surface the bake looks
  t = Clock::now();
  b.atlas = ew::bake::buildAtlas(r.mesh, b.texture, kGutter);
  b.check = ew::bake::checkAtlas(b.atlas, b.texture, kGutter);
  b.atlasSeconds = since(t);
  if (!animation) return;
  b.low.keyframes = ew::bake::poseKeyframes(*animation, b.atlas.mesh, manifest.string() + ".animation");
  for (const ew::Keyframe& k : b.low.keyframes)
    for (size_t v = 0; v < k.vertices.size(); ++v)
      b.largestMovement = std::max(b.largestMovement, glm::distance(k.vertices[v].position, b.atlas.mesh.vertices[v].position));
}

// The maps, compressed and written, and the fidelity views of the normal map.
void bakeAndWriteMaps(ModelBake& b, const std::filesystem::path& outDir, int threads) {
  auto t = Clock::now();
  const Detailed& d = b.detailed;
  const ew::bake::DetailSource src{&d.mesh, d.materials.empty() ? nullptr : &d.materials, &d.table};
  b.maps = ew::bake::bakeMaps(b.atlas.mesh, src, b.texture, b.reach, threads);
  b.bakeSeconds = since(t);
  // The map holds intensity / specularScale; the scene writes the scale into the material.
  std::vector<float> specular = b.maps.specular;
  for (float& s : specular) s /= b.specularScale;
  t = Clock::now();
  const ew::DdsImage normalMap = ew::bake::compressNormalMap(b.maps.normal, b.texture, threads, &b.mirrored);
  writeOut(outDir, b.name + "_normal.dds", ew::encodeDds(normalMap));
  writeOut(outDir, b.name + "_albedo.dds", ew::encodeDds(ew::bake::compressColour(b.maps.albedo, b.texture, true, threads)));
  writeOut(outDir, b.name + "_specular.dds", ew::encodeDds(ew::bake::compressGrey(specular, b.texture, threads)));
  b.compressSeconds = since(t);
  std::string error;
  const std::vector<uint8_t> level0 = ew::bake::decompressLevel(normalMap, 0);
  if (!ew::writeImage(outDir / (b.name + "_atlas.png"), ew::Image8{b.texture / 2, b.texture / 2, ew::bake::atlasPicture(b.atlas, level0, b.texture)}, error))
    throw std::runtime_error(error);
  t = Clock::now();
  b.fidelity = ew::bake::measureFidelity(d.mesh, b.atlas.mesh, normalMap, kFidelityPixels, threads);
  b.fidelitySeconds = since(t);
  if (!ew::writeImage(outDir / (b.name + "_fidelity.png"), ew::Image8{b.fidelity.width, b.fidelity.height, b.fidelity.rgba}, error))
    throw std::runtime_error(error);
}

// The reduced mesh as the renderer loads it: drawn in vertex-cache order (last, once nothing
// needs the atlas' per-triangle charts any more), inside a sphere that holds every pose.
void writeMesh(ModelBake& b, const std::filesystem::path& outDir) {
  b.low.mesh = std::move(b.atlas.mesh);
  ew::bake::optimizeVertexCache(b.low.mesh);
  std::vector<ew::Vertex> all = b.low.mesh.vertices;
  for (const ew::Keyframe& k : b.low.keyframes)  // a blend of two keys lies between them, so inside the sphere too
    for (const ew::KeyVertex& v : k.vertices) all.push_back({v.position, {}, {}, {}});
  b.low.bounds = ew::computeBoundingSphere(all);
  writeOut(outDir, b.name + ".ewmesh", ew::encodeMesh(b.low));
  // The file as written, checked in full: the renderer's load checks its structure, hash and
  // indices only, the per-vertex content (unit frames, finite floats, the bounds) is checked here.
  if (const ew::MeshCheck c = ew::checkMeshFile(outDir / (b.name + ".ewmesh")); !c.ok) {
    std::filesystem::remove(outDir / (b.name + ".ewmesh"));
    throw std::runtime_error(c.line);
  }
}

nlohmann::json atlasFigures(const ModelBake& b) {
  return {{"texelsPerMetre", b.atlas.texelsPerMetre},
          {"stretchMin", b.atlas.minStretch},
          {"stretchMax", b.atlas.maxStretch},
          {"stretchMeasure", "texel area / (surface area * texelsPerMetre^2), over the triangles covering a texel or more"},
          {"smallChartTexelShare", b.check.smallChartShare},
          {"smallChart", "covering fewer than 256 texels (a 16x16 square)"}};
}

nlohmann::json figuresOf(const ModelBake& b) {
  const Detailed& d = b.detailed;
  nlohmann::json views = nlohmann::json::array();
  for (const ew::bake::ViewFidelity& v : b.fidelity.views) views.push_back(viewFigures(v));
  nlohmann::json overall = viewFigures(b.fidelity.overall);
  overall.erase("direction");
  // One exponent for the whole model (the G-buffer's shininess comes from the material, the
  // intensity from the specular map): the mean of its materials', weighted by detailed vertices.
  double shininess = 0.0;
  for (size_t v = 0; v < d.mesh.vertices.size(); ++v) shininess += d.table[d.materials.empty() ? 0 : static_cast<size_t>(d.materials[v])].shininess;
  shininess /= static_cast<double>(std::max<size_t>(d.mesh.vertices.size(), 1));
  const ew::bake::BakedMaps& maps = b.maps;
  nlohmann::json figures = {
      {"name", b.name}, {"detailedTriangles", d.mesh.indices.size() / 3}, {"reducedTriangles", b.low.mesh.indices.size() / 3},
      {"reductionError", b.reductionError}, {"charts", b.atlas.charts}, {"chartsGrown", b.atlas.grownCharts},
      {"atlasUtilisation", b.check.utilisation}, {"atlasOverlappingTexels", b.check.overlappingTexels},
      {"atlasGutterViolations", b.check.gutterViolations}, {"atlas", atlasFigures(b)}, {"texture", b.texture},
      {"rays", maps.rays}, {"shininess", std::round(shininess)}, {"specularScale", b.specularScale},
      {"search", {{"reach", b.reach}, {"missed", maps.missed}, {"missedFill", "from neighbouring texels, like the gutters"},
                  {"missedUnfilled", maps.missedUnfilled}}},
      {"hitDistance", {{"measure", "|detailed hit - reduced surface point| along the reduced normal, metres"},
                       {"median", maps.distance.median}, {"p95", maps.distance.p95}, {"max", maps.distance.max},
                       {"atLimit", maps.atLimit}, {"beyondHalfReach", maps.beyondHalfReach}, {"below", maps.below}}},
      {"normalsMirrored", {{"charts", maps.mirrored}, {"wholeMap", b.mirrored}}},
      {"fidelity", {{"viewSide", kFidelityPixels}, {"overall", overall}, {"views", views}}}};
  // no times: the same inputs give the same bytes
  if (!b.low.keyframes.empty()) {
    figures["keyframes"] = b.low.keyframes.size();
    figures["animationPeriod"] = b.low.keyframes.back().time - b.low.keyframes.front().time;
    figures["largestKeyframeMovement"] = b.largestMovement;
  }
  return figures;
}

void printSummary(const ModelBake& b, double seconds) {
  const ew::bake::ViewFidelity& all = b.fidelity.overall;
  const ew::bake::BakedMaps& maps = b.maps;
  const char* name = b.name.c_str();
  std::printf("%s: normals off the detailed mesh over %zu views, mean/p95 %.1f/%.1f degrees with the map, %.1f/%.1f without; "
              "%zu + %zu silhouette pixels\n",
              name, b.fidelity.views.size(), all.withMap.mean, all.withMap.p95, all.withoutMap.mean, all.withoutMap.p95,
              all.onlyDetailed, all.onlyReduced);
  std::printf("%s: %d charts (%.0f%% used, %zu overlapping, %zu gutter violations), stretch %.2f to %.2f, %.1f%% of texels in "
              "small charts\n",
              name, b.atlas.charts, 100.0 * b.check.utilisation, b.check.overlappingTexels, b.check.gutterViolations,
              b.atlas.minStretch, b.atlas.maxStretch, 100.0 * b.check.smallChartShare);
  std::printf("%s: %zu -> %zu triangles, %zu rays, %zu missed, hit distance median/p95/max %.2f/%.2f/%.2f mm (%zu at the limit), "
              "%zu normals mirrored (%zu in charts), %.1f s (detail %.1f, reduce %.1f, atlas %.1f, bake %.1f, compress %.1f, "
              "fidelity %.1f)\n",
              name, b.detailed.mesh.indices.size() / 3, b.low.mesh.indices.size() / 3, maps.rays, maps.missed,
              maps.distance.median * 1000.0, maps.distance.p95 * 1000.0, maps.distance.max * 1000.0, maps.atLimit, b.mirrored,
              maps.mirrored, seconds, b.detailSeconds, b.reduceSeconds, b.atlasSeconds, b.bakeSeconds, b.compressSeconds,
              b.fidelitySeconds);
}

int bakeModel(const std::filesystem::path& manifest, const std::filesystem::path& outDir, const std::filesystem::path& cache,
              int threads) {
  const auto t0 = Clock::now();
  const nlohmann::json m = ew::bake::readJson(manifest);
  ModelBake b;
  b.name = m.value("name", manifest.stem().string());
  b.texture = m.value("texture", 2048);
  if (b.texture < 64 || b.texture > 8192 || (b.texture & (b.texture - 1)))
    throw std::runtime_error(manifest.string() + ": texture must be a power of two from 64 to 8192");
  std::optional<ew::bake::Animation> animation;
  b.detailed = loadDetailed(m, manifest, cache, threads, animation);
  b.detailSeconds = since(t0);
  b.specularScale = ew::bake::specularScale(b.detailed.table, manifest.string());  // checks the recipe's values
  reduceAndLayOut(b, m, manifest, animation);
  std::filesystem::create_directories(outDir);
  bakeAndWriteMaps(b, outDir, threads);
  writeMesh(b, outDir);
  const std::string text = figuresOf(b).dump(2) + "\n";
  writeOut(outDir, b.name + ".bake.json", std::vector<uint8_t>(text.begin(), text.end()));
  printSummary(b, since(t0));
  return 0;
}

// NAME_albedo.dds, NAME_normal.dds, NAME_height.dds, NAME_specular.dds.
int bakeMaterial(const std::filesystem::path& recipe, const std::filesystem::path& outDir, int threads) {
  const auto t0 = Clock::now();
  const ew::bake::SurfaceMaps s = ew::bake::makeSurface(recipe);
  std::filesystem::create_directories(outDir);
  std::string error;
  const auto write = [&](const std::string& file, const ew::DdsImage& img) {
    if (!ew::writeFileAtomic(outDir / (s.name + file), ew::encodeDds(img), error)) throw std::runtime_error(error);
  };
  write("_albedo.dds", ew::bake::compressColour(s.albedo, s.size, true, threads));
  write("_normal.dds", ew::bake::compressNormalMap(s.normal, s.size, threads));
  write("_height.dds", ew::bake::compressHeight(s.height, s.size, threads));
  write("_specular.dds", ew::bake::compressGrey(s.specular, s.size, threads));
  std::printf("%s: %dx%d maps covering %.2f x %.2f m, %.1f s\n", s.name.c_str(), s.size, s.size, s.period.x, s.period.y, since(t0));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Edelweiss asset baker"};
  app.require_subcommand(1);
  std::string manifest, out, cache = ".";
  int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  app.add_option("--threads", threads, "Worker threads")->check(CLI::Range(1, 256));
  auto* model = app.add_subcommand("model", "Bake one model from its manifest (assets/models/NAME.json)");
  model->add_option("manifest", manifest, "assets/models/NAME.json")->required();
  model->add_option("--out", out, "Directory for the baked files")->required();
  model->add_option("--cache", cache, "Directory holding fetched sources (the dragon's PLY)");
  std::string recipe;
  auto* material = app.add_subcommand("material", "Make a room material's maps from its recipe (assets/materials/NAME.json)");
  material->add_option("recipe", recipe, "assets/materials/NAME.json")->required();
  material->add_option("--out", out, "Directory for the maps")->required();
  std::string layout, models;
  auto* scene = app.add_subcommand("scene", "Write the museum's glTF scene from the layout and the baked models");
  scene->add_option("layout", layout, "assets/scene.json")->required();
  scene->add_option("--models", models, "Directory of the baked models")->required();
  scene->add_option("--out", out, "The .gltf to write (its .bin goes beside it)")->required();
  CLI11_PARSE(app, argc, argv);
  try {
    if (app.got_subcommand(material)) return bakeMaterial(recipe, out, threads);
    if (app.got_subcommand(scene)) {
      ew::bake::writeSceneGltf(layout, models, out);
      std::printf("wrote %s\n", out.c_str());
      return 0;
    }
    return bakeModel(manifest, out, cache, threads);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "edelweiss-bake: %s\n", e.what());
    return 1;
  }
}
