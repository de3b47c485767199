// edelweiss: the one executable. `tour` flies the museum tour (assets/tour.txt) in a window when
// there is a display, or headless into numbered PNGs and an MP4, or dumps one of its frames into
// an EXR; `sheet` writes one labelled frame per tour stop into a contact sheet; `frame` renders
// frames and writes the last as an image.
#include <CLI/CLI.hpp>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <glm/gtc/constants.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <optional>

#include <unistd.h>

#include "capture.hpp"
#include "debug_views/exr_dump.hpp"
#include "debug_views/inspector.hpp"
#include "gl/context.hpp"
#include "gl/shader.hpp"
#include "image_io.hpp"
#include "gltf_scene.hpp"
#include "mesh_format.hpp"
#include "renderer.hpp"
#include "tour.hpp"
#include "ui.hpp"
#include "video.hpp"

namespace {

struct Options {
  bool headless = false, stats = false, overlay = true, glDebug = false;
  int width = 1280, height = 720;
  float exposure = 1.0f;
  std::string tonemap = "aces";
  std::string out, model, capture;
  std::string scene = "museum", assets = EDELWEISS_ASSET_DIR;
  std::vector<std::string> enable, disable;
  double time = 0.0;
  std::vector<float> eye, look;
  int frames = 0;
  double seconds = 0;
  std::string tour = EDELWEISS_TOUR_FILE, stop;
  int fps = 30, columns = 5;
  std::string view, dumpExr;  // debug view and EXR dumps (debug_views/)
  std::vector<int> probe;
  int dumpFrame = -1;  // tour --dump-exr: which frame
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
void pollEffectKeys(ew::gl::Context& context, ew::Effects& effects) {
  for (size_t i = 0; i < std::size(ew::kEffectNames); ++i)
    if (context.pressed(GLFW_KEY_1 + static_cast<int>(i)))
      ew::setEffect(effects, ew::kEffectNames[i], !ew::effectEnabled(effects, ew::kEffectNames[i]));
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

// The stops the tour shows: all of them, or the one --stop names.
std::vector<size_t> chosenStops(const ew::Tour& tour, const std::string& stop) {
  std::vector<size_t> stops;
  for (size_t i = 0; i < tour.stops.size(); ++i)
    if (stop.empty() || tour.stops[i].name == stop) stops.push_back(i);
  if (stops.empty()) {
    std::string names;
    for (const ew::TourStop& s : tour.stops) names += (names.empty() ? "" : ", ") + s.name;
    throw std::runtime_error("the tour has no stop '" + stop + "' (" + names + ")");
  }
  return stops;
}

// The headless tour's frames, as tour times at --fps: the whole loop, or the dwell of the one stop
// --stop names; --frames keeps the first so many, --seconds those of its first so many seconds
// (meant for the window, it holds for a tour that went headless without a display too).
std::vector<double> tourFrameTimes(const ew::TourPath& path, const ew::Tour& tour, const std::vector<size_t>& stops, const Options& o) {
  const double begin = o.stop.empty() ? 0.0 : path.dwellStart(stops[0]);
  const double length = o.stop.empty() ? path.duration() : tour.stops[stops[0]].dwell;
  std::vector<double> times;
  for (int f = 0; f < static_cast<int>(std::ceil(length * o.fps - 1e-9)); ++f) times.push_back(begin + f / static_cast<double>(o.fps));
  if (o.frames > 0 && static_cast<size_t>(o.frames) < times.size()) times.resize(static_cast<size_t>(o.frames));
  if (o.seconds > 0)  // the first frame stays: a --seconds under the tolerance left none (ffmpeg failed)
    while (times.size() > 1 && times.back() - begin >= o.seconds - 1e-9) times.pop_back();
  return times;
}

int run(const std::string& command, const Options& o) {
  ew::Tonemap op;
  if (!ew::parseTonemap(o.tonemap, op))
    throw std::runtime_error("unknown tonemap operator '" + o.tonemap + "' (linear, reinhard, aces)");
  std::string error;
  if (command != "tour" && !o.out.empty() && !ew::checkOutputPath(o.out, error)) throw std::runtime_error(error);
  if (!o.dumpExr.empty() && !std::filesystem::is_directory(o.dumpExr))
    throw std::runtime_error("--dump-exr " + o.dumpExr + ": the directory does not exist");
  std::unique_ptr<ew::RenderDocCapture> capture;  // --capture: RenderDoc records the last frame
  if (!o.capture.empty() && !(capture = ew::RenderDocCapture::attach(o.capture, error))) throw std::runtime_error(error);
  // The tour file is read before anything slow, so a bad one is reported at once.
  ew::Tour tour;
  if (command != "frame" && !ew::loadTour(o.tour, ew::kEffectNames, tour, error)) throw std::runtime_error(error);
  const std::vector<size_t> stops = command == "frame" ? std::vector<size_t>{} : chosenStops(tour, o.stop);
  std::optional<ew::TourPath> tourPath;  // the tour and the sheet only
  if (!tour.stops.empty()) tourPath.emplace(tour);
  const bool tourDump = command == "tour" && !o.dumpExr.empty();  // one headless frame into an EXR
  const std::vector<double> times = command == "tour" ? tourFrameTimes(*tourPath, tour, stops, o) : std::vector<double>{};
  if (tourDump && static_cast<size_t>(o.dumpFrame) >= times.size())
    throw std::runtime_error("--frame " + std::to_string(o.dumpFrame) + ": the " + (o.stop.empty() ? "tour" : "stop '" + o.stop + "'") +
                             " has " + std::to_string(times.size()) + " frames at --fps " + std::to_string(o.fps) + ", 0 to " +
                             std::to_string(times.size() - 1));

  // The headless tour's directory, made before the scene loads when the run is known to need it,
  // so a bad --out costs no waiting.
  const auto tourOutDir = [&] {
    const std::filesystem::path dir = o.out.empty() ? "tour" : o.out;
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (!std::filesystem::is_directory(dir)) throw std::runtime_error("--out " + dir.string() + ": cannot create the directory");
    return dir;
  };
  if (command == "tour" && !tourDump && (o.headless || !o.out.empty())) tourOutDir();

  ew::gl::ContextOptions co;
  co.headless = o.headless || command == "sheet" || tourDump;
  co.debug = o.glDebug;
  co.width = o.width;
  co.height = o.height;
  auto context = ew::gl::Context::create(co);
  if (!context->fallback().empty()) std::fprintf(stderr, "edelweiss: %s\n", context->fallback().c_str());
  const bool windowed = context->window() != nullptr;
  std::fprintf(stderr, "edelweiss: %s on %s\n", context->renderer().c_str(), context->platform().c_str());

  ew::Renderer renderer(context->softwareRenderer() ? ew::gl::Profiler::Mode::CpuSync : ew::gl::Profiler::Mode::GpuQuery);
  renderer.tonemap.settings.exposure = o.exposure;
  renderer.tonemap.settings.op = op;
  applyEffects(renderer.effects, o.disable, false);
  applyEffects(renderer.effects, o.enable, true);
  ew::Effects userEffects = renderer.effects;  // what the tour's stops switch on top of
  double loadSeconds = 0;
  ew::Scene scene = loadScene(o.model.empty() ? o.scene : "test-room", o.assets, loadSeconds);
  if (!o.model.empty()) placeModel(scene, o.model);
  if (o.eye.size() == 3) scene.camera.position = {o.eye[0], o.eye[1], o.eye[2]};
  if (o.look.size() == 3) scene.camera.target = {o.look[0], o.look[1], o.look[2]};
  // A tour that strays outside a closed room (its shell casts no shadow) or into an object still
  // plays, as a user may want such a view; one line names each stop or flight where it does.
  if (tourPath && std::any_of(scene.items.begin(), scene.items.end(), [](const ew::DrawItem& i) { return !i.castsShadow; })) {
    std::vector<glm::vec4> spheres;
    for (const ew::DrawItem& item : scene.items)
      if (item.castsShadow) {
        const ew::BoundingSphere b = ew::worldBounds(item);
        spheres.emplace_back(b.center, b.radius);
      }
    for (const std::string& line : ew::strayingPoses(tour, *tourPath, scene.room.min, scene.room.max, spheres, 0.1f))
      std::fprintf(stderr, "edelweiss: warning: %s: %s\n", o.tour.c_str(), line.c_str());
  }
  ew::Ui ui(context->window());
  ew::UiInfo info;
  info.title = scene.name;
  info.renderer = context->renderer();
  info.platform = context->platform();
  info.profiler = &renderer.graph.profiler();
  ew::Inspector inspector(renderer, info, windowed);
  inspector.settings().exposure = o.exposure;
  inspector.select(o.view);

  // An EXR gets the linear HDR frame (Lighting.HDR); anything else the displayed sRGB image.
  const auto write = [&](ew::TexId ldr, const std::filesystem::path& path, bool quiet = false) {
    const bool ok = path.extension() == ".exr"
                        ? ew::writeImage(path, ew::readbackHDR(renderer.graph, renderer.graph.find("Lighting.HDR")), error)
                        : ew::writeImage(path, ew::readbackLDR(renderer.graph, ldr), error);
    if (!ok) throw std::runtime_error(error);
    if (!quiet) std::fprintf(stderr, "edelweiss: wrote %s\n", path.c_str());
  };
  // The overlay's lines: what the last frame drew, the textures, the switches (with their keys).
  const auto describe = [&] {
    const ew::GBufferStats& g = renderer.gbuffer.stats();
    info.lines = {std::to_string(g.drawn) + " drawn, " + std::to_string(g.culled) + " culled, " + std::to_string(g.drawCalls) +
                      " draw calls",
                  "textures " + mib(scene.textureBytes()) + " (as RGBA8 " + mib(scene.textureRgba8Bytes()) + ")"};
    // The switches: with their keys in the window; headless, for a frame's overlay, without.
    std::string keys;
    for (size_t i = 0; i < std::size(ew::kEffectNames); ++i)
      keys += (windowed ? std::to_string(i + 1) : "") + (ew::effectEnabled(renderer.effects, ew::kEffectNames[i]) ? "+" : "-") +
              ew::kEffectNames[i] + (i + 1 < std::size(ew::kEffectNames) ? "  " : "");
    if (windowed || command == "frame") info.lines.push_back(keys);
  };
  // Headless, the tour's frames and the sheet show the counts only at the stops that say `counts`
  // (they would cover much of a small frame), and a debug view none (it is the picture); the
  // window always.
  bool countsShown = true;
  const auto frame = [&](const ew::Camera& camera, int w, int h, float dt, double seconds) {
    const auto overlay = [&] {
      if (countsShown && (windowed || !inspector.viewShown())) describe();
      else info.lines.clear();
      return ui.build(info, w, h, dt);
    };
    return o.overlay ? renderer.render(scene, camera, w, h, overlay, seconds) : renderer.render(scene, camera, w, h, nullptr, seconds);
  };
  const auto tourFrame = [&](double t, const ew::TourPose& pose, int w, int h, float dt) {
    renderer.effects = ew::withSwitches(userEffects, pose.switches);
    info.label = pose.label;
    inspector.tour = {tour.stops[static_cast<size_t>(pose.stop)].name, pose.dwelling, t};
    info.labelAlpha = pose.labelAlpha;
    countsShown = windowed || pose.counts;
    return frame(scene.tourCamera(pose.eye, pose.look), w, h, dt, t);
  };

  if (command == "frame") {
    // A capture is of a frame after one that made the graph's textures and framebuffers:
    // RenderDoc 1.24 replayed a frame that creates them as another picture (the test room's
    // G-buffer halves of flat colour), and the frame after it exactly (tools.renderdoc_capture).
    const int frames = std::max(o.frames, capture ? 2 : 1);
    ew::TexId ldr;
    for (int i = 0; i < frames; ++i) {
      if (capture && i + 1 == frames) capture->begin();
      ldr = frame(scene.camera, o.width, o.height, 1.0f / 60.0f, o.time);
      if (windowed) {
        renderer.present(ldr, o.width, o.height);
        context->swapBuffers();
        glfwPollEvents();
      }
    }
    if (capture) {
      if (!capture->end(error)) throw std::runtime_error(error);
      std::fprintf(stderr, "edelweiss: wrote %s\n", o.capture.c_str());
    }
    renderer.graph.profiler().collect(true);
    if (!o.out.empty() && ldr.valid()) write(ldr, o.out);
    if (o.probe.size() == 2) std::printf("%s\n", inspector.probe(o.probe[0], o.probe[1]).dump(2).c_str());
    if (!o.dumpExr.empty()) std::fprintf(stderr, "edelweiss: wrote %s\n", inspector.dumpExr(ew::exrDumpPath(o.dumpExr, frames - 1, ""), frames - 1).c_str());
  } else if (command == "sheet") {  // one labelled frame per stop, where its effect shows (switched on)
    info.details = false;
    std::vector<ew::Image8> tiles;
    for (size_t k : stops) {
      const double t = tourPath->showcase(k);
      tourFrame(t, tourPath->at(t), o.width, o.height, 1.0f / 30.0f);
      tiles.push_back(ew::readbackLDR(renderer.graph, renderer.graph.find(o.overlay ? "Overlay.LDR" : "Tonemap.LDR")));
    }
    const std::filesystem::path out = o.out.empty() ? "sheet.png" : o.out;
    if (!ew::writeImage(out, ew::tileImages(tiles, o.columns), error)) throw std::runtime_error(error);
    std::fprintf(stderr, "edelweiss: wrote %s (%zu stops)\n", out.c_str(), tiles.size());
  } else if (tourDump) {  // frame N (--frame) of the headless tour into DIR/frame_NNNNN.exr
    // Frame N alone, at its time and pose: nothing of a frame depends on the frames before it (the
    // animation is a function of the clock, the shadow map's static copy is redrawn whenever
    // what it holds changes, and the dump leaves out the textures this frame did not draw), so it
    // is the frame the whole run would have drawn (Dump.ATourFrameDrawnAloneIsTheWholeRunsFrame).
    info.details = false;
    const size_t f = static_cast<size_t>(o.dumpFrame);
    const ew::TourPose pose = tourPath->at(times[f]);
    tourFrame(times[f], pose, o.width, o.height, 1.0f / static_cast<float>(o.fps));
    std::fprintf(stderr, "edelweiss: frame %zu (of 0 to %zu) at %.2f s, %s '%s'\n", f, times.size() - 1, times[f],
                 pose.dwelling ? "at" : "flying to", tour.stops[static_cast<size_t>(pose.stop)].name.c_str());
    renderer.graph.profiler().collect(true);
    const int number = static_cast<int>(f);
    std::fprintf(stderr, "edelweiss: wrote %s\n", inspector.dumpExr(ew::exrDumpPath(o.dumpExr, number, ""), number).c_str());
  } else if (!windowed) {  // headless tour: numbered PNGs at a fixed step, then an MP4
    info.details = false;  // the per-pass times would cover a small frame; --stats prints them
    const std::filesystem::path dir = tourOutDir();
    std::error_code ec;
    for (const auto& entry : std::filesystem::directory_iterator(dir))  // a longer run's frames would join the video
      if (entry.path().filename().string().starts_with("frame_") && entry.path().extension() == ".png") std::filesystem::remove(entry.path(), ec);
    const bool tty = isatty(fileno(stderr));
    for (size_t f = 0; f < times.size(); ++f) {
      const ew::TourPose pose = tourPath->at(times[f]);
      const ew::TexId ldr = tourFrame(times[f], pose, o.width, o.height, 1.0f / static_cast<float>(o.fps));
      char name[32];
      std::snprintf(name, sizeof name, "frame_%05zu.png", f);
      write(ldr, dir / name, true);
      if (tty || f + 1 == times.size() || f % 100 == 0)
        std::fprintf(stderr, "%sedelweiss: frame %zu/%zu at %.2f s, %s '%s'%s", tty ? "\r" : "", f + 1, times.size(), times[f],
                     pose.dwelling ? "at" : "flying to", tour.stops[static_cast<size_t>(pose.stop)].name.c_str(), tty ? "   " : "\n");
    }
    if (tty) std::fprintf(stderr, "\n");
    std::fprintf(stderr, "edelweiss: wrote %zu frames to %s\n", times.size(), dir.c_str());
    const std::filesystem::path mp4 = dir / (o.stop.empty() ? "tour.mp4" : o.stop + ".mp4");
    if (const std::filesystem::path ffmpeg = ew::findFfmpeg(); ffmpeg.empty()) {
      std::fprintf(stderr, "edelweiss: no ffmpeg on PATH (Debian package ffmpeg), so no %s\n", mp4.c_str());
    } else {
      if (!ew::encodeVideo(ffmpeg, dir / "frame_%05d.png", o.fps, mp4, error)) throw std::runtime_error(error);
      std::fprintf(stderr, "edelweiss: wrote %s\n", mp4.c_str());
    }
    renderer.graph.profiler().collect(true);
  } else {  // windowed tour, in real time and looping: Escape quits, Space pauses, arrows jump between stops
    bool shownOnce = false;
    double t = o.stop.empty() ? 0.0 : tourPath->dwellStart(stops[0]), shown = 0.0;
    bool paused = false;
    const auto start = std::chrono::steady_clock::now();
    auto last = start;
    const int keys[4] = {GLFW_KEY_ESCAPE, GLFW_KEY_SPACE, GLFW_KEY_LEFT, GLFW_KEY_RIGHT};
    while (!context->shouldClose()) {
      glfwPollEvents();
      pollEffectKeys(*context, userEffects);
      inspector.poll(*context);
      bool pressed[4];
      for (int k = 0; k < 4; ++k) pressed[k] = context->pressed(keys[k]);
      if (pressed[0]) break;
      // One line per key, so that a user (and tests/window_keys.sh) can follow what happened.
      if (pressed[1]) {
        paused = !paused;
        std::fprintf(stderr, "edelweiss: %s at %.2f s\n", paused ? "paused" : "playing", t);
      }
      if (pressed[2] || pressed[3]) {  // to the start of this stop's dwell, the previous or the next
        const ew::TourPose pose = tourPath->at(t);
        const size_t n = tourPath->stops(), here = static_cast<size_t>(pose.stop);
        const size_t to = pressed[3] ? (pose.dwelling ? here + 1 : here) % n : (here + n - 1) % n;
        t = tourPath->dwellStart(to);
        std::fprintf(stderr, "edelweiss: to stop '%s'\n", tour.stops[to].name.c_str());
      }
      const auto now = std::chrono::steady_clock::now();
      const float elapsed = std::chrono::duration<float>(now - last).count();
      last = now;
      shown += elapsed;
      if (o.seconds > 0 && shown > o.seconds) break;
      // A stall does not skip part of the tour (advanceTourClock): under load the first frame's
      // shader compiles took seconds, and the keys test's Right landed a stop further on.
      const float dt = std::min(elapsed, static_cast<float>(ew::kMaxTourStep));
      if (!paused) t = ew::advanceTourClock(t, elapsed, tourPath->duration());
      int w = 0, h = 0;
      context->framebufferSize(w, h);
      if (w <= 0 || h <= 0) {  // minimised: nothing to draw into
        glfwWaitEventsTimeout(0.1);
        continue;
      }
      const ew::TexId ldr = tourFrame(t, tourPath->at(t), w, h, dt);
      renderer.present(ldr, w, h);
      context->swapBuffers();
      if (!shownOnce) {  // the window is on screen now (its map request went out with the first frame at the latest)
        shownOnce = true;
        std::fprintf(stderr, "edelweiss: playing the tour (Escape quits, Space pauses, Left and Right jump between stops, 1-9 "
                             "switch effects, V G C P X inspect)\n");
      }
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
  // Past a file-size limit (ulimit -f) a write then fails with EFBIG, which every writer reports
  // and cleans up after, instead of SIGXFSZ killing us with a temporary file left behind.
  std::signal(SIGXFSZ, SIG_IGN);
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
  frame->add_option("--capture", o.capture, "Capture the last frame (at least the second) into this RenderDoc .rdc file (run under RenderDoc)");
  frame->add_option("--frames", o.frames, "How many frames to render (default 1)")->check(CLI::Range(1, 100000));
  frame->add_option("--view", o.view, "Show a debug view: a buffer (GBuffer.Normal, GBuffer.Depth:raw, ...), grid, or split:NAME");
  frame->add_option("--probe", o.probe, "Print every buffer at pixel X,Y (from the top left) as JSON")->delimiter(',')->expected(2);
  frame->add_option("--dump-exr", o.dumpExr, "Write every buffer of the last frame into DIR/frame_NNNNN.exr");
  auto* tour = app.add_subcommand("tour", "Fly the museum tour: in a window, or headless into PNGs and an MP4");
  tour->add_option("--out", o.out, "Headless: directory for the frames and the video (default ./tour)");
  tour->add_option("--fps", o.fps, "Headless: frames per second of tour time (default 30)")->check(CLI::Range(1, 240));
  tour->add_option("--frames", o.frames, "Headless: stop after this many frames")->check(CLI::Range(1, 1000000));
  tour->add_option("--seconds", o.seconds, "Close after this many seconds (headless: of tour time)")->check([](const std::string& v) {
    // CLI11's own PositiveNumber names a range up to DBL_MAX in 300 digits.
    char* end = nullptr;
    const double x = std::strtod(v.c_str(), &end);
    return end != v.c_str() && *end == '\0' && x > 0.0 && std::isfinite(x) ? std::string() : "needs a positive number of seconds, not '" + v + "'";
  });
  auto* tourDump = tour->add_option("--dump-exr", o.dumpExr, "Headless: write every buffer of frame --frame into DIR/frame_NNNNN.exr "
                                                               "(no PNGs)");
  auto* dumpFrame = tour->add_option("--frame", o.dumpFrame, "With --dump-exr: the frame, numbered as the PNGs (0 = the first; at --fps)")
                        ->check(CLI::NonNegativeNumber);
  tourDump->needs(dumpFrame);
  dumpFrame->needs(tourDump);
  auto* sheet = app.add_subcommand("sheet", "Write a contact sheet: one labelled frame per tour stop");
  sheet->add_option("--out", o.out, "The image to write (default sheet.png)");
  sheet->add_option("--columns", o.columns, "Frames per row (default 5)")->check(CLI::Range(1, 100));
  for (CLI::App* c : {tour, sheet}) {
    c->add_option("--tour", o.tour, "The tour file (default: the source tree's assets/tour.txt)");
    c->add_option("--stop", o.stop, "Only this stop (its dwell)")->check([](const std::string& v) {
      return v.empty() ? std::string("needs a stop's name") : std::string();
    });
  }
  app.require_subcommand(0, 1);
  CLI11_PARSE(app, argc, argv);
  o.overlay = !noOverlay;
  const std::string command = app.got_subcommand(frame) ? "frame" : app.got_subcommand(sheet) ? "sheet" : "tour";
  if (command == "sheet" && app.count("--width") == 0 && app.count("--height") == 0) {  // tiles, not frames
    o.width = 384;
    o.height = 216;
  }
  try {
    return run(command, o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "edelweiss: %s\n", e.what());
    return 1;
  }
}
