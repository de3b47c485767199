// The frame, in order: Shadow -> GBuffer -> Lighting -> Bloom -> Tonemap -> Overlay. The
// renderer owns the passes and the graph; one call renders one frame at the size asked for.
#pragma once
#include "bloom.hpp"
#include "gbuffer.hpp"
#include "lighting.hpp"
#include "overlay.hpp"
#include "shadow.hpp"
#include "tonemap.hpp"

namespace ew {

class Renderer {
public:
  explicit Renderer(gl::Profiler::Mode timing);
  // Renders one frame; returns the image to show: Overlay.LDR with an overlay, else Tonemap.LDR.
  // Returns an invalid TexId (and draws nothing) when the size is 0 either way (a minimised window).
  TexId render(const Scene& scene, const Camera& camera, int width, int height, const ImDrawData* overlay);
  // Copies the image render() returned to the default framebuffer (the window).
  void present(TexId ldr, int windowWidth, int windowHeight);

  RenderGraph graph;
  ShadowPass shadow;
  GBufferPass gbuffer;
  LightingPass lighting;
  BloomPass bloom;
  TonemapPass tonemap;
  OverlayPass overlay;
};

}  // namespace ew
