#version 450 core
#include "common/bindings.h"
#include "common/instances.glsl"
layout(location = ATTR_POSITION) in vec3 a_position;
layout(location = ATTR_NORMAL) in vec3 a_normal;
layout(location = ATTR_TANGENT) in vec3 a_tangent;
layout(location = ATTR_HANDEDNESS) in float a_handedness;
layout(location = ATTR_UV) in vec2 a_uv;

uniform mat4 u_viewProj;

out vec3 v_position;  // world space
out vec3 v_normal;
out vec3 v_tangent;
out float v_handedness;  // the bitangent's sign, a mirrored instance's flip included
out vec2 v_uv;

void main() {
  vec4 world = a_model * vec4(a_position, 1.0);
  v_position = world.xyz;
  v_normal = instanceNormalMatrix() * a_normal;
  v_tangent = mat3(a_model) * a_tangent;
  v_handedness = a_handedness * instanceMirror();
  v_uv = a_uv;
  gl_Position = u_viewProj * world;
}
