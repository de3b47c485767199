// Binding points, attribute locations and enum values shared by GLSL and C++: both include this
// file, so a number changes in one place only. Plain #defines, the subset both languages read.
#ifndef EW_BINDINGS_H
#define EW_BINDINGS_H

// Mesh vertex attributes (src/mesh.hpp: Vertex). The tangent's handedness is an attribute of its
// own, so an animated mesh can stream position, normal and tangent from one buffer (KeyVertex)
// and keep handedness and uv in the static one.
#define ATTR_POSITION 0
#define ATTR_NORMAL 1
#define ATTR_TANGENT 2
#define ATTR_UV 3
#define ATTR_HANDEDNESS 4

// Per-instance transforms of the geometry and shadow passes: vertex attributes with a divisor of
// 1 from the pass's instance buffer (src/draw_list.hpp: InstanceTransform). The model matrix takes
// four locations, the normal matrix three.
#define ATTR_INSTANCE_MODEL 5
#define ATTR_INSTANCE_NORMAL 9
#define VERTEX_BINDING_INSTANCES 2

// Material maps of the geometry pass.
#define TEX_MATERIAL_ALBEDO 5
#define TEX_MATERIAL_NORMAL 6
#define TEX_MATERIAL_SPECULAR 7
#define TEX_MATERIAL_HEIGHT 8

// Lighting pass inputs.
#define TEX_GBUFFER_ALBEDO 0
#define TEX_GBUFFER_NORMAL 1
#define TEX_GBUFFER_SPECULAR 2
#define TEX_GBUFFER_DEPTH 3
#define TEX_SHADOW_DEPTH 4

// Post-processing inputs.
#define TEX_SOURCE 0
#define TEX_BLOOM 1
// Bloom.* are this many times smaller than the frame on each side (SizeRule::Quarter): the bright
// pass averages blocks of this size and the tonemap pass samples them back at this scale.
#define BLOOM_DOWNSAMPLE 4

// Overlay.
#define ATTR_OVERLAY_POSITION 0
#define ATTR_OVERLAY_UV 1
#define ATTR_OVERLAY_COLOR 2
#define TEX_OVERLAY_FONT 0

// Which maps the geometry pass samples (GBufferPass sets the bits a material has and the effect
// switches allow).
#define MAP_ALBEDO 1
#define MAP_NORMAL 2
#define MAP_SPECULAR 4
#define MAP_HEIGHT 8

// How a normal map stores its vector.
#define NORMAL_RGB 0
#define NORMAL_DXT5NM 1

// Parallax modes (GBufferSettings::parallax).
#define PARALLAX_OFF 0
#define PARALLAX_OFFSET 1
#define PARALLAX_OCCLUSION 2

// Tonemap operators (TonemapSettings::Operator).
#define TONEMAP_LINEAR 0
#define TONEMAP_REINHARD 1
#define TONEMAP_ACES 2

#endif
