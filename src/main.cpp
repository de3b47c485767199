// edelweiss: the one executable. `frame` renders frames and writes the last as an image; `tour`
// flies the camera (until the museum tour exists: an orbit of the test room), in a window when
// there is a display, or headless, writing a PNG per stop.
#include <CLI/CLI.hpp>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <glm/gtc/constants.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>

#include "gl/context.hpp"
#include "gl/shader.hpp"
#include "image_io.hpp"
#include "gltf_scene.hpp"
#include "mesh_format.hpp"
#include "renderer.hpp"
#include "ui.hpp"

namespace {

struct Options {
  bool headless = false, stats = false, overlay = true, glDebug = false;
  int width = 1280, height = 720;
  float exposure = 1.0f;
  std::string tonemap = "aces";
  std::string out, model;
  std::string scene = "museum", assets = EDELWEISS_ASSET_DIR;
  std::vector<std::string> enable, disable;
  double time = 0.0;
  std::vector<float> eye, look;
  int frames = 0;
  double seconds = 0;
};

// The shadow frustum the fit gave, and what one texel of the map covers on the floor below the light.
void printShadowFit(const ew::LightView& v, int size, float floorDepth) {
  std::printf("shadow map %dx%d: frustum tangents x %.3f..%.3f, z %.3f..%.3f, depth %.3f..%.3f m; "
              "a texel on the floor below the light is %.1f x %.1f mm\n",
              size, size, v.left, v.right, -v.top, -v.bottom, v.nearZ, v.farZ,
              1000.0f * (v.right - v.left) * floorDepth / static_cast<float>(size),
              1000.0f * (v.top - v.bottom) * floorDepth / static_cast<float>(size));
}

void printStats(const ew::gl::Profiler& p, int width, int height) {
  std::printf("per-pass times at %dx%d (%s, mean of %d frames):\n", width, height, p.modeName(),
              p.passes().empty() ? 0 : p.figure(p.passes().front()).samples);
  double total = 0;
  for (const auto& pass : p.passes()) {
    total += p.figure(pass).meanMs;
    std::printf("  %-10s %8.3f ms\n", pass.c_str(), p.figure(pass).meanMs);
  }
  std::printf("  %-10s %8.3f ms\n", "frame", total);
}

// The scene `name` names: "museum" (the baked one in `assets`), "test-room", or a glTF file.
ew::Scene loadScene(const std::string& name, const std::filesystem::path& assets, double& loadSeconds) {
  const auto start = std::chrono::steady_clock::now();
  const auto done = [&](ew::Scene s) {
    glFinish();  // the uploads included
    loadSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    for (const std::string& w : s.warnings) std::fprintf(stderr, "edelweiss: warning: %s\n", w.c_str());
    return s;
  };
  if (name == "test-room") return done(ew::makeTestScene());
  std::filesystem::path path = name;
  if (name == "museum") {
    path = assets / "museum.gltf";
    if (!std::filesystem::exists(path))
      throw std::runtime_error("no museum at " + path.string() + ": bake it with `cmake --build --preset release --target assets`" +
                               " (or name another build's with --assets DIR, or draw --scene test-room)");
  }
  const std::string ext = path.extension().string();
  if (ext != ".gltf" && ext != ".glb")
    throw std::runtime_error("--scene " + name + ": not a scene name (museum, test-room) nor a .gltf or .glb file");
  ew::SceneData data;
  std::string error;
  if (!ew::loadGltfScene(path, {}, data, error)) throw std::runtime_error(error);
  return done(ew::makeScene(std::move(data), name == "museum" ? "museum" : path.filename().string()));
}

void applyEffects(ew::Effects& e, const std::vector<std::string>& names, bool on) {
  for (const std::string& n : names) {
    if (ew::setEffect(e, n, on)) continue;
    std::string known;
    for (const char* k : ew::kEffectNames) known += std::string(known.empty() ? "" : ", ") + k;
    throw std::runtime_error("unknown effect '" + n + "' (" + known + ")");
  }
}

std::string mib(size_t bytes) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f MiB", static_cast<double>(bytes) / 1048576.0);
  return text;
}

