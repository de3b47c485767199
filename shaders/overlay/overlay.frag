#version 450 core
#include "common/bindings.h"
layout(binding = TEX_OVERLAY_FONT) uniform sampler2D t_font;  // coverage in red
in vec2 v_uv;
in vec4 v_color;
layout(location = 0) out vec4 o_color;
void main() { o_color = vec4(v_color.rgb, v_color.a * texture(t_font, v_uv).r); }
