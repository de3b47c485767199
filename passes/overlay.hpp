// Overlay. Reads: Tonemap.LDR, Dear ImGui's draw lists for this frame (text, panels) and its font
// atlas. Writes: Overlay.LDR, a copy of Tonemap.LDR with the overlay alpha-blended over it, so the
// PNG a headless run writes shows what the window shows while Tonemap.LDR stays the clean frame. Our own renderer for ImDrawData rather than imgui_impl_opengl3, so the overlay
// goes through the same GL layer as every pass: labelled objects, a debug group, a timer, and
// no GL loader of its own (headless EGL has no GLX to load from).
#pragma once
#include <imgui.h>

#include "render_graph.hpp"

namespace ew {

class OverlayPass {
public:
  OverlayPass();
  // Returns Overlay.LDR, or `ldr` itself when there is nothing to draw.
  TexId add(RenderGraph& graph, TexId ldr, const ImDrawData* draw);

private:
  void ensureFont();
  gl::Program program_;
  GLint uProjection_;
  gl::VertexArray vao_;
  gl::Buffer vertices_, indices_;
  gl::Texture font_;
  GLsizeiptr vertexCapacity_ = 0, indexCapacity_ = 0;
};

}  // namespace ew
