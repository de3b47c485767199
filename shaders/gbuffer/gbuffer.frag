#version 450 core
#include "common/bindings.h"
#include "common/normal_map.glsl"
#include "common/parallax.glsl"
// GBUFFER_*_SLOT come from the channel table in passes/gbuffer.hpp.
layout(location = GBUFFER_ALBEDO_SLOT) out vec4 o_albedo;
layout(location = GBUFFER_NORMAL_SLOT) out vec4 o_normal;
layout(location = GBUFFER_SPECULAR_SLOT) out vec4 o_specular;

in vec3 v_position;
in vec3 v_normal;
in vec3 v_tangent;
in float v_handedness;
in vec2 v_uv;

layout(binding = TEX_MATERIAL_ALBEDO) uniform sampler2D t_albedoMap;
layout(binding = TEX_MATERIAL_NORMAL) uniform sampler2D t_normalMap;
layout(binding = TEX_MATERIAL_SPECULAR) uniform sampler2D t_specularMap;
layout(binding = TEX_MATERIAL_HEIGHT) uniform sampler2D t_heightMap;

uniform vec3 u_albedo;
uniform float u_specular;
uniform float u_shininess;
uniform float u_checker;  // cells per uv unit; 0 = plain
// MATERIAL_MAPS (MAP_* bits), NORMAL_ENCODING and PARALLAX_MODE come from GBufferPass: one
// program per combination a material needs, so none runs code for maps it does not have.
#if (MATERIAL_MAPS & MAP_NORMAL) != 0
uniform float u_normalScale;
#endif
#if PARALLAX_MODE != PARALLAX_OFF
uniform vec3 u_cameraPos;
uniform float u_parallaxDepth;
#endif

// The interpolated normal, made unit; the triangle's own (facing the camera: back faces are
// culled) when a mesh brings a zero or non-finite one, so no NaN reaches the G-buffer and from
// there the lighting and the whole frame's bloom.
vec3 surfaceNormal(vec3 n, vec3 face) {
  float l2 = dot(n, n);
  if (!isnan(l2) && !isinf(l2) && l2 > 1e-20) return n * inversesqrt(l2);
  float f2 = dot(face, face);
  return f2 > 1e-30 ? face * inversesqrt(f2) : vec3(0.0, 1.0, 0.0);
}

// The uv, or 0 where it is not a number below 1e4: a 2x2 quad's helper pixels outside a small or
// grazing triangle get the attributes extrapolated through the perspective divide, where they
// can grow without bound, and llvmpipe's (Mesa 22.3) anisotropic filter never returns from such a
// coordinate (a raster thread spins: the headless tour's frame 2859 at 32x18 hung on the room's
// floor; cli.tour_frame_where_llvmpipe_aniso_hung_on_the_floor). No surface has a uv near 1e4.
vec2 boundedUv(vec2 uv) { return all(lessThan(abs(uv), vec2(1e4))) ? uv : vec2(0.0); }

void main() {
  // Outside any branch: derivatives are only defined in uniform control flow. The parallax search
  // reads the height map with the unshifted uv's derivatives (its loop is not uniform); the maps
  // below use the shifted uv's own, which llvmpipe's anisotropic filter needs: given the
  // unshifted ones at a shifted uv it speckles wherever the shift jumps (the tiles' joints).
  vec3 face = cross(dFdx(v_position), dFdy(v_position));
  vec2 dx = dFdx(v_uv), dy = dFdy(v_uv);

  vec3 N = surfaceNormal(v_normal, face);
  vec3 T = v_tangent - N * dot(N, v_tangent);
  T = dot(T, T) > 1e-20 ? normalize(T) : normalize(cross(abs(N.y) < 0.9 ? vec3(0, 1, 0) : vec3(1, 0, 0), N));
  vec3 B = (v_handedness < 0.0 ? -1.0 : 1.0) * cross(N, T);

  // Parallax first: every map below is fetched at the shifted uv.
  vec2 uv = boundedUv(v_uv);
#if PARALLAX_MODE != PARALLAX_OFF
  vec3 V = normalize(u_cameraPos - v_position);
  vec3 v = vec3(dot(V, T), dot(V, B), dot(V, N));
#if PARALLAX_MODE == PARALLAX_OCCLUSION
  uv = parallaxOcclusion(t_heightMap, uv, v, u_parallaxDepth, dx, dy);
#else
  uv = parallaxOffset(t_heightMap, uv, v, u_parallaxDepth, dx, dy);
#endif
#endif

  vec3 albedo = u_albedo;
#if (MATERIAL_MAPS & MAP_ALBEDO) != 0
  albedo *= texture(t_albedoMap, uv).rgb;
#endif
  if (u_checker > 0.0) {
    ivec2 cell = ivec2(floor(uv * u_checker));
    albedo *= ((cell.x + cell.y) & 1) == 0 ? 1.0 : 0.55;
  }
  float specular = u_specular;
#if (MATERIAL_MAPS & MAP_SPECULAR) != 0
  specular *= texture(t_specularMap, uv).r;
#endif
#if (MATERIAL_MAPS & MAP_NORMAL) != 0
  vec3 n = decodeNormalMap(texture(t_normalMap, uv), NORMAL_ENCODING, u_normalScale);
  N = normalize(T * n.x + B * n.y + N * n.z);
#endif
  o_albedo = vec4(albedo, 1.0);
  o_normal = vec4(N, 0.0);
  o_specular = vec4(specular, u_shininess, 0.0, 0.0);
}
