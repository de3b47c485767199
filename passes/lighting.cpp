#include "lighting.hpp"

#include <glm/gtc/type_ptr.hpp>

#include "common/bindings.h"
#include "gl/shader.hpp"

namespace ew {

LightingPass::LightingPass()
    : program_(buildProgram("Lighting.Program", {{GL_VERTEX_SHADER, "common/fullscreen.vert"},
                                                 {GL_FRAGMENT_SHADER, "lighting/lighting.frag"}})),
      shadowSampler_(gl::createSampler("Lighting.ShadowSampler")) {
  const GLuint s = shadowSampler_.id();
  glSamplerParameteri(s, GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);
  glSamplerParameteri(s, GL_TEXTURE_COMPARE_FUNC, GL_LEQUAL);
  // Nearest, so every PCF tap is one comparison and the 3x3 result is exactly k/9.
  glSamplerParameteri(s, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glSamplerParameteri(s, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glSamplerParameteri(s, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glSamplerParameteri(s, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
}

TexId LightingPass::add(RenderGraph& graph, const GBufferOut& g, TexId shadow, const FrameInputs& frame) {
  auto scope = graph.pass("Lighting");
  const TexId hdr = graph.texture("Lighting.HDR", {GL_RGBA16F, SizeRule::Full});
  glBindFramebuffer(GL_FRAMEBUFFER, graph.framebuffer("Lighting.FB", {hdr}));
  const glm::ivec2 size = graph.size(hdr);
  glViewport(0, 0, size.x, size.y);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_BLEND);

  glBindTextureUnit(TEX_GBUFFER_ALBEDO, graph.glName(g.albedo));
  glBindTextureUnit(TEX_GBUFFER_NORMAL, graph.glName(g.normal));
  glBindTextureUnit(TEX_GBUFFER_SPECULAR, graph.glName(g.specular));
  glBindTextureUnit(TEX_GBUFFER_DEPTH, graph.glName(g.depth));
  glBindTextureUnit(TEX_SHADOW_DEPTH, graph.glName(shadow));
  glBindSampler(TEX_SHADOW_DEPTH, shadowSampler_.id());

  const GLuint p = program_.id();
  const auto loc = [p](const char* name) { return glGetUniformLocation(p, name); };
  glProgramUniformMatrix4fv(p, loc("u_invViewProj"), 1, GL_FALSE, glm::value_ptr(frame.invViewProj));
  glProgramUniform3fv(p, loc("u_cameraPos"), 1, glm::value_ptr(frame.cameraPos));
  glProgramUniform3fv(p, loc("u_light.position"), 1, glm::value_ptr(frame.light.position));
  glProgramUniform3fv(p, loc("u_light.color"), 1, glm::value_ptr(frame.light.color));
  glProgramUniform1f(p, loc("u_light.intensity"), frame.light.intensity);
  glProgramUniform3fv(p, loc("u_light.attenuation"), 1, glm::value_ptr(frame.light.attenuation));
  glProgramUniform3fv(p, loc("u_ambient"), 1, glm::value_ptr(frame.ambient));
  glProgramUniformMatrix4fv(p, loc("u_lightViewProj"), 1, GL_FALSE, glm::value_ptr(frame.lightView.viewProj));
  glProgramUniform1f(p, loc("u_shadowBias"), settings.shadowBias);
  glProgramUniform1f(p, loc("u_normalOffset"), settings.normalOffset);
  glUseProgram(p);
  triangle_.draw();
  glBindSampler(TEX_SHADOW_DEPTH, 0);
  return hdr;
}

}  // namespace ew
