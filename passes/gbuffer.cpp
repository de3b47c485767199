#include "gbuffer.hpp"

#include <glm/gtc/type_ptr.hpp>

#include <algorithm>
#include <cctype>
#include <cstring>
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

GBufferPass::GBufferPass()
    : anisotropicSampler_(gl::createSampler("GBuffer.AnisotropicSampler")),
      trilinearSampler_(gl::createSampler("GBuffer.TrilinearSampler")),
      maxAnisotropy_(maxAnisotropy()) {
  const char* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  settings.anisotropicModels = !(renderer && std::strstr(renderer, "llvmpipe"));
  for (const GLuint s : {anisotropicSampler_.id(), trilinearSampler_.id()}) {
    glSamplerParameteri(s, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
    glSamplerParameteri(s, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glSamplerParameteri(s, GL_TEXTURE_WRAP_S, GL_REPEAT);
    glSamplerParameteri(s, GL_TEXTURE_WRAP_T, GL_REPEAT);
  }
  variant(0, NORMAL_RGB, ParallaxMode::Off);  // the plain one, so a shader error shows at start-up
}

const GBufferPass::Variant& GBufferPass::variant(int maps, int normalEncoding, ParallaxMode parallax) {
  if (!(maps & MAP_NORMAL)) normalEncoding = NORMAL_RGB;
  if (!(maps & MAP_HEIGHT)) parallax = ParallaxMode::Off;
  const int key = maps | normalEncoding << 4 | static_cast<int>(parallax) << 5;
  if (auto it = variants_.find(key); it != variants_.end()) return it->second;
  const std::string defines = gbufferDefines() + "#define MATERIAL_MAPS " + std::to_string(maps) + "\n#define NORMAL_ENCODING " +
                              std::to_string(normalEncoding) + "\n#define PARALLAX_MODE " + std::to_string(static_cast<int>(parallax)) + "\n";
  gl::Program p = buildProgram("GBuffer.Program." + std::to_string(key),
                               {{GL_VERTEX_SHADER, "gbuffer/gbuffer.vert"}, {GL_FRAGMENT_SHADER, "gbuffer/gbuffer.frag"}}, defines);
  Variant v{std::move(p), 0, 0, 0, 0, 0};
  v.viewProj = requireUniform(v.program, "u_viewProj");
  v.albedo = requireUniform(v.program, "u_albedo");
  v.specular = requireUniform(v.program, "u_specular");
  v.shininess = requireUniform(v.program, "u_shininess");
  v.checker = requireUniform(v.program, "u_checker");
  if (maps & MAP_NORMAL) v.normalScale = requireUniform(v.program, "u_normalScale");
  if (parallax != ParallaxMode::Off) {
    v.cameraPos = requireUniform(v.program, "u_cameraPos");
    v.parallaxDepth = requireUniform(v.program, "u_parallaxDepth");
  }
  return variants_.emplace(key, std::move(v)).first->second;
}

const GBufferPass::Variant& GBufferPass::bindMaterial(const Material& m, const FrameInputs& frame) {
  int maps = 0;
  const auto bind = [&](GLuint unit, const GpuTexture* t, int bit, bool enabled) {
    if (!t || !enabled) return;
    glBindTextureUnit(unit, t->id());
    maps |= bit;
  };
  bind(TEX_MATERIAL_ALBEDO, m.albedoMap, MAP_ALBEDO, true);
  bind(TEX_MATERIAL_NORMAL, m.normalMap, MAP_NORMAL, settings.normalMapping);
  bind(TEX_MATERIAL_SPECULAR, m.specularMap, MAP_SPECULAR, settings.specularMapping);
  bind(TEX_MATERIAL_HEIGHT, m.heightMap, MAP_HEIGHT, m.parallaxDepth > 0.0f && settings.parallax != ParallaxMode::Off);
  const Variant& v = variant(maps, m.normalIsDxt5nm ? NORMAL_DXT5NM : NORMAL_RGB, settings.parallax);
  const GLuint p = v.program.id();
  glUseProgram(p);
  glProgramUniformMatrix4fv(p, v.viewProj, 1, GL_FALSE, glm::value_ptr(frame.viewProj));
  glProgramUniform3fv(p, v.albedo, 1, glm::value_ptr(m.albedo));
  glProgramUniform1f(p, v.specular, m.specular);
  glProgramUniform1f(p, v.shininess, m.shininess);
  glProgramUniform1f(p, v.checker, m.checker);
  if (v.normalScale >= 0) glProgramUniform1f(p, v.normalScale, m.normalScale);
  if (v.cameraPos >= 0) glProgramUniform3fv(p, v.cameraPos, 1, glm::value_ptr(frame.cameraPos));
  if (v.parallaxDepth >= 0) glProgramUniform1f(p, v.parallaxDepth, m.parallaxDepth);
  return v;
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
  // Nearest first: llvmpipe tests depth before it shades, so what a nearer surface hides costs
  // little. In scene order the museum's room came first and its parallax-mapped, anisotropically
  // filtered floor was shaded in full under every statue (the G-buffer pass about 8% slower).
  const DrawList list = buildDrawList(nearestFirst(items, frame.cameraPos), settings.culling ? &frustum : nullptr);
  stats_ = {list.drawn(), list.culled, list.batches.size()};
  instances_.upload(list.instances);

  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDepthMask(GL_TRUE);
  glEnable(GL_CULL_FACE);
  glCullFace(GL_BACK);
  if (maxAnisotropy_ > 1.0f)
    glSamplerParameterf(anisotropicSampler_.id(), GL_TEXTURE_MAX_ANISOTROPY, std::clamp(settings.anisotropy, 1.0f, maxAnisotropy_));
  glBindSampler(TEX_MATERIAL_HEIGHT, trilinearSampler_.id());
  for (const Batch& b : list.batches) {
    const bool anisotropic = settings.anisotropicModels || b.material->heightMap;
    const GLuint sampler = anisotropic ? anisotropicSampler_.id() : trilinearSampler_.id();
    for (GLuint unit : {TEX_MATERIAL_ALBEDO, TEX_MATERIAL_NORMAL, TEX_MATERIAL_SPECULAR}) glBindSampler(unit, sampler);
    bindMaterial(*b.material, frame);
    instances_.draw(b);
  }
  for (GLuint unit : {TEX_MATERIAL_ALBEDO, TEX_MATERIAL_NORMAL, TEX_MATERIAL_SPECULAR, TEX_MATERIAL_HEIGHT}) glBindSampler(unit, 0);
  glDisable(GL_CULL_FACE);
  return out;
}

float GBufferPass::anisotropy() const {
  GLfloat level = 1.0f;
  glGetSamplerParameterfv(anisotropicSampler_.id(), GL_TEXTURE_MAX_ANISOTROPY, &level);
  return level;
}

}  // namespace ew
