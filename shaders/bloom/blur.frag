#version 450 core
#include "common/bindings.h"
// One direction of the separable 5x5 Gaussian; taps outside the image clamp to the edge.
layout(binding = TEX_SOURCE) uniform sampler2D t_source;
uniform ivec2 u_direction;  // (1,0) horizontal, (0,1) vertical
uniform float u_weights[3];  // centre, 1 and 2 texels away; they sum to 1 over the 5 taps
layout(location = 0) out vec4 o_color;

void main() {
  ivec2 p = ivec2(gl_FragCoord.xy);
  ivec2 last = textureSize(t_source, 0) - 1;
  vec3 sum = texelFetch(t_source, p, 0).rgb * u_weights[0];
  for (int i = 1; i <= 2; ++i) {
    sum += texelFetch(t_source, clamp(p + i * u_direction, ivec2(0), last), 0).rgb * u_weights[i];
    sum += texelFetch(t_source, clamp(p - i * u_direction, ivec2(0), last), 0).rgb * u_weights[i];
  }
  o_color = vec4(sum, 1.0);
}
