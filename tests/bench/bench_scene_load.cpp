// Loading the museum on the CPU (read, decode, validate; no GPU upload): the meshes from their
// .ewmesh files against the same meshes from the glTF's own buffers, with the DDS textures and
// without them (the mesh part alone). Not a test.
//   build/release/tests/scene_load_bench --benchmark_repetitions=15 --benchmark_enable_random_interleaving=true
//       --benchmark_report_aggregates_only=true
// The page cache is warm: every file has been read before the timed runs. On a shared machine
// the minimum over interleaved repetitions is the figure least disturbed by other work.
#include <benchmark/benchmark.h>

#include <algorithm>

#include "gltf_scene.hpp"

namespace {

void load(benchmark::State& state, ew::MeshSource source, bool images) {
  ew::GltfLoadOptions options;
  options.meshSource = source;
  options.images = images;
  size_t vertices = 0, imageBytes = 0;
  for (auto _ : state) {
    ew::SceneData scene;
    std::string error;
    if (!ew::loadGltfScene(EDELWEISS_ASSET_DIR "/museum.gltf", options, scene, error)) {
      state.SkipWithError(error.c_str());
      return;
    }
    vertices = imageBytes = 0;
    for (const auto& mesh : scene.meshes)
      for (const auto& p : mesh.primitives) vertices += p.mesh.vertices.size();
    for (const auto& image : scene.images) imageBytes += image.dds ? image.dds->data.size() : image.rgba.size();
    benchmark::DoNotOptimize(scene);
  }
  state.counters["vertices"] = static_cast<double>(vertices);
  state.counters["image_MB"] = static_cast<double>(imageBytes) / 1e6;
}

double minimum(const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); }

BENCHMARK_CAPTURE(load, ewmesh_dds, ew::MeshSource::Ewmesh, true)->Unit(benchmark::kMillisecond)->UseRealTime()->ComputeStatistics("min", minimum);
BENCHMARK_CAPTURE(load, gltf_buffers_dds, ew::MeshSource::GltfBuffers, true)->Unit(benchmark::kMillisecond)->UseRealTime()->ComputeStatistics("min", minimum);
BENCHMARK_CAPTURE(load, ewmesh_meshes_only, ew::MeshSource::Ewmesh, false)->Unit(benchmark::kMillisecond)->UseRealTime()->ComputeStatistics("min", minimum);
BENCHMARK_CAPTURE(load, gltf_buffers_meshes_only, ew::MeshSource::GltfBuffers, false)->Unit(benchmark::kMillisecond)->UseRealTime()->ComputeStatistics("min", minimum);

}  // namespace

BENCHMARK_MAIN();
