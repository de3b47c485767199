#version 450 core
#include "common/bindings.h"
#include "common/lighting.glsl"
#include "common/shadow.glsl"

layout(binding = TEX_GBUFFER_ALBEDO) uniform sampler2D t_albedo;
layout(binding = TEX_GBUFFER_NORMAL) uniform sampler2D t_normal;
layout(binding = TEX_GBUFFER_SPECULAR) uniform sampler2D t_specular;
layout(binding = TEX_GBUFFER_DEPTH) uniform sampler2D t_depth;
layout(binding = TEX_SHADOW_DEPTH) uniform sampler2DShadow t_shadow;

uniform mat4 u_invViewProj;
uniform vec3 u_cameraPos;
uniform PointLight u_light;
uniform vec3 u_ambient;
uniform mat4 u_lightViewProj;
uniform float u_shadowBias;    // in shadow-map depth units
uniform float u_normalOffset;  // metres along the normal, against acne on grazing surfaces

layout(location = 0) out vec4 o_hdr;

void main() {
  ivec2 p = ivec2(gl_FragCoord.xy);
  float depth = texelFetch(t_depth, p, 0).r;
  if (depth >= 1.0) {  // nothing was drawn here
    o_hdr = vec4(0.0, 0.0, 0.0, 1.0);
    return;
  }
  vec2 ndc = (vec2(p) + 0.5) / vec2(textureSize(t_depth, 0)) * 2.0 - 1.0;
  vec4 world = u_invViewProj * vec4(ndc, depth * 2.0 - 1.0, 1.0);
  vec3 P = world.xyz / world.w;
  vec3 N = normalize(texelFetch(t_normal, p, 0).xyz);
  vec3 albedo = texelFetch(t_albedo, p, 0).rgb;
  vec2 spec = texelFetch(t_specular, p, 0).rg;

  float shadow = shadowFactor(t_shadow, u_lightViewProj, P + N * u_normalOffset, u_shadowBias);
  vec3 c = shadePoint(P, N, albedo, spec.r, max(spec.g, 1.0), u_cameraPos, u_light, u_ambient, shadow);
  o_hdr = vec4(c, 1.0);
}
