#version 450 core
#include "common/bindings.h"
#include "common/color.glsl"
layout(binding = TEX_SOURCE) uniform sampler2D t_hdr;
layout(binding = TEX_BLOOM) uniform sampler2D t_bloom;  // 1 / BLOOM_DOWNSAMPLE resolution, filtered bilinearly
uniform float u_exposure;
uniform float u_bloomStrength;
uniform int u_operator;
layout(location = 0) out vec4 o_ldr;

void main() {
  ivec2 p = ivec2(gl_FragCoord.xy);
  // Bloom texel j covers pixels Dj .. Dj + D - 1 (D = BLOOM_DOWNSAMPLE; the size is rounded up),
  // so pixel p's centre lies at (p + 0.5) / D in its texels.
  vec2 uv = (vec2(p) + 0.5) / (float(BLOOM_DOWNSAMPLE) * vec2(textureSize(t_bloom, 0)));
  vec3 hdr = texelFetch(t_hdr, p, 0).rgb + u_bloomStrength * texture(t_bloom, uv).rgb;
  o_ldr = vec4(srgbEncode(tonemap(hdr * u_exposure, u_operator)), 1.0);
}
