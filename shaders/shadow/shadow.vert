#version 450 core
#include "common/bindings.h"
layout(location = ATTR_POSITION) in vec3 a_position;
uniform mat4 u_lightViewProj;
uniform mat4 u_model;
void main() { gl_Position = u_lightViewProj * u_model * vec4(a_position, 1.0); }
