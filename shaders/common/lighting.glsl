// Blinn-Phong for one point light with ambient and distance attenuation.
// src/shading.cpp: shadePoint() is the same formula in C++.

struct PointLight {
  vec3 position;
  vec3 color;        // linear RGB
  float intensity;
  vec3 attenuation;  // constant, linear, quadratic: 1 / (c + l d + q d^2)
};

vec3 shadePoint(vec3 P, vec3 N, vec3 albedo, float specular, float shininess, vec3 cameraPos,
                PointLight light, vec3 ambient, float shadow) {
  vec3 toLight = light.position - P;
  float d = length(toLight);
  vec3 L = toLight / d;
  vec3 V = normalize(cameraPos - P);
  vec3 H = normalize(L + V);
  float ndl = max(dot(N, L), 0.0);
  float att = 1.0 / (light.attenuation.x + light.attenuation.y * d + light.attenuation.z * d * d);
  float spec = ndl > 0.0 ? specular * pow(max(dot(N, H), 0.0), shininess) : 0.0;
  vec3 direct = (albedo * ndl + vec3(spec)) * light.color * (light.intensity * att);
  return ambient * albedo + shadow * direct;
}
