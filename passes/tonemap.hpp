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
  float bloomStrength = 1.0f;  // the glow adds as much light again as the part above the threshold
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
