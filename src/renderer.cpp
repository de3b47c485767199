#include "renderer.hpp"

namespace ew {

namespace {
bool* flag(Effects& e, std::string_view name) {
  if (name == "normal-map") return &e.normalMapping;
  if (name == "specular-map") return &e.specularMapping;
  if (name == "aniso") return &e.anisotropic;
  if (name == "culling") return &e.culling;
  if (name == "animation") return &e.animation;
  if (name == "bloom") return &e.bloom;
  if (name == "shadows") return &e.shadows;
  return nullptr;
}
}  // namespace

bool effectEnabled(const Effects& e, std::string_view name) {
  if (name == "parallax") return e.parallax != ParallaxMode::Off;
  if (name == "pom") return e.parallax == ParallaxMode::Occlusion;
  bool* f = flag(const_cast<Effects&>(e), name);
  return f && *f;
}

Effects withSwitches(Effects base, std::span<const std::pair<std::string, bool>> switches) {
  for (const auto& [name, on] : switches) setEffect(base, name, on);
  return base;
}

bool setEffect(Effects& e, std::string_view name, bool on) {
  if (name == "parallax") {
    e.parallax = on ? (e.parallax == ParallaxMode::Off ? ParallaxMode::Occlusion : e.parallax) : ParallaxMode::Off;
    return true;
  }
  if (name == "pom") {
    e.parallax = on ? ParallaxMode::Occlusion : (e.parallax == ParallaxMode::Off ? ParallaxMode::Off : ParallaxMode::Offset);
    return true;
  }
  bool* f = flag(e, name);
  if (f) *f = on;
  return f != nullptr;
}

std::string describeEffects(const Effects& e) {
  std::string out;
  for (const char* n : kEffectNames) out += std::string(out.empty() ? "" : ", ") + n + (effectEnabled(e, n) ? " on" : " off");
  return out;
}

Renderer::Renderer(gl::Profiler::Mode timing) : graph(timing) {}

TexId Renderer::render(Scene& scene, const Camera& camera, int width, int height, const OverlayBuilder& ui, double seconds) {
  if (width <= 0 || height <= 0) return {};
  graph.setFrameSize(width, height);
  gbuffer.settings.normalMapping = effects.normalMapping;
  gbuffer.settings.specularMapping = effects.specularMapping;
  gbuffer.settings.parallax = effects.parallax;
  gbuffer.settings.anisotropy = effects.anisotropic ? 16.0f : 1.0f;
  gbuffer.settings.culling = effects.culling;
  scene.animate(effects.animation ? seconds : 0.0);

  const FrameInputs frame = makeFrameInputs(scene, camera, width, height);
  const TexId shadowMap = effects.shadows ? shadow.add(graph, frame.lightView, scene.items) : TexId{};
  const GBufferOut g = gbuffer.add(graph, frame, scene.items);
  const TexId hdr = lighting.add(graph, g, shadowMap, frame);
  const TexId glow = effects.bloom ? bloom.add(graph, hdr).blurV : TexId{};
  const TexId tonemapped = tonemap.add(graph, hdr, glow);
  const TexId ldr = view ? view(graph, frame, tonemapped) : tonemapped;
  if (graph.profiler().mode() == gl::Profiler::Mode::GpuQuery) graph.profiler().collect(false);
  const TexId out = ui ? overlay.add(graph, ldr, ui()) : ldr;
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  graph.profiler().collect(false);
  return out;
}

void Renderer::present(TexId ldr, int w, int h) {
  if (!ldr.valid() || w <= 0 || h <= 0) return;
  const glm::ivec2 s = graph.size(ldr);
  glBlitNamedFramebuffer(graph.framebuffer("Present.FB", {ldr}), 0, 0, 0, s.x, s.y, 0, 0, w, h,
                         GL_COLOR_BUFFER_BIT, GL_NEAREST);
}

}  // namespace ew
