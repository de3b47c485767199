// The keyframe blend, scalar reference against SSE, over the raptor's vertices: the baked
// raptor.ewmesh when the build baked it, otherwise random keys of the same size. Not a test.
//   build/release/tests/edelweiss_bench_animation --benchmark_min_time=2
// The SSE/scalar speed ratio is the ratio of the two times per iteration; the runs over the first
// 2048 vertices (keys and output in L2) show it without the memory traffic of the whole mesh.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <random>

#include "animation.hpp"

namespace {

struct Keys {
  std::unique_ptr<ew::KeyframeTrack> track;
  std::string source;
};

Keys synthetic(size_t count) {
  std::mt19937 rng(1);
  std::normal_distribution<float> g;
  const auto unit = [&] { return glm::normalize(glm::vec3(g(rng), g(rng), g(rng)) + glm::vec3(1e-3f)); };
  std::vector<ew::Keyframe> keys;
  for (int k = 0; k < 3; ++k) {
    ew::Keyframe key{static_cast<float>(k), {}};
    for (size_t i = 0; i < count; ++i) key.vertices.push_back({{g(rng), g(rng), g(rng)}, unit(), unit()});
    keys.push_back(std::move(key));
  }
  return {std::make_unique<ew::KeyframeTrack>(std::move(keys)), "synthetic"};
}

Keys load() {
#ifdef EDELWEISS_ASSET_DIR
  const std::filesystem::path path = std::filesystem::path(EDELWEISS_ASSET_DIR) / "raptor.ewmesh";
  ew::MappedMesh file;
  std::string error;
  if (std::filesystem::exists(path) && ew::mapMeshFile(path, file, error) && file.keyCount() >= 2)
    return Keys{std::make_unique<ew::KeyframeTrack>(file), path.string()};
#endif
  return synthetic(34626);  // the baked raptor's vertex count
}

const Keys& keys() {
  static const Keys k = [] {
    Keys loaded = load();
    benchmark::AddCustomContext("keys", loaded.source);
    benchmark::AddCustomContext("vertices", std::to_string(loaded.track->vertexCount()));
    benchmark::AddCustomContext("sse", ew::sseAvailable() ? "yes" : "no (scalar fallback)");
    return loaded;
  }();
  return k;
}

// state.range(0) vertices from the start of the mesh: all of them, and a run that stays in cache.
template <bool Sse>
void blend(benchmark::State& state) {
  const ew::KeyframeTrack& track = *keys().track;
  std::vector<ew::KeyVertex> out(static_cast<size_t>(state.range(0)));
  const ew::Keyframe a = ew::toAos(track.key(0), 0.0f), b = ew::toAos(track.key(1), 1.0f);  // the scalar's own layout
  for (auto _ : state) {
    if (Sse) ew::interpolateSse(track.key(0), track.key(1), 0.37f, out);
    else ew::interpolateScalar(a, b, 0.37f, out);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * out.size()));
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * out.size() * 3 * sizeof(ew::KeyVertex)));
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  const auto all = static_cast<int64_t>(keys().track->vertexCount());
  for (const int64_t n : {all, std::min<int64_t>(all, 2048)}) {
    benchmark::RegisterBenchmark("interpolate/scalar", blend<false>)->Arg(n)->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark("interpolate/sse", blend<true>)->Arg(n)->Unit(benchmark::kMicrosecond);
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
