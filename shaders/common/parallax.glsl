// Parallax mapping from a height map (height in alpha: 1 at the surface, 0 at `depth` below it,
// depth in uv units). src/shading.cpp holds the same functions in C++ as the tests' reference.
// `v` is the direction to the eye in tangent space (x along +u, y along +v, z the normal).

// The view tilted up to at least 30 degrees above the surface, keeping its azimuth, as the
// original did: at grazing angles the offset v.xy / v.z would grow without bound.
vec3 clampViewAngle(vec3 v) {
  const float minSin = 0.5;  // sin 30 degrees
  if (v.z >= minSin) return v;
  float l = length(v.xy);
  vec2 d = l > 1e-6 ? v.xy / l : vec2(1.0, 0.0);
  return vec3(d * 0.8660254, minSin);
}

float depthBelow(sampler2D heightMap, vec2 uv, vec2 dx, vec2 dy) { return 1.0 - textureGrad(heightMap, uv, dx, dy).a; }

// The original's parallax mapping: one height lookup, the uv moved along the view by as much as
// the surface lies below the top at the first lookup.
vec2 parallaxOffset(sampler2D heightMap, vec2 uv, vec3 v, float depth, vec2 dx, vec2 dy) {
  v = clampViewAngle(v);
  return uv - v.xy / v.z * depth * depthBelow(heightMap, uv, dx, dy);
}

// Layers of the occlusion search: more where the ray runs flat and long.
int parallaxLayers(float vz) { return int(mix(32.0, 8.0, clamp(vz, 0.0, 1.0))); }

// Parallax occlusion mapping: the view ray marched into the height field in equal depth steps
// until it passes below the surface, then the crossing found by linear interpolation between the
// last two steps (exact where the height is affine between them).
vec2 parallaxOcclusion(sampler2D heightMap, vec2 uv, vec3 v, float depth, vec2 dx, vec2 dy) {
  v = clampViewAngle(v);
  int layers = parallaxLayers(v.z);
  float step = 1.0 / float(layers);
  vec2 delta = -v.xy / v.z * depth * step;
  vec2 at = uv, before = uv;
  float d = 0.0, surface = depthBelow(heightMap, uv, dx, dy), beforeGap = surface;
  for (int i = 0; i < layers && d < surface; ++i) {
    before = at;
    beforeGap = surface - d;
    at += delta;
    d += step;
    surface = depthBelow(heightMap, at, dx, dy);
  }
  float afterGap = surface - d;  // <= 0 once the ray is below, > 0 only if the last layer is not
  float t = beforeGap - afterGap > 1e-6 ? beforeGap / (beforeGap - afterGap) : 0.0;
  return at == uv ? uv : mix(before, at, clamp(t, 0.0, 1.0));
}