// Number keys 1..9 toggle the effects in the order of kEffectNames (on the key's press).
void pollEffectKeys(GLFWwindow* window, ew::Effects& effects) {
  static bool down[std::size(ew::kEffectNames)] = {};
  for (size_t i = 0; i < std::size(ew::kEffectNames); ++i) {
    const bool now = glfwGetKey(window, GLFW_KEY_1 + static_cast<int>(i)) == GLFW_PRESS;
    if (now && !down[i]) ew::setEffect(effects, ew::kEffectNames[i], !ew::effectEnabled(effects, ew::kEffectNames[i]));
    down[i] = now;
  }
}

// The test room's stand-in for the tour: a slow orbit around the centre at eye height 3.2 m.
ew::Camera orbitCamera(const ew::Scene& scene, float angle) {
  ew::Camera c = scene.camera;
  c.position = {8.5f * std::cos(angle), 3.2f, 5.5f * std::sin(angle)};
  return c;
}

// Stands a mesh in the middle of the test room in place of the plinth and sphere, and frames it.
void placeModel(ew::Scene& scene, const std::string& path) {
  ew::MeshFile file;
  std::string error;
  if (!ew::loadMeshFile(path, file, error)) throw std::runtime_error(error);
  scene.meshes.push_back(std::make_unique<ew::GpuMesh>(file.mesh, "Mesh.Model"));
  scene.items.erase(scene.items.begin() + 1, scene.items.begin() + 3);
  scene.materials.push_back(std::make_unique<ew::Material>(ew::Material{"model", {0.55f, 0.52f, 0.48f}, 0.35f, 48.0f}));
  scene.items.push_back({scene.meshes.back().get(), glm::mat4(1.0f), scene.materials.back().get()});
  const ew::BoundingSphere& b = file.bounds;
  scene.camera.target = b.center;
  scene.camera.position = b.center + glm::normalize(glm::vec3(0.9f, 0.35f, 1.0f)) * (b.radius * 2.1f);
}

