#include "renderer.hpp"

namespace ew {

Renderer::Renderer(gl::Profiler::Mode timing) : graph(timing) {}

TexId Renderer::render(const Scene& scene, const Camera& camera, int width, int height, const ImDrawData* ui) {
  if (width <= 0 || height <= 0) return {};
  graph.setFrameSize(width, height);
  const FrameInputs frame = makeFrameInputs(scene, camera, width, height);
  const TexId shadowMap = shadow.add(graph, frame.lightView, scene.items);
  const GBufferOut g = gbuffer.add(graph, frame, scene.items);
  const TexId hdr = lighting.add(graph, g, shadowMap, frame);
  const BloomOut b = bloom.add(graph, hdr);
  const TexId out = overlay.add(graph, tonemap.add(graph, hdr, b.blurV), ui);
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
