#include "bloom.hpp"

#include "common/bindings.h"
#include "gl/shader.hpp"
#include "shading.hpp"

namespace ew {

BloomPass::BloomPass()
    : bright_(buildProgram("Bloom.BrightProgram",
                           {{GL_VERTEX_SHADER, "common/fullscreen.vert"}, {GL_FRAGMENT_SHADER, "bloom/bright.frag"}})),
      blur_(buildProgram("Bloom.BlurProgram",
                         {{GL_VERTEX_SHADER, "common/fullscreen.vert"}, {GL_FRAGMENT_SHADER, "bloom/blur.frag"}})),
      uThreshold_(requireUniform(bright_, "u_threshold")),
      uKnee_(requireUniform(bright_, "u_knee")),
      uWeights_(requireUniform(blur_, "u_weights")),
      uDirection_(requireUniform(blur_, "u_direction")) {}

static_assert(BLOOM_DOWNSAMPLE == 4, "Bloom.* are SizeRule::Quarter");

BloomOut BloomPass::add(RenderGraph& graph, TexId hdr) {
  auto scope = graph.pass("Bloom");
  BloomOut out;
  out.bright = graph.texture("Bloom.Bright", {GL_RGBA16F, SizeRule::Quarter});
  out.blurH = graph.texture("Bloom.BlurH", {GL_RGBA16F, SizeRule::Quarter});
  out.blurV = graph.texture("Bloom.BlurV", {GL_RGBA16F, SizeRule::Quarter});
  const glm::ivec2 size = graph.size(out.bright);
  glViewport(0, 0, size.x, size.y);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_BLEND);

  glBindFramebuffer(GL_FRAMEBUFFER, graph.framebuffer("Bloom.BrightFB", {out.bright}));
  glProgramUniform1f(bright_.id(), uThreshold_, settings.threshold);
  glProgramUniform1f(bright_.id(), uKnee_, settings.knee);
  glBindTextureUnit(TEX_SOURCE, graph.glName(hdr));
  glUseProgram(bright_.id());
  triangle_.draw();

  const auto w = gaussianWeights5(settings.sigma);
  const GLuint b = blur_.id();
  glProgramUniform1fv(b, uWeights_, 3, w.data());
  glUseProgram(b);
  const struct { TexId from, to; int dx, dy; const char* fb; } steps[] = {
      {out.bright, out.blurH, 1, 0, "Bloom.BlurHFB"}, {out.blurH, out.blurV, 0, 1, "Bloom.BlurVFB"}};
  for (const auto& s : steps) {
    glBindFramebuffer(GL_FRAMEBUFFER, graph.framebuffer(s.fb, {s.to}));
    glProgramUniform2i(b, uDirection_, s.dx, s.dy);
    glBindTextureUnit(TEX_SOURCE, graph.glName(s.from));
    triangle_.draw();
  }
  return out;
}

}  // namespace ew
