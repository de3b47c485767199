// edelweiss-bake: makes the museum's assets. Now: `sculpt` meshes a recipe into a detailed mesh.
#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <thread>

#include "mesh_format.hpp"
#include "surface_nets.hpp"

int main(int argc, char** argv) {
  CLI::App app{"Edelweiss asset baker"};
  app.require_subcommand(1);
  std::string recipe, out;
  int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  auto* sculpt = app.add_subcommand("sculpt", "Mesh a sculpt recipe at full detail");
  sculpt->add_option("recipe", recipe, "assets/sculpts/NAME.json")->required();
  sculpt->add_option("--out", out, "Detailed mesh to write (.ewmesh)")->required();
  app.add_option("--threads", threads, "Worker threads")->check(CLI::Range(1, 256));
  CLI11_PARSE(app, argc, argv);
  try {
    const auto t0 = std::chrono::steady_clock::now();
    const ew::bake::Sculpt s = ew::bake::loadSculpt(recipe);
    ew::bake::DetailedMesh d = ew::bake::meshSculpt(s, threads);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ew::MeshFile f;
    f.mesh = std::move(d.mesh);
    ew::computeTangents(f.mesh);
    f.bounds = ew::computeBoundingSphere(f.mesh.vertices);
    std::string error;
    if (!ew::writeMeshFile(out, f, error)) throw std::runtime_error(error);
    std::printf("%s: %zu triangles, %zu vertices, cell %.1f mm, %zu blocks meshed, %zu skipped, %.2f s\n",
                s.name.c_str(), f.mesh.indices.size() / 3, f.mesh.vertices.size(), s.cell * 1000.0, d.blocksMeshed,
                d.blocksSkipped, seconds);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "edelweiss-bake: %s\n", e.what());
    return 1;
  }
  return 0;
}
