#include "lighting.hpp"

#include <glm/gtc/type_ptr.hpp>

#include "common/bindings.h"
#include "gl/shader.hpp"

namespace ew {

LightingPass::LightingPass()
    : program_(buildProgram("Lighting.Program", {{GL_VERTEX_SHADER, "common/fullscreen.vert"},
                                                 {GL_FRAGMENT_SHADER, "lighting/lighting.frag"}})),
      shadowSampler_(gl::createSampler("Lighting.ShadowSampler")),
      noShadow_(gl::createTexture(GL_TEXTURE_2D, "Lighting.NoShadow")) {
  const float one = 1.0f;
  glTextureStorage2D(noShadow_.id(), 1, GL_DEPTH_COMPONENT32F, 1, 1);
  glTextureSubImage2D(noShadow_.id(), 0, 0, 0, 1, 1, GL_DEPTH_COMPONENT, GL_FLOAT, &one);
  for (size_t i = 0; i < std::size(kUniforms); ++i) uniforms_[i] = requireUniform(program_, kUniforms[i]);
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

  for (const auto& c : kGBufferChannels) glBindTextureUnit(static_cast<GLuint>(c.binding), graph.glName(g.channel(c.name)));
  glBindTextureUnit(TEX_SHADOW_DEPTH, shadow.valid() ? graph.glName(shadow) : noShadow_.id());
  glBindSampler(TEX_SHADOW_DEPTH, shadowSampler_.id());

  const GLuint p = program_.id();
  const GLint* u = uniforms_;
  glProgramUniformMatrix4fv(p, u[0], 1, GL_FALSE, glm::value_ptr(frame.invViewProj));
  glProgramUniform3fv(p, u[1], 1, glm::value_ptr(frame.cameraPos));
  glProgramUniform3fv(p, u[2], 1, glm::value_ptr(frame.light.position));
  glProgramUniform3fv(p, u[3], 1, glm::value_ptr(frame.light.color));
  glProgramUniform1f(p, u[4], frame.light.intensity);
  glProgramUniform3fv(p, u[5], 1, glm::value_ptr(frame.light.attenuation));
  glProgramUniform3fv(p, u[6], 1, glm::value_ptr(frame.ambient));
  glProgramUniformMatrix4fv(p, u[7], 1, GL_FALSE, glm::value_ptr(frame.lightView.viewProj));
  glProgramUniform1f(p, u[8], settings.shadowBias);
  glProgramUniform1f(p, u[9], settings.normalOffset);
  glUseProgram(p);
  triangle_.draw();
  glBindSampler(TEX_SHADOW_DEPTH, 0);
  return hdr;
}

}  // namespace ew
