// From the start of main to the museum's first frame's pixels, in its parts, in one fresh
// process, as `edelweiss --headless --width 1280 --height 720 frame --no-overlay` goes. Not a
// test. Each part's wall time and CPU time (user + sys of all the process's threads, llvmpipe's
// included), one line each:
//   build/release/tests/first_frame_bench [--gltf-buffers] [--no-textures] [WIDTH HEIGHT]
//   context   the headless EGL context
//   renderer  the passes and the programs they compile when made
//   load      loadGltfScene: meshes from .ewmesh (or the glTF's buffers), DDS textures mapped
//   upload    makeScene: buffers and textures, to glFinish
//   frame 1   the first frame (the G-buffer compiles its material variants as it meets them)
//             and its pixels read back
//   frame 2   the same again: what the first frame costs beyond it is compiling and first use
// The time before main (the dynamic linker, static constructors) is the process's wall time
// less these: measure it from outside (`/usr/bin/time -f '%e %U %S'`).
#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>

#include "gl/context.hpp"
#include "gltf_scene.hpp"
#include "image_io.hpp"
#include "renderer.hpp"

namespace {

struct Clock {
  std::chrono::steady_clock::time_point wall = std::chrono::steady_clock::now();
  double cpu = cpuSeconds();
  static double cpuSeconds() {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) + 1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
  }
  // Prints the part since the last call and starts the next.
  void part(const char* name) {
    const Clock now;
    std::printf("  %-9s %8.1f ms wall %8.1f ms cpu\n", name, std::chrono::duration<double, std::milli>(now.wall - wall).count(),
                1e3 * (now.cpu - cpu));
    *this = now;
  }
};

}  // namespace

int main(int argc, char** argv) {
  const Clock start;
  Clock clock;
  bool gltfBuffers = false, textures = true;
  int width = 1280, height = 720;
  for (int i = 1; i < argc; ++i)
    if (std::strcmp(argv[i], "--gltf-buffers") == 0) gltfBuffers = true;
    else if (std::strcmp(argv[i], "--no-textures") == 0) textures = false;
    else if (i + 1 < argc) width = std::stoi(argv[i]), height = std::stoi(argv[++i]);
  ew::gl::ContextOptions co;
  co.headless = true;
  co.width = width;
  co.height = height;
  auto context = ew::gl::Context::create(co);
  clock.part("context");
  ew::Renderer renderer(context->softwareRenderer() ? ew::gl::Profiler::Mode::CpuSync : ew::gl::Profiler::Mode::GpuQuery);
  clock.part("renderer");
  ew::SceneData data;
  std::string error;
  ew::GltfLoadOptions options;
  options.meshSource = gltfBuffers ? ew::MeshSource::GltfBuffers : ew::MeshSource::Ewmesh;
  options.images = textures;
  if (!ew::loadGltfScene(EDELWEISS_ASSET_DIR "/museum.gltf", options, data, error)) {
    std::fprintf(stderr, "%s\n", error.c_str());
    return 1;
  }
  clock.part("load");
  ew::Scene scene = ew::makeScene(std::move(data), "museum");
  glFinish();
  clock.part("upload");
  Clock firstPixels;
  for (int frame = 1; frame <= 2; ++frame) {
    const ew::TexId ldr = renderer.render(scene, scene.camera, width, height, nullptr, 0.0);
    if (ew::readbackLDR(renderer.graph, ldr).rgba.size() != size_t(width) * size_t(height) * 4) return 1;
    if (frame == 1) firstPixels = Clock();
    clock.part(frame == 1 ? "frame 1" : "frame 2");
  }
  std::printf("  main to frame 1's pixels %.1f ms wall %.1f ms cpu (%dx%d, meshes from %s, %s, %zu G-buffer programs, %s)\n",
              std::chrono::duration<double, std::milli>(firstPixels.wall - start.wall).count(), 1e3 * (firstPixels.cpu - start.cpu),
              width, height, gltfBuffers ? "the glTF's buffers" : ".ewmesh", textures ? "textures" : "no textures",
              renderer.gbuffer.programs(), context->renderer().c_str());
  return 0;
}
