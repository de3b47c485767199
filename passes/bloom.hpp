// Bloom. Reads: Lighting.HDR. Writes, all at a quarter of the frame's size (rounded up):
// Bloom.Bright (the mean of each 4x4 block, bright-passed on luminance with a soft knee),
// Bloom.BlurH and Bloom.BlurV (a 5x5 Gaussian in two separable passes, 10 texel reads a pixel
// instead of 25); the tonemap pass adds Bloom.BlurV, upsampled bilinearly, back over the frame.
// Why a quarter: the glow reaches as far as the kernel times the downsampling. At half size the
// kernel spread a highlight over about 10 pixels, no wider than its own soft edge at 1280x720, so
// no one saw it; at a quarter it spreads 4 times as far for the same cost (the bright pass reads
// 16 pixels for each of a quarter as many texels, the blurs run on a quarter of the texels).
// Why the threshold and the knee: ACES shows HDR 1 at 80% of white, so what glows is what the
// frame shows as nearly white, as overexposed light does in a camera: in the museum the ceiling
// by the bare light (inverse-square falloff, assets/scene.json) and the highlights of its gold
// and bronze (a metal's Blinn-Phong lobe peaks at F0 (n + 8) / 8, 6 to 8 times a white diffuse
// surface's light). The knee fades the glow in over threshold -+ knee, so the smooth gradient
// around the ceiling's hot spot gets no visible edge where the glow starts.
#pragma once
#include "fullscreen.hpp"
#include "render_graph.hpp"

namespace ew {

struct BloomSettings {
  float threshold = 1.0f;  // luminance above which a pixel glows
  float knee = 0.5f;       // the glow fades in from threshold - knee to threshold + knee
  float sigma = 1.2f;      // of the 5-tap Gaussian, in quarter-resolution texels
};

struct BloomOut {
  TexId bright, blurH, blurV;
};

class BloomPass {
public:
  BloomPass();
  BloomOut add(RenderGraph& graph, TexId hdr);
  BloomSettings settings;

private:
  gl::Program bright_, blur_;
  GLint uThreshold_, uKnee_, uWeights_, uDirection_;
  FullscreenTriangle triangle_{"Bloom.Triangle"};
};

}  // namespace ew
