#include "tonemap.hpp"

#include "common/bindings.h"
#include "gl/shader.hpp"

namespace ew {

TonemapPass::TonemapPass()
    : program_(buildProgram("Tonemap.Program", {{GL_VERTEX_SHADER, "common/fullscreen.vert"},
                                                {GL_FRAGMENT_SHADER, "tonemap/tonemap.frag"}})),
      uExposure_(requireUniform(program_, "u_exposure")),
      uBloomStrength_(requireUniform(program_, "u_bloomStrength")),
      uOperator_(requireUniform(program_, "u_operator")),
      noBloom_(gl::createTexture(GL_TEXTURE_2D, "Tonemap.NoBloom")) {
  const float black[4] = {0, 0, 0, 1};
  glTextureStorage2D(noBloom_.id(), 1, GL_RGBA16F, 1, 1);
  glTextureSubImage2D(noBloom_.id(), 0, 0, 0, 1, 1, GL_RGBA, GL_FLOAT, black);
}

TexId TonemapPass::add(RenderGraph& graph, TexId hdr, TexId bloom) {
  auto scope = graph.pass("Tonemap");
  const TexId ldr = graph.texture("Tonemap.LDR", {GL_RGBA8, SizeRule::Full});
  glBindFramebuffer(GL_FRAMEBUFFER, graph.framebuffer("Tonemap.FB", {ldr}));
  const glm::ivec2 size = graph.size(ldr);
  glViewport(0, 0, size.x, size.y);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_BLEND);
  const GLuint p = program_.id();
  glProgramUniform1f(p, uExposure_, settings.exposure);
  glProgramUniform1f(p, uBloomStrength_, bloom.valid() ? settings.bloomStrength : 0.0f);
  glProgramUniform1i(p, uOperator_, static_cast<int>(settings.op));
  glBindTextureUnit(TEX_SOURCE, graph.glName(hdr));
  glBindTextureUnit(TEX_BLOOM, bloom.valid() ? graph.glName(bloom) : noBloom_.id());
  glUseProgram(p);
  triangle_.draw();
  return ldr;
}

}  // namespace ew
