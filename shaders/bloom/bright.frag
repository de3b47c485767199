#version 450 core
#include "common/bindings.h"
#include "common/color.glsl"
// Bloom.Bright: each texel is the mean of its BLOOM_DOWNSAMPLE x BLOOM_DOWNSAMPLE block of the
// HDR frame, then bright-passed. Where the frame's size is no multiple of the block (the size is
// rounded up), the last blocks average only the pixels they hold.
layout(binding = TEX_SOURCE) uniform sampler2D t_source;
uniform float u_threshold;
uniform float u_knee;
layout(location = 0) out vec4 o_color;

void main() {
  ivec2 p = ivec2(gl_FragCoord.xy) * BLOOM_DOWNSAMPLE;
  ivec2 end = min(p + BLOOM_DOWNSAMPLE, textureSize(t_source, 0));
  vec3 sum = vec3(0.0);
  for (int y = p.y; y < end.y; ++y)
    for (int x = p.x; x < end.x; ++x) sum += texelFetch(t_source, ivec2(x, y), 0).rgb;
  ivec2 n = end - p;
  o_color = vec4(brightPass(sum / float(n.x * n.y), u_threshold, u_knee), 1.0);
}
