#version 450 core
#include "common/bindings.h"
layout(location = ATTR_OVERLAY_POSITION) in vec2 a_position;
layout(location = ATTR_OVERLAY_UV) in vec2 a_uv;
layout(location = ATTR_OVERLAY_COLOR) in vec4 a_color;
uniform mat4 u_projection;
out vec2 v_uv;
out vec4 v_color;
void main() {
  v_uv = a_uv;
  v_color = a_color;
  gl_Position = u_projection * vec4(a_position, 0.0, 1.0);
}
