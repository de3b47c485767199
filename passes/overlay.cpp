#include "overlay.hpp"

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "common/bindings.h"
#include "gl/shader.hpp"

namespace ew {

OverlayPass::OverlayPass()
    : program_(buildProgram("Overlay.Program",
                            {{GL_VERTEX_SHADER, "overlay/overlay.vert"}, {GL_FRAGMENT_SHADER, "overlay/overlay.frag"}})),
      uProjection_(requireUniform(program_, "u_projection")),
      vao_(gl::createVertexArray("Overlay.VAO")),
      vertices_(gl::createBuffer("Overlay.Vertices")),
      indices_(gl::createBuffer("Overlay.Indices")) {
  const GLuint v = vao_.id();
  glVertexArrayElementBuffer(v, indices_.id());
  glVertexArrayVertexBuffer(v, 0, vertices_.id(), 0, sizeof(ImDrawVert));
  const struct { GLuint loc; GLint n; GLenum type; GLboolean norm; GLuint offset; } attribs[] = {
      {ATTR_OVERLAY_POSITION, 2, GL_FLOAT, GL_FALSE, offsetof(ImDrawVert, pos)},
      {ATTR_OVERLAY_UV, 2, GL_FLOAT, GL_FALSE, offsetof(ImDrawVert, uv)},
      {ATTR_OVERLAY_COLOR, 4, GL_UNSIGNED_BYTE, GL_TRUE, offsetof(ImDrawVert, col)}};
  for (const auto& a : attribs) {
    glEnableVertexArrayAttrib(v, a.loc);
    glVertexArrayAttribFormat(v, a.loc, a.n, a.type, a.norm, a.offset);
    glVertexArrayAttribBinding(v, a.loc, 0);
  }
}

void OverlayPass::ensureFont() {
  ImFontAtlas* atlas = ImGui::GetIO().Fonts;
  if (font_) return;
  unsigned char* pixels = nullptr;
  int w = 0, h = 0;
  atlas->GetTexDataAsAlpha8(&pixels, &w, &h);
  font_ = gl::createTexture(GL_TEXTURE_2D, "Overlay.Font");
  glTextureStorage2D(font_.id(), 1, GL_R8, w, h);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTextureSubImage2D(font_.id(), 0, 0, 0, w, h, GL_RED, GL_UNSIGNED_BYTE, pixels);
  glTextureParameteri(font_.id(), GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTextureParameteri(font_.id(), GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  atlas->SetTexID(reinterpret_cast<ImTextureID>(static_cast<intptr_t>(font_.id())));
}

TexId OverlayPass::add(RenderGraph& graph, TexId ldr, const ImDrawData* draw) {
  if (!draw || draw->CmdListsCount == 0) return ldr;
  auto scope = graph.pass("Overlay");
  ensureFont();
  const TexId target = graph.texture("Overlay.LDR", {graph.format(ldr), SizeRule::Full});
  const glm::ivec2 size = graph.size(target);
  glCopyImageSubData(graph.glName(ldr), GL_TEXTURE_2D, 0, 0, 0, 0, graph.glName(target), GL_TEXTURE_2D, 0, 0, 0, 0,
                     size.x, size.y, 1);
  glBindFramebuffer(GL_FRAMEBUFFER, graph.framebuffer("Overlay.FB", {target}));
  glViewport(0, 0, size.x, size.y);
  glEnable(GL_BLEND);
  glBlendEquation(GL_FUNC_ADD);
  glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_CULL_FACE);
  glEnable(GL_SCISSOR_TEST);

  // ImGui works in its display units, top-left origin; the target may be larger (HiDPI).
  const ImVec2 origin = draw->DisplayPos, extent = draw->DisplaySize, scale = draw->FramebufferScale;
  const glm::mat4 projection = glm::ortho(origin.x, origin.x + extent.x, origin.y + extent.y, origin.y);
  const GLuint p = program_.id();
  glProgramUniformMatrix4fv(p, uProjection_, 1, GL_FALSE, glm::value_ptr(projection));
  glUseProgram(p);
  glBindVertexArray(vao_.id());

  for (int n = 0; n < draw->CmdListsCount; ++n) {
    const ImDrawList* list = draw->CmdLists[n];
    const auto vbytes = static_cast<GLsizeiptr>(list->VtxBuffer.Size * sizeof(ImDrawVert));
    const auto ibytes = static_cast<GLsizeiptr>(list->IdxBuffer.Size * sizeof(ImDrawIdx));
    if (vbytes > vertexCapacity_) {  // grow; otherwise overwrite in place
      vertexCapacity_ = vbytes * 2;
      glNamedBufferData(vertices_.id(), vertexCapacity_, nullptr, GL_STREAM_DRAW);
    }
    if (ibytes > indexCapacity_) {
      indexCapacity_ = ibytes * 2;
      glNamedBufferData(indices_.id(), indexCapacity_, nullptr, GL_STREAM_DRAW);
    }
    glNamedBufferSubData(vertices_.id(), 0, vbytes, list->VtxBuffer.Data);
    glNamedBufferSubData(indices_.id(), 0, ibytes, list->IdxBuffer.Data);
    for (const ImDrawCmd& cmd : list->CmdBuffer) {
      if (cmd.UserCallback) continue;  // the overlay registers none
      const float x0 = (cmd.ClipRect.x - origin.x) * scale.x, y0 = (cmd.ClipRect.y - origin.y) * scale.y;
      const float x1 = (cmd.ClipRect.z - origin.x) * scale.x, y1 = (cmd.ClipRect.w - origin.y) * scale.y;
      if (x1 <= x0 || y1 <= y0) continue;
      glScissor(static_cast<GLint>(x0), static_cast<GLint>(size.y - y1), static_cast<GLsizei>(x1 - x0),
                static_cast<GLsizei>(y1 - y0));
      // The first frame's commands were recorded before the font texture existed: TexID 0.
      const auto tex = static_cast<GLuint>(reinterpret_cast<intptr_t>(cmd.GetTexID()));
      glBindTextureUnit(TEX_OVERLAY_FONT, tex ? tex : font_.id());
      glDrawElementsBaseVertex(GL_TRIANGLES, static_cast<GLsizei>(cmd.ElemCount),
                               sizeof(ImDrawIdx) == 2 ? GL_UNSIGNED_SHORT : GL_UNSIGNED_INT,
                               reinterpret_cast<void*>(cmd.IdxOffset * sizeof(ImDrawIdx)),
                               static_cast<GLint>(cmd.VtxOffset));
    }
  }
  glDisable(GL_SCISSOR_TEST);
  glDisable(GL_BLEND);
  return target;
}

}  // namespace ew
