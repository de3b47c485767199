#include "shadow.hpp"

#include <glm/gtc/type_ptr.hpp>

#include "gl/shader.hpp"

namespace ew {

ShadowPass::ShadowPass()
    : program_(buildProgram("Shadow.Program", {{GL_VERTEX_SHADER, "shadow/shadow.vert"},
                                               {GL_FRAGMENT_SHADER, "shadow/shadow.frag"}})),
      uLightViewProj_(requireUniform(program_, "u_lightViewProj")),
      uModel_(requireUniform(program_, "u_model")) {}

TexId ShadowPass::add(RenderGraph& graph, const LightView& light, std::span<const DrawItem> items) {
  auto scope = graph.pass("Shadow");
  const TexId depth = graph.texture("Shadow.Depth", {GL_DEPTH_COMPONENT32F, SizeRule::Fixed, settings.size, settings.size});
  const GLuint fb = graph.framebuffer("Shadow.FB", {}, depth);
  glBindFramebuffer(GL_FRAMEBUFFER, fb);
  glViewport(0, 0, settings.size, settings.size);
  const float one = 1.0f;
  glClearNamedFramebufferfv(fb, GL_DEPTH, 0, &one);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDepthMask(GL_TRUE);
  glDisable(GL_CULL_FACE);  // both sides cast: a mesh need not be closed
  glEnable(GL_POLYGON_OFFSET_FILL);
  glPolygonOffset(settings.slopeScale, settings.units);
  glUseProgram(program_.id());
  glProgramUniformMatrix4fv(program_.id(), uLightViewProj_, 1, GL_FALSE, glm::value_ptr(light.viewProj));
  for (const DrawItem& item : items) {
    if (!item.castsShadow) continue;
    glProgramUniformMatrix4fv(program_.id(), uModel_, 1, GL_FALSE, glm::value_ptr(item.model));
    item.mesh->draw();
  }
  glDisable(GL_POLYGON_OFFSET_FILL);
  return depth;
}

}  // namespace ew
