#version 450 core
#include "common/bindings.h"
// GBUFFER_*_SLOT come from the channel table in passes/gbuffer.hpp.
layout(location = GBUFFER_ALBEDO_SLOT) out vec4 o_albedo;
layout(location = GBUFFER_NORMAL_SLOT) out vec4 o_normal;
layout(location = GBUFFER_SPECULAR_SLOT) out vec4 o_specular;

in vec3 v_position;
in vec3 v_normal;
in vec4 v_tangent;
in vec2 v_uv;

uniform vec3 u_albedo;
uniform float u_specular;
uniform float u_shininess;
uniform float u_checker;  // cells per uv unit; 0 = plain

// The interpolated normal, made unit; the triangle's own (facing the camera: back faces are
// culled) when a mesh brings a zero or non-finite one, so no NaN reaches the G-buffer and from
// there the lighting and the whole frame's bloom.
vec3 surfaceNormal(vec3 n, vec3 face) {
  float l2 = dot(n, n);
  if (!isnan(l2) && !isinf(l2) && l2 > 1e-20) return n * inversesqrt(l2);
  float f2 = dot(face, face);
  return f2 > 1e-30 ? face * inversesqrt(f2) : vec3(0.0, 1.0, 0.0);
}

void main() {
  // Outside any branch: derivatives are only defined in uniform control flow.
  vec3 face = cross(dFdx(v_position), dFdy(v_position));
  vec3 albedo = u_albedo;
  if (u_checker > 0.0) {
    ivec2 cell = ivec2(floor(v_uv * u_checker));
    albedo *= ((cell.x + cell.y) & 1) == 0 ? 1.0 : 0.55;
  }
  o_albedo = vec4(albedo, 1.0);
  o_normal = vec4(surfaceNormal(v_normal, face), 0.0);
  o_specular = vec4(u_specular, u_shininess / SHININESS_SCALE, 0.0, 0.0);
}
