#version 450 core
#include "common/bindings.h"
#include "common/shadow.glsl"
// Evaluates the lighting pass's pcf3x3 at the centre of every shadow-map texel.
layout(binding = TEX_SHADOW_DEPTH) uniform sampler2DShadow t_shadow;
uniform float u_ref;
layout(location = 0) out vec4 o_lit;
void main() {
  vec2 uv = gl_FragCoord.xy / vec2(textureSize(t_shadow, 0));
  o_lit = vec4(pcf3x3(t_shadow, uv, u_ref), 0.0, 0.0, 1.0);
}
