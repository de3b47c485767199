// Shadow pass. Reads: the scene's items that cast shadows and the light's view (fitShadowFrustum).
// Writes: Shadow.Depth, a square DEPTH32F map (2048 by default) seen from the point light through
// one perspective frustum looking down, fitted to the shadow casters' bounding spheres, so it holds
// every point they can shadow while they lie within 80 degrees of straight down (its widest,
// kMaxShadowHalfAngleDegrees); a cube map would add what lies beyond, the ceiling and the walls
// above the light, which no caster below the light can shadow. Only casters are drawn: the room's
// shell shadows nothing of itself. Slope-scaled polygon offset keeps lit surfaces from shadowing
// themselves.
// The static casters change only when the light or the scene does, so they are drawn once into
// Shadow.Static and kept; each frame copies it into Shadow.Depth and draws only the animated
// casters (the raptor) on top.
#pragma once
#include <span>

#include "draw_list.hpp"
#include "render_graph.hpp"
#include "scene.hpp"

namespace ew {

struct ShadowSettings {
  int size = 2048;
  float slopeScale = 2.0f;  // glPolygonOffset factor
  float units = 2.0f;       // glPolygonOffset units
  bool cacheStatic = true;  // false: every caster drawn every frame (for comparison)
};

struct ShadowStats {
  bool staticRedrawn = false;   // the last add() drew the static casters (else copied them)
  size_t staticCasters = 0, animatedCasters = 0;
};

class ShadowPass {
public:
  ShadowPass();
  TexId add(RenderGraph& graph, const LightView& light, std::span<const DrawItem> items);
  ShadowSettings settings;
  const ShadowStats& stats() const { return stats_; }

private:
  void draw(const DrawList& list, const LightView& light);
  gl::Program program_;
  GLint uLightViewProj_;
  InstanceBuffer instances_{"Shadow.Instances"};
  uint64_t cachedKey_ = 0;  // of the light and static casters Shadow.Static holds; 0 = none
  ShadowStats stats_;
};

}  // namespace ew
