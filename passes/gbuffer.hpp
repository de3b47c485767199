// Geometry pass. Reads: the scene's items (culled against the view frustum, grouped into one
// instanced draw per mesh and material, drawn nearest first: nearestFirst), their materials'
// maps, the camera. Writes the G-buffer:
// GBuffer.Albedo, GBuffer.Normal, GBuffer.Specular (colour attachments, in the MRT slots of
// kGBufferChannels) and GBuffer.Depth. Per fragment: the parallax shift from the height map
// first, then albedo, specular and the tangent-space normal map fetched at the shifted uv, the
// normal resolved to world space through the tangent frame. Lighting then runs once per pixel,
// not once per drawn fragment.
// The channel table below is the only description of the layout: the attachments, the GLSL
// output locations (GBUFFER_*_SLOT) and the debug views are all derived from it.
#pragma once
#include <iterator>
#include <map>
#include <span>
#include <string>

#include "common/bindings.h"
#include "draw_list.hpp"
#include "render_graph.hpp"
#include "scene.hpp"

namespace ew {

struct GBufferChannel {
  const char* name;
  GLenum format;
  int slot;     // MRT location; -1 for the depth attachment
  int binding;  // texture unit the lighting pass (and any reader) binds it to
  const char* contents;
  // The debug views of the channel (debug_views/views.hpp): space-separated modes, each
  // "mode[*scale][:label]", e.g. "g*255:shininess" shows green times 255 through a colour map.
  const char* views;
};

inline constexpr GBufferChannel kGBufferChannels[] = {
    // Linear 10-bit rather than sRGB8: exact to decode everywhere (llvmpipe's sRGB decode is an
    // approximation, up to 2% off), and 4x finer than linear 8-bit in the darks.
    {"GBuffer.Albedo", GL_RGB10_A2, 0, TEX_GBUFFER_ALBEDO, "rgb: linear base colour, a: 1", "colour"},
    {"GBuffer.Normal", GL_RGBA16F, 1, TEX_GBUFFER_NORMAL, "xyz: world-space unit normal, w: 0", "normal"},
    // Half floats: the intensity of a polished metal's lobe is well above 1 (F0 (n + 8) / 8, see
    // gltf_scene.hpp), and every integer exponent up to 2048 is exact.
    {"GBuffer.Specular", GL_RG16F, 2, TEX_GBUFFER_SPECULAR, "r: specular intensity, g: shininess",
     "r:intensity g:shininess"},
    {"GBuffer.Depth", GL_DEPTH_COMPONENT32F, -1, TEX_GBUFFER_DEPTH, "window-space depth, 1 = nothing drawn", "linear raw"},
};

// "#define GBUFFER_ALBEDO_SLOT 0\n..." for every colour channel.
std::string gbufferDefines();

struct GBufferOut {
  TexId albedo, normal, specular, depth;
  // The field that holds the channel called `name` (kGBufferChannels); throws on any other name.
  TexId& channel(std::string_view name);
  TexId channel(std::string_view name) const { return const_cast<GBufferOut*>(this)->channel(name); }
};

enum class ParallaxMode { Off = PARALLAX_OFF, Offset = PARALLAX_OFFSET, Occlusion = PARALLAX_OCCLUSION };
const char* parallaxModeName(ParallaxMode m);

struct GBufferSettings {
  bool normalMapping = true;
  bool specularMapping = true;
  ParallaxMode parallax = ParallaxMode::Occlusion;
  float anisotropy = 16.0f;  // the most the material sampler may use; 1 = off (clamped to the driver's)
  // Anisotropic filtering also for the materials without a height map (the statues; the room's
  // surfaces, seen at grazing angles, always have it). Off by default on llvmpipe: Mesa 22.3's
  // anisotropic filter never returns from some fragments of the statues' small triangles (a
  // raster thread spins; reproduced by the test cli.frame_where_llvmpipe_aniso_hung).
  bool anisotropicModels = true;
  bool culling = true;
};

struct GBufferStats {
  size_t drawn = 0, culled = 0, drawCalls = 0;
};

class GBufferPass {
public:
  GBufferPass();
  GBufferOut add(RenderGraph& graph, const FrameInputs& frame, std::span<const DrawItem> items);
  GBufferSettings settings;
  const GBufferStats& stats() const { return stats_; }  // of the last add()
  // The anisotropy the room's maps are sampled with, as GL holds it (1 = none).
  float anisotropy() const;
  size_t programs() const { return variants_.size(); }  // the variants compiled so far

private:
  // One program per combination of maps, normal encoding and parallax mode a material needs
  // (MATERIAL_MAPS, NORMAL_ENCODING, PARALLAX_MODE defines), compiled when first drawn: llvmpipe
  // runs both sides of a branch on a uniform, texture lookups and all, so a plain material pays
  // nothing for the maps it lacks.
  struct Variant {
    gl::Program program;
    GLint viewProj, albedo, specular, shininess, checker;
    GLint normalScale = -1, cameraPos = -1, parallaxDepth = -1;  // only where the variant uses them
  };
  const Variant& variant(int maps, int normalEncoding, ParallaxMode parallax);
  const Variant& bindMaterial(const Material& m, const FrameInputs& frame);
  std::map<int, Variant> variants_;
  // Anisotropic for the maps that are seen; plain trilinear for the height map, which the parallax
  // search reads up to 33 times a fragment (and for the statues' maps without anisotropicModels).
  gl::Sampler anisotropicSampler_, trilinearSampler_;
  InstanceBuffer instances_{"GBuffer.Instances"};
  float maxAnisotropy_;
  GBufferStats stats_;
};

}  // namespace ew
