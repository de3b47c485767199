#include "gbuffer.hpp"

#include <glm/gtc/type_ptr.hpp>

#include <algorithm>
#include <cctype>

#include "gl/shader.hpp"

namespace ew {

std::string gbufferDefines() {
  std::string out;
  for (const auto& c : kGBufferChannels) {
    if (c.slot < 0) continue;
    std::string macro = c.name;
    std::replace(macro.begin(), macro.end(), '.', '_');
    std::transform(macro.begin(), macro.end(), macro.begin(), [](unsigned char ch) { return std::toupper(ch); });
    out += "#define " + macro + "_SLOT " + std::to_string(c.slot) + "\n";
  }
  return out;
}

GBufferPass::GBufferPass()
    : program_(buildProgram("GBuffer.Program",
                            {{GL_VERTEX_SHADER, "gbuffer/gbuffer.vert"}, {GL_FRAGMENT_SHADER, "gbuffer/gbuffer.frag"}},
                            gbufferDefines())) {
  const GLuint p = program_.id();
  uViewProj_ = glGetUniformLocation(p, "u_viewProj");
  uModel_ = glGetUniformLocation(p, "u_model");
  uNormalMatrix_ = glGetUniformLocation(p, "u_normalMatrix");
  uAlbedo_ = glGetUniformLocation(p, "u_albedo");
  uSpecular_ = glGetUniformLocation(p, "u_specular");
  uShininess_ = glGetUniformLocation(p, "u_shininess");
  uChecker_ = glGetUniformLocation(p, "u_checker");
}

GBufferOut GBufferPass::add(RenderGraph& graph, const FrameInputs& frame, std::span<const DrawItem> items) {
  auto scope = graph.pass("GBuffer");
  TexId colour[3];
  TexId depth;
  for (const auto& c : kGBufferChannels) {
    const TexId t = graph.texture(c.name, {c.format, SizeRule::Full});
    (c.slot < 0 ? depth : colour[c.slot]) = t;
  }
  const GLuint fb = graph.framebuffer("GBuffer.FB", {colour[0], colour[1], colour[2]}, depth);
  glBindFramebuffer(GL_FRAMEBUFFER, fb);
  glViewport(0, 0, graph.width(), graph.height());
  const float zero[4] = {0, 0, 0, 0}, one = 1.0f;
  for (int i = 0; i < 3; ++i) glClearNamedFramebufferfv(fb, GL_COLOR, i, zero);
  glClearNamedFramebufferfv(fb, GL_DEPTH, 0, &one);

  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDepthMask(GL_TRUE);
  glEnable(GL_CULL_FACE);
  glCullFace(GL_BACK);
  glUseProgram(program_.id());
  const GLuint p = program_.id();
  glProgramUniformMatrix4fv(p, uViewProj_, 1, GL_FALSE, glm::value_ptr(frame.viewProj));
  for (const DrawItem& item : items) {
    const glm::mat3 normalMatrix = glm::transpose(glm::inverse(glm::mat3(item.model)));
    glProgramUniformMatrix4fv(p, uModel_, 1, GL_FALSE, glm::value_ptr(item.model));
    glProgramUniformMatrix3fv(p, uNormalMatrix_, 1, GL_FALSE, glm::value_ptr(normalMatrix));
    glProgramUniform3fv(p, uAlbedo_, 1, glm::value_ptr(item.material.albedo));
    glProgramUniform1f(p, uSpecular_, item.material.specular);
    glProgramUniform1f(p, uShininess_, item.material.shininess);
    glProgramUniform1f(p, uChecker_, item.material.checker);
    item.mesh->draw();
  }
  glDisable(GL_CULL_FACE);
  return {colour[0], colour[1], colour[2], depth};
}

}  // namespace ew
