// Tangent-space normal maps. src/shading.cpp: decodeNormalMap is the same in C++.
// DXT5_NM keeps x in alpha and y in green (the channels DXT5 stores best); z is rebuilt, never
// below 0, so a texel whose x and y overshoot the unit circle gives z = 0, not a NaN.
vec3 decodeNormalMap(vec4 texel, int encoding, float scale) {
  vec3 n;
  if (encoding == NORMAL_DXT5NM) {
    n.xy = texel.ag * 2.0 - 1.0;
    n.z = sqrt(max(1.0 - dot(n.xy, n.xy), 0.0));
  } else {
    n = texel.rgb * 2.0 - 1.0;
  }
  n.xy *= scale;
  float l2 = dot(n, n);
  return l2 > 1e-12 ? n * inversesqrt(l2) : vec3(0.0, 0.0, 1.0);
}
