// Shadow-map lookup with 3x3 percentage-closer filtering. The sampler compares (GL_LEQUAL) with
// nearest filtering, so each tap is 0 or 1 and the result is k/9.

float pcf3x3(sampler2DShadow shadowMap, vec2 uv, float ref) {
  vec2 texel = 1.0 / vec2(textureSize(shadowMap, 0));
  float lit = 0.0;
  for (int y = -1; y <= 1; ++y)
    for (int x = -1; x <= 1; ++x)
      lit += texture(shadowMap, vec3(uv + vec2(x, y) * texel, ref));
  return lit / 9.0;
}

// 1 = fully lit. Points outside the light's frustum count as lit: the frustum is fitted to the
// shadow casters' bounding spheres as the light sees them (fitShadowFrustum, src/shading.hpp), so
// no caster can shadow a point outside it, but for the part of a caster beyond the frustum's
// widest, 80 degrees from straight down, whose shadow is lost.
float shadowFactor(sampler2DShadow shadowMap, mat4 lightViewProj, vec3 P, float bias) {
  vec4 clip = lightViewProj * vec4(P, 1.0);
  if (clip.w <= 0.0) return 1.0;
  vec3 s = clip.xyz / clip.w * 0.5 + 0.5;
  if (any(lessThan(s, vec3(0.0))) || any(greaterThan(s, vec3(1.0)))) return 1.0;
  return pcf3x3(shadowMap, s.xy, s.z - bias);
}
