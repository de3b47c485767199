#include "debug_views/probe.hpp"

#include "common/bindings.h"

#include <cstdio>
#include <stdexcept>

#include "debug_views/exr_dump.hpp"
#include "debug_views/views.hpp"
#include "shading.hpp"

namespace ew {

namespace {

// One texel (x, y from the bottom, as GL stores it): RGBA, or depth in [0].
glm::vec4 texel(const RenderGraph& graph, TexId id, glm::ivec2 t) {
  glm::vec4 v(0.0f);
  const bool depth = isDepthFormat(graph.format(id));
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glGetTextureSubImage(graph.glName(id), 0, t.x, t.y, 0, 1, 1, 1, depth ? GL_DEPTH_COMPONENT : GL_RGBA, GL_FLOAT,
                       static_cast<GLsizei>(sizeof v), &v[0]);
  return v;
}

nlohmann::json vec(const float* v, size_t n) { return std::vector<float>(v, v + n); }

}  // namespace

nlohmann::json probePixel(const RenderGraph& graph, const FrameInputs& frame, const LightingSettings& lighting, int x, int y) {
  const int w = graph.width(), h = graph.height();
  if (x < 0 || y < 0 || x >= w || y >= h)
    throw std::runtime_error("--probe " + std::to_string(x) + "," + std::to_string(y) + ": outside the " + std::to_string(w) + "x" +
                             std::to_string(h) + " frame");
  const glm::ivec2 p(x, h - 1 - y);  // GL's pixel
  nlohmann::json out;
  out["pixel"] = {x, y};
  out["frameSize"] = {w, h};
  nlohmann::json& buffers = out["buffers"];
  for (uint32_t i = 0; i < graph.count(); ++i) {
    const TexId id{i};
    const std::string& name = graph.name(id);
    const glm::ivec2 s = graph.size(id);
    // The frame's size, or Bloom's (a texel per BLOOM_DOWNSAMPLE pixels, the size rounded up).
    const int k = BLOOM_DOWNSAMPLE;
    const bool full = s == glm::ivec2(w, h), bloom = s == glm::ivec2((w + k - 1) / k, (h + k - 1) / k);
    if (drawnAfterViews(name) || !graph.declaredThisFrame(id) || !(full || bloom)) continue;  // not an earlier frame's
    const glm::ivec2 t = full ? p : p / k;
    const glm::vec4 v = texel(graph, id, t);
    buffers[name] = {{"texel", {t.x, s.y - 1 - t.y}}, {"value", vec(&v[0], exrComponents(graph.format(id)).size())}};
  }

  const TexId depthId = graph.find("GBuffer.Depth"), normalId = graph.find("GBuffer.Normal");
  if (!depthId.valid() || !normalId.valid()) return out;
  const float depth = texel(graph, depthId, p).x;
  out["depth"] = depth;
  if (!(depth < 1.0f)) {
    out["world"] = nullptr;  // nothing drawn here
    return out;
  }
  const glm::vec2 ndc = (glm::vec2(p) + 0.5f) / glm::vec2(w, h) * 2.0f - 1.0f;
  const glm::vec4 world = frame.invViewProj * glm::vec4(ndc, depth * 2.0f - 1.0f, 1.0f);
  const glm::vec3 P = glm::vec3(world) / world.w;
  const glm::vec2 planes = projectionPlanes(frame.proj);
  out["world"] = vec(&P[0], 3);
  out["eyeDistance"] = linearDepth(depth, planes.x, planes.y);

  const TexId mapId = graph.find("Shadow.Depth");
  if (!mapId.valid()) return out;
  const glm::vec3 N = glm::normalize(glm::vec3(texel(graph, normalId, p)));
  const glm::vec3 at = P + N * lighting.normalOffset;
  const int size = graph.size(mapId).x;
  const ShadowLookup s = shadowLookup(frame.lightView.viewProj, at, lighting.shadowBias, size,
                                      [&](glm::ivec2 t) { return texel(graph, mapId, t).x; });
  nlohmann::json& j = out["shadow"];
  j["map"] = "Shadow.Depth";
  j["mapSize"] = size;
  j["normalOffset"] = lighting.normalOffset;
  j["bias"] = lighting.shadowBias;
  j["lookupPoint"] = vec(&at[0], 3);
  j["lightClip"] = vec(&s.clip[0], 4);
  j["inside"] = s.inside;
  if (s.inside) {
    j["lightUv"] = vec(&s.window[0], 2);
    j["lightDepth"] = s.window.z;
    j["reference"] = s.reference;
    j["texel"] = {s.texel.x, s.texel.y};
    j["storedDepth"] = s.taps[4];
    j["taps"] = vec(s.taps, 9);
    j["lit"] = s.lit;
  }
  j["pcf"] = s.factor;
  return out;
}

std::vector<std::string> probeSummary(const nlohmann::json& j) {
  std::vector<std::string> lines;
  char text[256];
  std::snprintf(text, sizeof text, "probe %d,%d", j["pixel"][0].get<int>(), j["pixel"][1].get<int>());
  lines.push_back(text);
  for (const auto& [name, b] : j["buffers"].items()) {
    std::string values;
    for (const auto& v : b["value"]) {
      std::snprintf(text, sizeof text, "%s%.4g", values.empty() ? "" : " ", v.get<double>());
      values += text;
    }
    lines.push_back("  " + name + ": " + values);
  }
  if (j.contains("world") && !j["world"].is_null()) {
    std::snprintf(text, sizeof text, "  world %.3f %.3f %.3f, %.3f m from the eye", j["world"][0].get<double>(), j["world"][1].get<double>(),
                  j["world"][2].get<double>(), j["eyeDistance"].get<double>());
    lines.push_back(text);
  }
  if (j.contains("shadow")) {
    const auto& s = j["shadow"];
    if (s["inside"].get<bool>())
      std::snprintf(text, sizeof text, "  shadow: light depth %.6f, stored %.6f, PCF %d/9", s["reference"].get<double>(),
                    s["storedDepth"].get<double>(), s["lit"].get<int>());
    else
      std::snprintf(text, sizeof text, "  shadow: outside the light's frustum (lit)");
    lines.push_back(text);
  }
  return lines;
}

}  // namespace ew
