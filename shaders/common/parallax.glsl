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

// Layers of the occlusion search: more where the ray runs flat and long (8 looking straight down,
// 20 at the 30-degree clamp), but no more than one per pixel the ray spans on screen, and at
// least 4: a finer search moves no pixel, and the floor seen across the hall spans a few pixels,
// not 20 layers (the museum's G-buffer pass 15% faster on llvmpipe, 2.8% of the pixels changed,
// by 1/255 on the mean). `dx`, `dy`: the uv's change per pixel; the ray's uv (a, b) solves
// a*dx + b*dy = ray.
float rayPixels(vec2 ray, vec2 dx, vec2 dy) {
  float det = dx.x * dy.y - dx.y * dy.x;
  if (!(abs(det) > 1e-20)) return 1e9;
  // An infinite footprint (a helper pixel's uv, extrapolated without bound) gives inf - inf: NaN
  // would reach int(), undefined; the angle decides there, as without a footprint.
  float pixels = length(vec2(dy.y * ray.x - dy.x * ray.y, dx.x * ray.y - dx.y * ray.x) / det);
  return pixels < 1e9 ? pixels : 1e9;
}

int parallaxLayers(vec3 v, float depth, vec2 dx, vec2 dy) {
  int byAngle = int(mix(32.0, 8.0, clamp(v.z, 0.0, 1.0)));
  float pixels = min(rayPixels(v.xy / v.z * depth, dx, dy), 64.0);
  return min(byAngle, max(4, int(ceil(pixels))));
}

// Parallax occlusion mapping: the view ray marched into the height field in equal depth steps
// until it passes below the surface, then the crossing found by linear interpolation between the
// last two steps (exact where the height is affine between them).
vec2 parallaxOcclusion(sampler2D heightMap, vec2 uv, vec3 v, float depth, vec2 dx, vec2 dy) {
  v = clampViewAngle(v);
  int layers = parallaxLayers(v, depth, dx, dy);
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
