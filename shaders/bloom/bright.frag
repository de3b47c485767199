#version 450 core
#include "common/bindings.h"
#include "common/color.glsl"
// Half resolution: each output texel is the mean of a 2x2 block of the HDR frame (clamped at the
// edge), then thresholded.
layout(binding = TEX_SOURCE) uniform sampler2D t_source;
uniform float u_threshold;
layout(location = 0) out vec4 o_color;

void main() {
  ivec2 p = ivec2(gl_FragCoord.xy) * 2;
  ivec2 last = textureSize(t_source, 0) - 1;
  vec3 sum = texelFetch(t_source, min(p, last), 0).rgb + texelFetch(t_source, min(p + ivec2(1, 0), last), 0).rgb +
             texelFetch(t_source, min(p + ivec2(0, 1), last), 0).rgb + texelFetch(t_source, min(p + ivec2(1, 1), last), 0).rgb;
  o_color = vec4(brightPass(sum * 0.25, u_threshold), 1.0);
}
