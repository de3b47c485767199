// Frame and per-pass times of the test room, headless, with Google Benchmark. Not a test.
//   build/release/tests/edelweiss_bench --benchmark_format=json
// Per-pass times come from the renderer's profiler: glFinish + CPU clock on a software
// rasteriser, GL timestamp queries on a GPU (see src/gl/profiler.hpp).
#include <benchmark/benchmark.h>

#include <memory>

#include "gl/context.hpp"
#include "renderer.hpp"

namespace {

struct World {
  std::unique_ptr<ew::gl::Context> context;
  std::unique_ptr<ew::Scene> scene;
  std::unique_ptr<ew::Renderer> renderer;
};

World& world() {
  static World w = [] {
    World x;
    ew::gl::ContextOptions o;
    o.headless = true;
    o.debug = false;
    x.context = ew::gl::Context::create(o);
    x.scene = std::make_unique<ew::Scene>(ew::makeTestScene());
    x.renderer = std::make_unique<ew::Renderer>(x.context->softwareRenderer() ? ew::gl::Profiler::Mode::CpuSync
                                                                              : ew::gl::Profiler::Mode::GpuQuery);
    benchmark::AddCustomContext("gl_renderer", x.context->renderer());
    benchmark::AddCustomContext("gl_platform", x.context->platform());
    benchmark::AddCustomContext("pass_timing", x.renderer->graph.profiler().modeName());
    return x;
  }();
  return w;
}

void frame(benchmark::State& state) {
  World& w = world();
  const int width = static_cast<int>(state.range(0)), height = static_cast<int>(state.range(1));
  auto& profiler = w.renderer->graph.profiler();
  w.renderer->render(*w.scene, w.scene->camera, width, height, nullptr);  // allocate and warm up
  glFinish();
  profiler.collect(true);
  profiler.reset();
  for (auto _ : state) {
    w.renderer->render(*w.scene, w.scene->camera, width, height, nullptr);
    glFinish();
  }
  profiler.collect(true);
  for (const auto& pass : profiler.passes()) state.counters[pass + "_ms"] = profiler.figure(pass).meanMs;
}

BENCHMARK(frame)->Args({1280, 720})->Args({320, 180})->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
