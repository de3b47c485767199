#version 450 core
// One debug view: a texture of the frame mapped to display colours in the rectangle u_rect (or,
// with VIEW_BAR 1, the view's colour bar across u_rect). debug_views/views.cpp's mapTexel is the
// CPU twin of mapTexel here. Where the view is smaller than the texture, each pixel averages the
// mapped colours of up to 4x4 texels of its footprint; at 1:1 it shows exactly one texel.
// The pass compiles one program per VIEW_MODE (one of view_modes.h's) and per kind of draw
// (VIEW_BAR; VIEW_ONE_TAP where the view is shown at 1:1 or larger), as the G-buffer does for its
// materials: llvmpipe runs every side of a branch on a uniform, so one program with every mode's
// branch paid for all of them, and a loop costs it even when it runs once (measured in the
// README's "Inspecting a frame").
#include "common/bindings.h"
#include "common/color.glsl"
#include "debug_views/view_modes.h"

layout(binding = TEX_VIEW_SOURCE) uniform sampler2D t_source;
layout(binding = TEX_VIEW_VIRIDIS) uniform sampler2D t_viridis;
layout(binding = TEX_VIEW_TURBO) uniform sampler2D t_turbo;
uniform int u_component;
uniform float u_scale;
uniform vec2 u_range;      // lo, hi of the mapped quantity
uniform vec2 u_planes;     // near, far of the depth's projection
uniform float u_reference; // luminance at 0 stops
uniform vec4 u_rect;       // x, y, width, height in framebuffer pixels
layout(location = 0) out vec4 o_color;

// The table's linear interpolation at t, from two fetches: with llvmpipe's filtered lookup
// instead, the linear-depth and luminance views took 1.7 times as long.
vec3 lut(sampler2D table, float t) {
  float x = clamp(t, 0.0, 1.0) * float(VIEW_LUT_SIZE - 1);
  int i = min(int(x), VIEW_LUT_SIZE - 2);
  return mix(texelFetch(table, ivec2(i, 0), 0).rgb, texelFetch(table, ivec2(i + 1, 0), 0).rgb, x - float(i));
}

vec3 bar(float t) {
#if VIEW_MODE == VIEW_LUMINANCE
  return lut(t_turbo, t);
#elif VIEW_MODE == VIEW_LINEAR || VIEW_MODE == VIEW_RAW
  return lut(t_viridis, 1.0 - t);  // near bright
#else
  return lut(t_viridis, t);
#endif
}

float along(float x) { return (x - u_range.x) / (u_range.y - u_range.x); }

float linearDepth(float window, float n, float f) {
  float z = window * 2.0 - 1.0;
  return 2.0 * n * f / (f + n - z * (f - n));
}

vec3 mapTexel(vec4 v) {
#if VIEW_MODE == VIEW_COLOUR
  return srgbEncode(v.rgb * u_scale);
#elif VIEW_MODE == VIEW_DISPLAY
  return clamp(v.rgb, 0.0, 1.0);
#elif VIEW_MODE == VIEW_NORMAL
  return clamp(v.xyz * 0.5 + 0.5, 0.0, 1.0);
#elif VIEW_MODE == VIEW_COMPONENT
  return bar(along(v[u_component] * u_scale));
#elif VIEW_MODE == VIEW_LINEAR
  return v.r >= 1.0 ? vec3(0.0) : bar(along(linearDepth(v.r, u_planes.x, u_planes.y)));
#elif VIEW_MODE == VIEW_RAW
  return v.r >= 1.0 ? vec3(0.0) : bar(along(v.r));
#elif VIEW_MODE == VIEW_LUMINANCE
  float l = luminance(v.rgb * u_scale);
  return l > 0.0 ? bar(along(log2(l / u_reference))) : vec3(0.0);
#else
#error VIEW_MODE is not one of view_modes.h's
#endif
}

void main() {
  vec2 local = gl_FragCoord.xy - u_rect.xy;  // pixel centre, from the rectangle's corner
#if VIEW_BAR
  o_color = vec4(bar(local.x / u_rect.z), 1.0);
#else
  ivec2 size = textureSize(t_source, 0);
  vec2 footprint = vec2(size) / u_rect.zw;  // texels per pixel
#if VIEW_ONE_TAP
  const ivec2 taps = ivec2(1);  // what the line below gives at this footprint (the pass checks)
#else
  ivec2 taps = clamp(ivec2(ceil(footprint - 1e-3)), ivec2(1), ivec2(4));
#endif
  vec3 sum = vec3(0.0);
  for (int j = 0; j < taps.y; ++j)
    for (int i = 0; i < taps.x; ++i) {
      vec2 at = (local - 0.5 + (vec2(i, j) + 0.5) / vec2(taps)) * footprint;
      sum += mapTexel(texelFetch(t_source, clamp(ivec2(floor(at)), ivec2(0), size - 1), 0));
    }
  o_color = vec4(sum / float(taps.x * taps.y), 1.0);
#endif
}
