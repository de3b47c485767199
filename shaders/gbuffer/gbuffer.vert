#version 450 core
#include "common/bindings.h"
layout(location = ATTR_POSITION) in vec3 a_position;
layout(location = ATTR_NORMAL) in vec3 a_normal;
layout(location = ATTR_TANGENT) in vec4 a_tangent;
layout(location = ATTR_UV) in vec2 a_uv;

uniform mat4 u_viewProj;
uniform mat4 u_model;
uniform mat3 u_normalMatrix;  // inverse transpose of the model matrix's upper 3x3

out vec3 v_position;  // world space
out vec3 v_normal;
out vec4 v_tangent;
out vec2 v_uv;

void main() {
  v_normal = u_normalMatrix * a_normal;
  v_tangent = vec4(mat3(u_model) * a_tangent.xyz, a_tangent.w);
  v_uv = a_uv;
  vec4 world = u_model * vec4(a_position, 1.0);
  v_position = world.xyz;
  gl_Position = u_viewProj * world;
}
