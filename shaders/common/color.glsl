// Colour formulas. src/shading.cpp holds the same ones in C++ as the tests' reference.

float luminance(vec3 c) { return dot(c, vec3(0.2126, 0.7152, 0.0722)); }

// Keeps the part of the colour above the threshold, hue preserved: c * g(L) / L with a soft knee,
// g(L) = max(L - t, (L - t + k)^2 / 4k) for L in t - k .. t + k, 0 below, L - t above: the glow
// fades in over 2k of luminance with a continuous slope instead of switching on at t, so a
// smooth gradient through t (the ceiling's hot spot) gets no visible ring. k = 0 is the hard cut.
vec3 brightPass(vec3 c, float threshold, float knee) {
  float l = luminance(c);
  float soft = clamp(l - threshold + knee, 0.0, 2.0 * knee);
  soft = soft * soft / max(4.0 * knee, 1e-4);
  return c * (max(soft, l - threshold) / max(l, 1e-4));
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
