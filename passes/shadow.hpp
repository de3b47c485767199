// Shadow pass. Reads: the draw list and the light's view (fitShadowFrustum). Writes:
// Shadow.Depth, a square DEPTH32F map (2048 by default) seen from the point light through one
// perspective frustum looking down, fitted to the shadow casters, so it holds every point they can
// shadow; a cube map would add the ceiling and the walls above the light, which nothing shadows.
// Only casters are drawn: the room's shell shadows nothing of itself. Slope-scaled polygon offset
// keeps lit surfaces from shadowing themselves.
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
