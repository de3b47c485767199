#include "gbuffer.hpp"

#include <glm/gtc/type_ptr.hpp>

#include <algorithm>
#include <cctype>
#include <stdexcept>

#include "common/bindings.h"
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

const char* parallaxModeName(ParallaxMode m) {
  switch (m) {
    case ParallaxMode::Off: return "off";
    case ParallaxMode::Offset: return "offset";
    case ParallaxMode::Occlusion: return "occlusion";
  }
  return "?";
}

namespace {
constexpr uint8_t kWhite[4] = {255, 255, 255, 255}, kFlat[4] = {128, 128, 255, 255};
}

GBufferPass::GBufferPass()
    : program_(buildProgram("GBuffer.Program",
                            {{GL_VERTEX_SHADER, "gbuffer/gbuffer.vert"}, {GL_FRAGMENT_SHADER, "gbuffer/gbuffer.frag"}},
                            gbufferDefines())),
      sampler_(gl::createSampler("GBuffer.MaterialSampler")),
      heightSampler_(gl::createSampler("GBuffer.HeightSampler")),
      white_(kWhite, "GBuffer.White"),
      flatNormal_(kFlat, "GBuffer.FlatNormal"),
      maxAnisotropy_(maxAnisotropy()) {
  for (size_t i = 0; i < std::size(kUniforms); ++i) u_[i] = requireUniform(program_, kUniforms[i]);
  for (const GLuint s : {sampler_.id(), heightSampler_.id()}) {
    glSamplerParameteri(s, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
    glSamplerParameteri(s, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glSamplerParameteri(s, GL_TEXTURE_WRAP_S, GL_REPEAT);
    glSamplerParameteri(s, GL_TEXTURE_WRAP_T, GL_REPEAT);
  }
}

void GBufferPass::bindMaterial(const Material& m) const {
  const GLuint p = program_.id();
  int maps = 0;
  const auto bind = [&](GLuint unit, const GpuTexture* t, const GpuTexture& fallback, int bit, bool enabled) {
    const bool use = t && enabled;
    glBindTextureUnit(unit, use ? t->id() : fallback.id());
    if (use) maps |= bit;
  };
  bind(TEX_MATERIAL_ALBEDO, m.albedoMap, white_, MAP_ALBEDO, true);
  bind(TEX_MATERIAL_NORMAL, m.normalMap, flatNormal_, MAP_NORMAL, settings.normalMapping);
  bind(TEX_MATERIAL_SPECULAR, m.specularMap, white_, MAP_SPECULAR, settings.specularMapping);
  bind(TEX_MATERIAL_HEIGHT, m.heightMap, white_, MAP_HEIGHT, m.parallaxDepth > 0.0f);
  glProgramUniform3fv(p, u_[Albedo], 1, glm::value_ptr(m.albedo));
  glProgramUniform1f(p, u_[Specular], m.specular);
  glProgramUniform1f(p, u_[Shininess], m.shininess);
  glProgramUniform1f(p, u_[Checker], m.checker);
  glProgramUniform1i(p, u_[Maps], maps);
  glProgramUniform1i(p, u_[NormalEncoding], m.normalIsDxt5nm ? NORMAL_DXT5NM : NORMAL_RGB);
  glProgramUniform1f(p, u_[NormalScale], m.normalScale);
  glProgramUniform1f(p, u_[ParallaxDepth], m.parallaxDepth);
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

  const Frustum frustum = frustumFromMatrix(frame.viewProj);
  const DrawList list = buildDrawList(items, settings.culling ? &frustum : nullptr);
  stats_ = {list.drawn(), list.culled, list.batches.size()};
  instances_.upload(list.instances);
  instances_.bind();

  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDepthMask(GL_TRUE);
  glEnable(GL_CULL_FACE);
  glCullFace(GL_BACK);
  const GLuint p = program_.id();
  glUseProgram(p);
  glProgramUniformMatrix4fv(p, u_[ViewProj], 1, GL_FALSE, glm::value_ptr(frame.viewProj));
  glProgramUniform3fv(p, u_[CameraPos], 1, glm::value_ptr(frame.cameraPos));
  glProgramUniform1i(p, u_[ParallaxModeU], static_cast<int>(settings.parallax));
  if (maxAnisotropy_ > 1.0f)
    glSamplerParameterf(sampler_.id(), GL_TEXTURE_MAX_ANISOTROPY, std::clamp(settings.anisotropy, 1.0f, maxAnisotropy_));
  for (GLuint unit : {TEX_MATERIAL_ALBEDO, TEX_MATERIAL_NORMAL, TEX_MATERIAL_SPECULAR}) glBindSampler(unit, sampler_.id());
  glBindSampler(TEX_MATERIAL_HEIGHT, heightSampler_.id());
  for (const Batch& b : list.batches) {
    bindMaterial(*b.material);
    glProgramUniform1i(p, u_[InstanceOffset], static_cast<GLint>(b.first));
    b.mesh->drawInstanced(static_cast<GLsizei>(b.count));
  }
  for (GLuint unit : {TEX_MATERIAL_ALBEDO, TEX_MATERIAL_NORMAL, TEX_MATERIAL_SPECULAR, TEX_MATERIAL_HEIGHT}) glBindSampler(unit, 0);
  glDisable(GL_CULL_FACE);
  return out;
}

}  // namespace ew
