// Geometry pass. Reads: the draw list and the camera. Writes the G-buffer: GBuffer.Albedo,
// GBuffer.Normal, GBuffer.Specular (colour attachments, in the MRT slots of kGBufferChannels) and
// GBuffer.Depth. Lighting then runs once per pixel, not once per drawn fragment.
// The channel table below is the only description of the layout: the attachments, the GLSL
// output locations (GBUFFER_*_SLOT) and the debug views are all derived from it.
#pragma once
#include <span>
#include <string>

#include "common/bindings.h"
#include "render_graph.hpp"
#include "scene.hpp"

namespace ew {

struct GBufferChannel {
  const char* name;
  GLenum format;
  int slot;     // MRT location; -1 for the depth attachment
  int binding;  // texture unit the lighting pass (and any reader) binds it to
  const char* contents;
};

inline constexpr GBufferChannel kGBufferChannels[] = {
    // Linear 10-bit rather than sRGB8: exact to decode everywhere (llvmpipe's sRGB decode is an
    // approximation, up to 2% off), and 4x finer than linear 8-bit in the darks.
    {"GBuffer.Albedo", GL_RGB10_A2, 0, TEX_GBUFFER_ALBEDO, "rgb: linear base colour, a: 1"},
    {"GBuffer.Normal", GL_RGBA16F, 1, TEX_GBUFFER_NORMAL, "xyz: world-space unit normal, w: 0"},
    {"GBuffer.Specular", GL_RG8, 2, TEX_GBUFFER_SPECULAR, "r: specular intensity, g: shininess / 255 (SHININESS_SCALE)"},
    {"GBuffer.Depth", GL_DEPTH_COMPONENT32F, -1, TEX_GBUFFER_DEPTH, "window-space depth, 1 = nothing drawn"},
};

// "#define GBUFFER_ALBEDO_SLOT 0\n..." for every colour channel.
std::string gbufferDefines();

struct GBufferOut {
  TexId albedo, normal, specular, depth;
  // The field that holds the channel called `name` (kGBufferChannels); throws on any other name.
  TexId& channel(std::string_view name);
  TexId channel(std::string_view name) const { return const_cast<GBufferOut*>(this)->channel(name); }
};

class GBufferPass {
public:
  GBufferPass();
  GBufferOut add(RenderGraph& graph, const FrameInputs& frame, std::span<const DrawItem> items);

private:
  gl::Program program_;
  GLint uViewProj_, uModel_, uNormalMatrix_, uAlbedo_, uSpecular_, uShininess_, uChecker_;
};

}  // namespace ew
