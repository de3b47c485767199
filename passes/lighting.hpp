// Lighting pass. Reads: the G-buffer (texel by texel), Shadow.Depth through a comparison
// sampler, the camera and the light. Writes: Lighting.HDR (RGBA16F), linear radiance that is
// free to exceed 1 so bloom has something to find. Blinn-Phong with ambient and distance
// attenuation; the shadow term is 3x3 PCF and scales only the direct light.
#pragma once
#include <iterator>

#include "gbuffer.hpp"
#include "fullscreen.hpp"

namespace ew {

struct LightingSettings {
  float shadowBias = 0.0f;     // shadow-map depth units; the shadow pass's polygon offset does most
  float normalOffset = 0.02f;  // metres along the normal before the shadow lookup
};

class LightingPass {
public:
  LightingPass();
  // Without a shadow map (invalid `shadow`: shadows switched off) everything is lit.
  TexId add(RenderGraph& graph, const GBufferOut& gbuffer, TexId shadow, const FrameInputs& frame);
  LightingSettings settings;
  GLuint shadowSampler() const { return shadowSampler_.id(); }  // for tests of the PCF lookup

private:
  gl::Program program_;
  // Looked up once: by name, in the order add() sets them.
  static constexpr const char* kUniforms[] = {"u_invViewProj", "u_cameraPos",   "u_light.position", "u_light.color",
                                              "u_light.intensity", "u_light.attenuation", "u_ambient", "u_lightViewProj",
                                              "u_shadowBias", "u_normalOffset"};
  GLint uniforms_[std::size(kUniforms)];
  gl::Sampler shadowSampler_;
  gl::Texture noShadow_;  // 1x1 at depth 1: nothing in front of anything
  FullscreenTriangle triangle_{"Lighting.Triangle"};
};

}  // namespace ew
