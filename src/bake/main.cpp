// edelweiss-bake: makes the museum's assets. Now: `sculpt` meshes a recipe into a detailed mesh.
#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <thread>

#include "mesh_format.hpp"
#include "atlas.hpp"
#include "ply.hpp"
#include "reduce.hpp"
#include "surface_nets.hpp"

int main(int argc, char** argv) {
  CLI::App app{"Edelweiss asset baker"};
  app.require_subcommand(1);
  std::string recipe, out;
  int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::string ply, lowOut;
  size_t target = 50000;
  auto* sculpt = app.add_subcommand("sculpt", "Mesh a sculpt recipe (or read a PLY) at full detail");
  sculpt->add_option("recipe", recipe, "assets/sculpts/NAME.json");
  sculpt->add_option("--ply", ply, "Read this PLY instead of sculpting");
  sculpt->add_option("--out", out, "Detailed mesh to write (.ewmesh)")->required();
  sculpt->add_option("--low", lowOut, "Also write the reduced mesh here");
  sculpt->add_option("--triangles", target, "Triangles in the reduced mesh");
  app.add_option("--threads", threads, "Worker threads")->check(CLI::Range(1, 256));
  CLI11_PARSE(app, argc, argv);
  try {
    const auto t0 = std::chrono::steady_clock::now();
    ew::MeshFile f;
    std::string name = ply;
    ew::bake::DetailedMesh d;
    if (!ply.empty()) {
      const ew::bake::PlyMesh p = ew::bake::loadPly(ply);
      for (const glm::vec3& v : p.positions) f.mesh.vertices.push_back({v, glm::vec3(0), glm::vec4(0), glm::vec2(0)});
      f.mesh.indices = p.indices;
      ew::bake::computeSmoothNormals(f.mesh);
    } else {
      const ew::bake::Sculpt s = ew::bake::loadSculpt(recipe);
      name = s.name;
      d = ew::bake::meshSculpt(s, threads);
      f.mesh = std::move(d.mesh);
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ew::computeTangents(f.mesh);
    f.bounds = ew::computeBoundingSphere(f.mesh.vertices);
    std::string error;
    if (!ew::writeMeshFile(out, f, error)) throw std::runtime_error(error);
    std::printf("%s: %zu triangles, %zu vertices, %zu blocks meshed, %.2f s\n", name.c_str(), f.mesh.indices.size() / 3,
                f.mesh.vertices.size(), d.blocksMeshed, seconds);
    if (!lowOut.empty()) {
      const auto t1 = std::chrono::steady_clock::now();
      ew::bake::Reduction r = ew::bake::reduceMesh(f.mesh, target);
      const auto t2 = std::chrono::steady_clock::now();
      ew::bake::Atlas atlas = ew::bake::buildAtlas(r.mesh, 2048, 4);
      const ew::bake::AtlasCheck check = ew::bake::checkAtlas(atlas, 2048, 4);
      std::printf("  atlas: %d charts (%d grown), %.1f texels/m, %.1f%% of texels used, %zu overlapping, %zu gutter violations, %.2f s\n",
                  atlas.charts, atlas.grownCharts, atlas.texelsPerMetre, 100.0 * check.utilisation, check.overlappingTexels,
                  check.gutterViolations, std::chrono::duration<double>(std::chrono::steady_clock::now() - t2).count());
      ew::MeshFile low;
      low.mesh = std::move(atlas.mesh);
      low.bounds = ew::computeBoundingSphere(low.mesh.vertices);
      if (!ew::writeMeshFile(lowOut, low, error)) throw std::runtime_error(error);
      std::printf("  reduced to %zu triangles (error %.4f of the extent) in %.2f s\n", low.mesh.indices.size() / 3,
                  r.relativeError, std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count());
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "edelweiss-bake: %s\n", e.what());
    return 1;
  }
  return 0;
}
