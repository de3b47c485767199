// Shadow pass. Reads: the draw list and the light's view (fitShadowFrustum). Writes:
// Shadow.Depth, a square DEPTH32F map (2048 by default) seen from the point light through one
// perspective frustum looking down, which covers the whole floor of the closed room; a cube map
// would cover the ceiling too, which nothing shadows. Slope-scaled polygon offset keeps lit
// surfaces from shadowing themselves.
#pragma once
#include <span>

#include "render_graph.hpp"
#include "scene.hpp"

namespace ew {

struct ShadowSettings {
  int size = 2048;
  float slopeScale = 2.0f;  // glPolygonOffset factor
  float units = 2.0f;       // glPolygonOffset units
};

class ShadowPass {
public:
  ShadowPass();
  TexId add(RenderGraph& graph, const LightView& light, std::span<const DrawItem> items);
  ShadowSettings settings;

private:
  gl::Program program_;
  GLint uLightViewProj_, uModel_;
};

}  // namespace ew
