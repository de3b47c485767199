#version 450 core
// One debug view: a texture of the frame mapped to display colours in the rectangle u_rect (or,
// with u_bar set, the view's colour bar across u_rect). debug_views/views.cpp's mapTexel is the
// CPU twin of mapTexel here. Where the view is smaller than the texture, each pixel averages the
// mapped colours of up to 4x4 texels of its footprint; at 1:1 it shows exactly one texel.
#include "common/bindings.h"
#include "common/color.glsl"
#include "debug_views/view_modes.h"

layout(binding = TEX_VIEW_SOURCE) uniform sampler2D t_source;
layout(binding = TEX_VIEW_VIRIDIS) uniform sampler2D t_viridis;
layout(binding = TEX_VIEW_TURBO) uniform sampler2D t_turbo;
uniform int u_mode;
uniform int u_component;
uniform float u_scale;
uniform vec2 u_range;      // lo, hi of the mapped quantity
uniform vec2 u_planes;     // near, far of the depth's projection
uniform float u_reference; // luminance at 0 stops
uniform vec4 u_rect;       // x, y, width, height in framebuffer pixels
uniform int u_bar;
layout(location = 0) out vec4 o_color;

vec3 lut(sampler2D table, float t) {
  return texture(table, vec2((clamp(t, 0.0, 1.0) * (VIEW_LUT_SIZE - 1) + 0.5) / VIEW_LUT_SIZE, 0.5)).rgb;
}

vec3 bar(float t) {
  if (u_mode == VIEW_LUMINANCE) return lut(t_turbo, t);
  if (u_mode == VIEW_LINEAR || u_mode == VIEW_RAW) return lut(t_viridis, 1.0 - t);  // near bright
  return lut(t_viridis, t);
}

float along(float x) { return (x - u_range.x) / (u_range.y - u_range.x); }

float linearDepth(float window, float n, float f) {
  float z = window * 2.0 - 1.0;
  return 2.0 * n * f / (f + n - z * (f - n));
}

vec3 mapTexel(vec4 v) {
  if (u_mode == VIEW_COLOUR) return srgbEncode(v.rgb * u_scale);
  if (u_mode == VIEW_DISPLAY) return clamp(v.rgb, 0.0, 1.0);
  if (u_mode == VIEW_NORMAL) return clamp(v.xyz * 0.5 + 0.5, 0.0, 1.0);
  if (u_mode == VIEW_COMPONENT) return bar(along(v[u_component] * u_scale));
  if (u_mode == VIEW_LINEAR) return v.r >= 1.0 ? vec3(0.0) : bar(along(linearDepth(v.r, u_planes.x, u_planes.y)));
  if (u_mode == VIEW_RAW) return v.r >= 1.0 ? vec3(0.0) : bar(along(v.r));
  float l = luminance(v.rgb * u_scale);  // VIEW_LUMINANCE
  return l > 0.0 ? bar(along(log2(l / u_reference))) : vec3(0.0);
}

void main() {
  vec2 local = gl_FragCoord.xy - u_rect.xy;  // pixel centre, from the rectangle's corner
  if (u_bar != 0) {
    o_color = vec4(bar(local.x / u_rect.z), 1.0);
    return;
  }
  ivec2 size = textureSize(t_source, 0);
  vec2 footprint = vec2(size) / u_rect.zw;  // texels per pixel
  ivec2 taps = clamp(ivec2(ceil(footprint - 1e-3)), ivec2(1), ivec2(4));
  vec3 sum = vec3(0.0);
  for (int j = 0; j < taps.y; ++j)
    for (int i = 0; i < taps.x; ++i) {
      vec2 at = (local - 0.5 + (vec2(i, j) + 0.5) / vec2(taps)) * footprint;
      sum += mapTexel(texelFetch(t_source, clamp(ivec2(floor(at)), ivec2(0), size - 1), 0));
    }
  o_color = vec4(sum / float(taps.x * taps.y), 1.0);
}
