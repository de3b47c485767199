#include "gbuffer.hpp"

#include <glm/gtc/type_ptr.hpp>

#include <algorithm>
#include <cctype>
#include <stdexcept>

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

TexId& GBufferOut::channel(std::string_view name) {
  if (name == "GBuffer.Albedo") return albedo;
  if (name == "GBuffer.Normal") return normal;
  if (name == "GBuffer.Specular") return specular;
  if (name == "GBuffer.Depth") return depth;
  throw std::logic_error("GBufferOut has no channel '" + std::string(name) + "'");
}

GBufferPass::GBufferPass()
    : program_(buildProgram("GBuffer.Program",
                            {{GL_VERTEX_SHADER, "gbuffer/gbuffer.vert"}, {GL_FRAGMENT_SHADER, "gbuffer/gbuffer.frag"}},
                            gbufferDefines())) {
  uViewProj_ = requireUniform(program_, "u_viewProj");
  uModel_ = requireUniform(program_, "u_model");
  uNormalMatrix_ = requireUniform(program_, "u_normalMatrix");
  uAlbedo_ = requireUniform(program_, "u_albedo");
  uSpecular_ = requireUniform(program_, "u_specular");
  uShininess_ = requireUniform(program_, "u_shininess");
  uChecker_ = requireUniform(program_, "u_checker");
}

GBufferOut GBufferPass::add(RenderGraph& graph, const FrameInputs& frame, std::span<const DrawItem> items) {
  auto scope = graph.pass("GBuffer");
  GBufferOut out;
  std::vector<TexId> colour;
  for (const auto& c : kGBufferChannels) {
    const TexId t = out.channel(c.name) = graph.texture(c.name, {c.format, SizeRule::Full});
    if (c.slot >= 0) {
      colour.resize(std::max(colour.size(), static_cast<size_t>(c.slot) + 1));
      colour[static_cast<size_t>(c.slot)] = t;
    }
  }
  const GLuint fb = graph.framebuffer("GBuffer.FB", colour, out.depth);
  glBindFramebuffer(GL_FRAMEBUFFER, fb);
  glViewport(0, 0, graph.width(), graph.height());
  const float zero[4] = {0, 0, 0, 0}, one = 1.0f;
  for (size_t i = 0; i < colour.size(); ++i) glClearNamedFramebufferfv(fb, GL_COLOR, static_cast<GLint>(i), zero);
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
  return out;
}

}  // namespace ew
