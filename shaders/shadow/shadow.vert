#version 450 core
#include "common/bindings.h"
#include "common/instances.glsl"
layout(location = ATTR_POSITION) in vec3 a_position;
uniform mat4 u_lightViewProj;
void main() { gl_Position = u_lightViewProj * a_model * vec4(a_position, 1.0); }
