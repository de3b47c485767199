// Tonemap. Reads: Lighting.HDR and the blurred bloom (Bloom.BlurV, sampled bilinearly up to full
// size). Writes: Tonemap.LDR (RGBA8), sRGB-encoded in the shader so the bytes are exactly what a
// PNG or the window shows: (hdr + strength * bloom) * exposure -> operator -> sRGB.
#pragma once
#include "fullscreen.hpp"
#include "render_graph.hpp"
#include "shading.hpp"

namespace ew {

struct TonemapSettings {
  float exposure = 1.0f;
  // The glow adds three times the light above the bloom threshold: at 1, a person hardly told the
  // tour's bloom stop on from off at full frame (1% of its pixels more than 8 levels apart; 4.5% at 3).
  float bloomStrength = 3.0f;
  Tonemap op = Tonemap::Aces;
};

class TonemapPass {
public:
  TonemapPass();
  // Without bloom (invalid `bloom`: bloom switched off) the frame is tonemapped as it is.
  TexId add(RenderGraph& graph, TexId hdr, TexId bloom);
  TonemapSettings settings;

private:
  gl::Program program_;
  GLint uExposure_, uBloomStrength_, uOperator_;
  FullscreenTriangle triangle_{"Tonemap.Triangle"};
  gl::Texture noBloom_;  // 1x1 black
};

}  // namespace ew
