#version 450 core
// GBUFFER_*_SLOT come from the channel table in passes/gbuffer.hpp.
layout(location = GBUFFER_ALBEDO_SLOT) out vec4 o_albedo;
layout(location = GBUFFER_NORMAL_SLOT) out vec4 o_normal;
layout(location = GBUFFER_SPECULAR_SLOT) out vec4 o_specular;

in vec3 v_normal;
in vec4 v_tangent;
in vec2 v_uv;

uniform vec3 u_albedo;
uniform float u_specular;
uniform float u_shininess;
uniform float u_checker;  // cells per uv unit; 0 = plain

void main() {
  vec3 albedo = u_albedo;
  if (u_checker > 0.0) {
    ivec2 cell = ivec2(floor(v_uv * u_checker));
    albedo *= ((cell.x + cell.y) & 1) == 0 ? 1.0 : 0.55;
  }
  o_albedo = vec4(albedo, 1.0);
  o_normal = vec4(normalize(v_normal), 0.0);
  o_specular = vec4(u_specular, u_shininess / 256.0, 0.0, 0.0);
}