int run(const std::string& command, const Options& o) {
  ew::Tonemap op;
  if (!ew::parseTonemap(o.tonemap, op))
    throw std::runtime_error("unknown tonemap operator '" + o.tonemap + "' (linear, reinhard, aces)");
  std::string outError;
  if (command == "frame" && !o.out.empty() && !ew::checkOutputPath(o.out, outError)) throw std::runtime_error(outError);
  ew::gl::ContextOptions co;
  co.headless = o.headless;
  co.debug = o.glDebug;
  co.width = o.width;
  co.height = o.height;
  auto context = ew::gl::Context::create(co);
  const bool windowed = context->window() != nullptr;
  std::fprintf(stderr, "edelweiss: %s on %s\n", context->renderer().c_str(), context->platform().c_str());

  ew::Renderer renderer(context->softwareRenderer() ? ew::gl::Profiler::Mode::CpuSync : ew::gl::Profiler::Mode::GpuQuery);
  renderer.tonemap.settings.exposure = o.exposure;
  renderer.tonemap.settings.op = op;
  applyEffects(renderer.effects, o.disable, false);
  applyEffects(renderer.effects, o.enable, true);
  double loadSeconds = 0;
  ew::Scene scene = loadScene(o.model.empty() ? o.scene : "test-room", o.assets, loadSeconds);
  if (!o.model.empty()) placeModel(scene, o.model);
  if (o.eye.size() == 3) scene.camera.position = {o.eye[0], o.eye[1], o.eye[2]};
  if (o.look.size() == 3) scene.camera.target = {o.look[0], o.look[1], o.look[2]};
  ew::Ui ui(context->window());
  ew::UiInfo info{scene.name, "", 1.0f, context->renderer(), context->platform(), &renderer.graph.profiler(), {}};

  // An EXR gets the linear HDR frame (Lighting.HDR); anything else the displayed sRGB image.
  const auto write = [&](ew::TexId ldr, const std::filesystem::path& path) {
    std::string error;
    const bool ok = path.extension() == ".exr"
                        ? ew::writeImage(path, ew::readbackHDR(renderer.graph, renderer.graph.find("Lighting.HDR")), error)
                        : ew::writeImage(path, ew::readbackLDR(renderer.graph, ldr), error);
    if (!ok) throw std::runtime_error(error);
    std::fprintf(stderr, "edelweiss: wrote %s\n", path.c_str());
  };
  // The overlay's lines: what the last frame drew, the textures, the switches (with their keys).
  const auto describe = [&] {
    const ew::GBufferStats& g = renderer.gbuffer.stats();
    info.lines = {std::to_string(g.drawn) + " drawn, " + std::to_string(g.culled) + " culled, " + std::to_string(g.drawCalls) +
                      " draw calls",
                  "textures " + mib(scene.textureBytes()) + " (as RGBA8 " + mib(scene.textureRgba8Bytes()) + ")"};
    std::string keys;
    for (size_t i = 0; i < std::size(ew::kEffectNames); ++i)
      keys += std::to_string(i + 1) + (ew::effectEnabled(renderer.effects, ew::kEffectNames[i]) ? "+" : "-") + ew::kEffectNames[i] +
              (i + 1 < std::size(ew::kEffectNames) ? "  " : "");
    if (windowed) info.lines.push_back(keys);
  };
  const auto frame = [&](const ew::Camera& camera, int w, int h, float dt, double seconds) {
    const auto overlay = [&] {
      describe();
      return ui.build(info, w, h, dt);
    };
    return o.overlay ? renderer.render(scene, camera, w, h, overlay, seconds) : renderer.render(scene, camera, w, h, nullptr, seconds);
  };

  if (command == "frame") {
    const int frames = std::max(o.frames, 1);
    ew::TexId ldr;
    for (int i = 0; i < frames; ++i) {
      ldr = frame(scene.camera, o.width, o.height, 1.0f / 60.0f, o.time);
      if (windowed) {
        renderer.present(ldr, o.width, o.height);
        context->swapBuffers();
        glfwPollEvents();
      }
    }
    renderer.graph.profiler().collect(true);
    if (!o.out.empty() && ldr.valid()) write(ldr, o.out);
  } else if (!windowed) {  // headless tour: one PNG per stop around the orbit
    const int stops = o.frames > 0 ? o.frames : 6;
    const std::filesystem::path dir = o.out.empty() ? "tour" : o.out;
    std::filesystem::create_directories(dir);
    for (int i = 0; i < stops; ++i) {
      const float angle = glm::two_pi<float>() * static_cast<float>(i) / static_cast<float>(stops) + 0.6f;
      info.label = "Every effect on";
      char name[32];
      std::snprintf(name, sizeof name, "tour_%03d.png", i);
      write(frame(orbitCamera(scene, angle), o.width, o.height, 1.0f, 0.5 * i), dir / name);
    }
    renderer.graph.profiler().collect(true);
  } else {  // windowed tour: until the window closes (or --seconds pass)
    const auto start = std::chrono::steady_clock::now();
    auto last = start;
    while (!context->shouldClose()) {
      glfwPollEvents();
      pollEffectKeys(context->window(), renderer.effects);
      const auto now = std::chrono::steady_clock::now();
      const double t = std::chrono::duration<double>(now - start).count();
      const float dt = std::chrono::duration<float>(now - last).count();
      last = now;
      if (o.seconds > 0 && t > o.seconds) break;
      int w = 0, h = 0;
      context->framebufferSize(w, h);
      if (w <= 0 || h <= 0) {  // minimised: nothing to draw into
        glfwWaitEventsTimeout(0.1);
        continue;
      }
      info.label = "Every effect on (keys 1-9 switch them)";
      info.labelAlpha = static_cast<float>(std::min(t / 2.0, 1.0));  // fade in
      const ew::TexId ldr = frame(orbitCamera(scene, 0.6f + 0.15f * static_cast<float>(t)), w, h, dt, t);
      renderer.present(ldr, w, h);
      context->swapBuffers();
    }
  }
  if (o.stats) {
    printStats(renderer.graph.profiler(), o.width, o.height);
    const ew::GBufferStats& g = renderer.gbuffer.stats();
    std::printf("instances: %zu drawn, %zu culled, in %zu draw calls (%zu scene items)\n", g.drawn, g.culled, g.drawCalls,
                scene.items.size());
    std::printf("textures: %.1f MiB on the GPU, %.1f MiB as RGBA8 (%zu textures)\n", scene.textureBytes() / 1048576.0,
                scene.textureRgba8Bytes() / 1048576.0, scene.textures.size());
    std::printf("scene '%s' loaded and uploaded in %.0f ms\n", scene.name.c_str(), loadSeconds * 1000.0);
    std::printf("effects: %s\n", ew::describeEffects(renderer.effects).c_str());
    printShadowFit(ew::makeFrameInputs(scene, scene.camera, o.width, o.height).lightView, renderer.shadow.settings.size,
                   scene.light.position.y - scene.room.min.y);
  }
  ew::gl::drainErrors("the end of the run");
  if (const int errors = ew::gl::debugErrorCount(); errors > 0) {
    std::fprintf(stderr, "edelweiss: %d GL errors (see the log above)\n", errors);
    return 1;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Edelweiss: a deferred renderer's museum tour"};
  app.fallthrough();  // global options may also follow the subcommand
  Options o;
  app.add_flag("--headless", o.headless, "No window, even with a display (EGL)");
  app.add_option("--width", o.width, "Frame width in pixels")->check(CLI::Range(1, 16384));
  app.add_option("--height", o.height, "Frame height in pixels")->check(CLI::Range(1, 16384));
  app.add_flag("--stats", o.stats, "Print per-pass times at the end");
  app.add_flag("--gl-debug", o.glDebug, "A GL debug context: every driver message logged, errors fail the run");
  app.add_option("--exposure", o.exposure, "Exposure multiplier before tonemapping")->check(CLI::PositiveNumber);
  app.add_option("--tonemap", o.tonemap, "Tonemap operator: linear, reinhard or aces");
  app.add_option("--scene", o.scene, "museum (default), test-room, or a .gltf/.glb file");
  app.add_option("--assets", o.assets, "The baked museum's directory (default: this build's)");
  app.add_option("--model", o.model, "Show this .ewmesh in the middle of the test room");
  app.add_option("--disable", o.disable, "Effects to turn off: normal-map, specular-map, parallax, pom, aniso, culling, "
                                          "animation, bloom, shadows")->delimiter(',');
  app.add_option("--enable", o.enable, "Effects to turn on (after --disable)")->delimiter(',');
  app.add_option("--time", o.time, "The animation's clock in seconds, for frame (default 0)");
  app.add_option("--eye", o.eye, "Camera position x y z (metres)")->expected(3);
  app.add_option("--look", o.look, "Camera target x y z (metres)")->expected(3);
  bool noOverlay = false;
  app.add_flag("--no-overlay", noOverlay, "Leave out the text overlay");

  auto* frame = app.add_subcommand("frame", "Render frames; write the last one");
  frame->add_option("--out", o.out, "Image to write: .exr gets the linear HDR frame, other types the sRGB one");
  frame->add_option("--frames", o.frames, "How many frames to render (default 1)")->check(CLI::Range(1, 100000));
  auto* tour = app.add_subcommand("tour", "Fly the tour (now: an orbit of the test room)");
  tour->add_option("--out", o.out, "Headless: directory for the PNGs (default ./tour)");
  tour->add_option("--frames", o.frames, "Headless: how many stops to write (default 6)")->check(CLI::Range(1, 10000));
  tour->add_option("--seconds", o.seconds, "Windowed: close after this many seconds");
  app.require_subcommand(0, 1);
  CLI11_PARSE(app, argc, argv);
  o.overlay = !noOverlay;
  const std::string command = app.got_subcommand(frame) ? "frame" : "tour";
  try {
    return run(command, o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "edelweiss: %s\n", e.what());
    return 1;
  }
}
