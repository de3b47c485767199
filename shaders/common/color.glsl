// Colour formulas. src/shading.cpp holds the same ones in C++ as the tests' reference.

float luminance(vec3 c) { return dot(c, vec3(0.2126, 0.7152, 0.0722)); }

// Keeps the part of the colour above the threshold, hue preserved: c * max(L - t, 0) / L.
vec3 brightPass(vec3 c, float threshold) {
  float l = luminance(c);
  return c * (max(l - threshold, 0.0) / max(l, 1e-4));
}

vec3 tonemap(vec3 x, int op) {
  if (op == TONEMAP_REINHARD) return x / (1.0 + x);
  if (op == TONEMAP_ACES)  // Narkowicz 2015 fit of the ACES reference rendering transform
    return clamp((x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14), 0.0, 1.0);
  return clamp(x, 0.0, 1.0);
}

vec3 srgbEncode(vec3 c) {
  c = clamp(c, 0.0, 1.0);
  return mix(c * 12.92, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, step(vec3(0.0031308), c));
}
