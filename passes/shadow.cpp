#include "shadow.hpp"

#include <glm/gtc/type_ptr.hpp>

#include "file_io.hpp"
#include "gl/shader.hpp"

namespace ew {

ShadowPass::ShadowPass()
    : program_(buildProgram("Shadow.Program", {{GL_VERTEX_SHADER, "shadow/shadow.vert"},
                                               {GL_FRAGMENT_SHADER, "shadow/shadow.frag"}})),
      uLightViewProj_(requireUniform(program_, "u_lightViewProj")) {}

void ShadowPass::draw(const DrawList& list, const LightView& light) {
  if (list.batches.empty()) return;
  instances_.upload(list.instances);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDepthMask(GL_TRUE);
  glDisable(GL_CULL_FACE);  // both sides cast: a mesh need not be closed
  glEnable(GL_POLYGON_OFFSET_FILL);
  glPolygonOffset(settings.slopeScale, settings.units);
  const GLuint p = program_.id();
  glUseProgram(p);
  glProgramUniformMatrix4fv(p, uLightViewProj_, 1, GL_FALSE, glm::value_ptr(light.viewProj));
  for (const Batch& b : list.batches) instances_.draw(b);
  glDisable(GL_POLYGON_OFFSET_FILL);
}

TexId ShadowPass::add(RenderGraph& graph, const LightView& light, std::span<const DrawItem> items) {
  auto scope = graph.pass("Shadow");
  const TexDesc desc{GL_DEPTH_COMPONENT32F, SizeRule::Fixed, settings.size, settings.size};
  const TexId depth = graph.texture("Shadow.Depth", desc);
  const DrawList still = buildDrawList(items, nullptr, [](const DrawItem& i) { return i.castsShadow && !i.mesh->animated(); });
  const DrawList moving = buildDrawList(items, nullptr, [](const DrawItem& i) { return i.castsShadow && i.mesh->animated(); });
  stats_ = {false, still.drawn(), moving.drawn()};
  const float one = 1.0f;
  glViewport(0, 0, settings.size, settings.size);
  if (!settings.cacheStatic) {
    cachedKey_ = 0;
    const GLuint fb = graph.framebuffer("Shadow.FB", {}, depth);
    glBindFramebuffer(GL_FRAMEBUFFER, fb);
    glClearNamedFramebufferfv(fb, GL_DEPTH, 0, &one);
    draw(still, light);
    draw(moving, light);
    stats_.staticRedrawn = true;
    return depth;
  }
  // What Shadow.Static depends on: the light's matrix, the polygon offset, every static
  // caster's mesh and placement, and the texture it is kept in. Any change redraws it.
  const TexId cache = graph.texture("Shadow.Static", desc);
  std::vector<uint8_t> key;
  const auto put = [&key](const void* p, size_t n) { key.insert(key.end(), static_cast<const uint8_t*>(p), static_cast<const uint8_t*>(p) + n); };
  const RenderGraph* g = &graph;
  const GLuint texture = graph.glName(cache);
  put(&g, sizeof g);
  put(&texture, sizeof texture);
  put(glm::value_ptr(light.viewProj), sizeof(glm::mat4));
  put(&settings.size, sizeof(int));
  put(&settings.slopeScale, sizeof(float));
  put(&settings.units, sizeof(float));
  for (const Batch& b : still.batches) put(&b, sizeof b);
  put(still.instances.data(), still.instances.size() * sizeof(InstanceTransform));
  const uint64_t k = fnv1a64(key) | 1;  // never 0, which means "nothing cached"
  if (k != cachedKey_) {
    const GLuint fb = graph.framebuffer("Shadow.StaticFB", {}, cache);
    glBindFramebuffer(GL_FRAMEBUFFER, fb);
    glClearNamedFramebufferfv(fb, GL_DEPTH, 0, &one);
    draw(still, light);
    cachedKey_ = k;
    stats_.staticRedrawn = true;
  }
  glCopyImageSubData(graph.glName(cache), GL_TEXTURE_2D, 0, 0, 0, 0, graph.glName(depth), GL_TEXTURE_2D, 0, 0, 0, 0,
                     settings.size, settings.size, 1);
  glBindFramebuffer(GL_FRAMEBUFFER, graph.framebuffer("Shadow.FB", {}, depth));
  draw(moving, light);
  return depth;
}

}  // namespace ew
