// Loading the museum on the CPU (read, decode, validate; no GPU upload): the meshes from their
// .ewmesh files against the same meshes from the glTF's own buffers, with the DDS textures and
// without them (the mesh part alone). Not a test. Two ways:
//   build/release/tests/scene_load_bench --benchmark_repetitions=15 --benchmark_enable_random_interleaving=true
//       --benchmark_report_aggregates_only=true
//   build/release/tests/scene_load_bench --once ewmesh|gltf-buffers|ewmesh-meshes|gltf-buffers-meshes
// The first loads again and again in one process, so later loads reuse memory the allocator
// already has; the second times one load in a fresh process, as the renderer does it, every
// page of the scene's memory faulted in anew, and prints its wall and CPU time (user + sys,
// getrusage). The page cache is warm in both (run once first). From .ewmesh the meshes and DDS
// textures stay in their mappings, checked (structure, hash, indices), ready for the upload;
// from the glTF's buffers they are read and converted into fresh memory.
#include <benchmark/benchmark.h>

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>

#include "gltf_scene.hpp"

namespace {

const char* const kScene = EDELWEISS_ASSET_DIR "/museum.gltf";

ew::GltfLoadOptions options(ew::MeshSource source, bool images) {
  ew::GltfLoadOptions o;
  o.meshSource = source;
  o.images = images;
  return o;
}

void load(benchmark::State& state, ew::MeshSource source, bool images) {
  size_t vertices = 0, imageBytes = 0;
  for (auto _ : state) {
    ew::SceneData scene;
    std::string error;
    if (!ew::loadGltfScene(kScene, options(source, images), scene, error)) {
      state.SkipWithError(error.c_str());
      return;
    }
    vertices = imageBytes = 0;
    for (const auto& mesh : scene.meshes)
      for (const auto& p : mesh.primitives) vertices += p.view().vertices.size();
    for (const auto& image : scene.images) imageBytes += image.dds ? image.dds->blocks().size() : image.rgba.size();
    benchmark::DoNotOptimize(scene);
  }
  state.counters["vertices"] = static_cast<double>(vertices);
  state.counters["image_MB"] = static_cast<double>(imageBytes) / 1e6;
}

double minimum(const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); }

double cpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) + 1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

BENCHMARK_CAPTURE(load, ewmesh_dds, ew::MeshSource::Ewmesh, true)->Unit(benchmark::kMillisecond)->UseRealTime()->ComputeStatistics("min", minimum);
BENCHMARK_CAPTURE(load, gltf_buffers_dds, ew::MeshSource::GltfBuffers, true)->Unit(benchmark::kMillisecond)->UseRealTime()->ComputeStatistics("min", minimum);
BENCHMARK_CAPTURE(load, ewmesh_meshes_only, ew::MeshSource::Ewmesh, false)->Unit(benchmark::kMillisecond)->UseRealTime()->ComputeStatistics("min", minimum);
BENCHMARK_CAPTURE(load, gltf_buffers_meshes_only, ew::MeshSource::GltfBuffers, false)->Unit(benchmark::kMillisecond)->UseRealTime()->ComputeStatistics("min", minimum);

int once(const std::string& mode) {
  const bool ewmesh = mode.rfind("ewmesh", 0) == 0, meshesOnly = mode.find("-meshes") != std::string::npos;
  if (mode != "ewmesh" && mode != "gltf-buffers" && mode != "ewmesh-meshes" && mode != "gltf-buffers-meshes") {
    std::fprintf(stderr, "--once: unknown mode '%s'\n", mode.c_str());
    return 2;
  }
  ew::SceneData scene;
  std::string error;
  const double cpu = cpuSeconds();
  const auto start = std::chrono::steady_clock::now();
  const bool ok = ew::loadGltfScene(kScene, options(ewmesh ? ew::MeshSource::Ewmesh : ew::MeshSource::GltfBuffers, !meshesOnly), scene, error);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  const double cpuMs = 1e3 * (cpuSeconds() - cpu);
  if (!ok) {
    std::fprintf(stderr, "%s\n", error.c_str());
    return 1;
  }
  std::printf("%s %.2f ms wall %.2f ms cpu\n", mode.c_str(), ms, cpuMs);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 3 && std::strcmp(argv[1], "--once") == 0) return once(argv[2]);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
