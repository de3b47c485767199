// Frame and per-pass times, headless, with Google Benchmark. Not a test.
//   build/release/tests/edelweiss_bench --benchmark_format=json
// The test room and the baked museum (when this build baked it), each at 1280x720 and 320x180;
// the museum's shadow pass with the static casters cached and drawn every frame; the museum at
// 1280x720 with each effect switched off in turn (what each costs); the museum's whole load (files, decode, upload) with the meshes from .ewmesh and from the glTF's buffers.
// Per-pass times come from the renderer's profiler: glFinish + CPU clock on a software
// rasteriser, GL timestamp queries on a GPU (see src/gl/profiler.hpp).
#include <benchmark/benchmark.h>

#include <filesystem>
#include <iterator>
#include <memory>
#include <string>

#include "gl/context.hpp"
#include "gltf_scene.hpp"
#include "renderer.hpp"

namespace {

struct World {
  std::unique_ptr<ew::gl::Context> context;
  std::unique_ptr<ew::Scene> room, museum;
  std::unique_ptr<ew::Renderer> renderer;
};

#ifdef EDELWEISS_ASSET_DIR
const std::filesystem::path kMuseum = EDELWEISS_ASSET_DIR "/museum.gltf";
#else
const std::filesystem::path kMuseum;
#endif

std::unique_ptr<ew::Scene> loadMuseum(ew::MeshSource source) {
  ew::SceneData data;
  std::string error;
  ew::GltfLoadOptions o;
  o.meshSource = source;
  if (kMuseum.empty() || !ew::loadGltfScene(kMuseum, o, data, error)) return nullptr;
  return std::make_unique<ew::Scene>(ew::makeScene(std::move(data), "museum"));
}

World& world() {
  static World w = [] {
    World x;
    ew::gl::ContextOptions o;
    o.headless = true;
    o.debug = false;
    x.context = ew::gl::Context::create(o);
    x.room = std::make_unique<ew::Scene>(ew::makeTestScene());
    x.museum = loadMuseum(ew::MeshSource::Ewmesh);
    x.renderer = std::make_unique<ew::Renderer>(x.context->softwareRenderer() ? ew::gl::Profiler::Mode::CpuSync
                                                                              : ew::gl::Profiler::Mode::GpuQuery);
    benchmark::AddCustomContext("gl_renderer", x.context->renderer());
    benchmark::AddCustomContext("gl_platform", x.context->platform());
    benchmark::AddCustomContext("pass_timing", x.renderer->graph.profiler().modeName());
    return x;
  }();
  return w;
}

// Renders frames at range(0) x range(1); range(2): 0 the test room, 1 the museum; range(3): 1 to
// cache the static shadow casters (the default), 0 to draw them all every frame; range(4): an
// index into kEffectNames to switch off, -1 for none. The animation's clock advances a frame at
// 30 fps each time, so the raptor moves as in the tour.
void frame(benchmark::State& state) {
  World& w = world();
  ew::Scene* scene = state.range(2) ? w.museum.get() : w.room.get();
  if (!scene) {
    state.SkipWithError("no baked museum in this build");
    return;
  }
  const int width = static_cast<int>(state.range(0)), height = static_cast<int>(state.range(1));
  ew::Renderer& r = *w.renderer;
  r.shadow.settings.cacheStatic = state.range(3) != 0;
  r.effects = {};
  if (state.range(4) >= 0) {
    const char* off = ew::kEffectNames[state.range(4)];
    ew::setEffect(r.effects, off, false);
    state.SetLabel(std::string(off) + " off");
  }
  auto& profiler = r.graph.profiler();
  double t = 0;
  r.render(*scene, scene->camera, width, height, nullptr, t);  // allocate and warm up
  glFinish();
  profiler.collect(true);
  profiler.reset();
  for (auto _ : state) {
    t += 1.0 / 30.0;
    r.render(*scene, scene->camera, width, height, nullptr, t);
    glFinish();
  }
  profiler.collect(true);
  for (const auto& pass : profiler.passes()) state.counters[pass + "_ms"] = profiler.figure(pass).meanMs;
  state.counters["drawn"] = static_cast<double>(r.gbuffer.stats().drawn);
  state.counters["draw_calls"] = static_cast<double>(r.gbuffer.stats().drawCalls);
  r.shadow.settings.cacheStatic = true;
  r.effects = {};
}

void frameArgs(benchmark::internal::Benchmark* b) {
  b->ArgNames({"w", "h", "museum", "cache", "off"});
  b->Args({1280, 720, 0, 1, -1})->Args({320, 180, 0, 1, -1});
  b->Args({1280, 720, 1, 1, -1})->Args({320, 180, 1, 1, -1})->Args({1280, 720, 1, 0, -1});
  for (int e = 0; e < static_cast<int>(std::size(ew::kEffectNames)); ++e) b->Args({1280, 720, 1, 1, e});
}

BENCHMARK(frame)->Apply(frameArgs)->Unit(benchmark::kMillisecond)->UseRealTime();

// The museum from disk to the GPU: range(0) 1 for the meshes from .ewmesh, 0 from the glTF buffers.
void museumLoad(benchmark::State& state) {
  world();
  for (auto _ : state) {
    auto scene = loadMuseum(state.range(0) ? ew::MeshSource::Ewmesh : ew::MeshSource::GltfBuffers);
    glFinish();
    if (!scene) {
      state.SkipWithError("no baked museum in this build");
      return;
    }
  }
}

BENCHMARK(museumLoad)->ArgName("ewmesh")->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
