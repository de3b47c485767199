// Bloom. Reads: Lighting.HDR. Writes, all at half resolution: Bloom.Bright (the mean of each 2x2
// block, thresholded on luminance), Bloom.BlurH and Bloom.BlurV (a 5x5 Gaussian in two separable
// passes, 10 texel reads a pixel instead of 25). Half resolution doubles the glow's reach for a
// quarter of the cost; the tonemap pass adds Bloom.BlurV back over the frame.
#pragma once
#include "fullscreen.hpp"
#include "render_graph.hpp"

namespace ew {

struct BloomSettings {
  float threshold = 1.0f;  // luminance above which a pixel glows
  float sigma = 1.2f;      // of the 5-tap Gaussian, in half-resolution texels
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
  GLint uThreshold_, uWeights_, uDirection_;
  FullscreenTriangle triangle_{"Bloom.Triangle"};
};

}  // namespace ew
