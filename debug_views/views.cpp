#include "debug_views/views.hpp"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "gbuffer.hpp"
#include "shading.hpp"

namespace ew {

bool drawnAfterViews(std::string_view r) { return r.starts_with("Overlay.") || r.starts_with("Debug."); }

namespace {

bool isFloatColour(GLenum f) {
  return f == GL_RGBA16F || f == GL_RGBA32F || f == GL_RGB16F || f == GL_RGB32F || f == GL_R11F_G11F_B10F ||
         f == GL_RG16F || f == GL_RG32F || f == GL_R16F || f == GL_R32F;
}

// "mode[*scale][:label]" -> a view of `resource`; false for an unknown mode or a bad scale.
bool parseMode(std::string_view token, const std::string& resource, ViewSpec& v) {
  std::string_view mode = token, label;
  if (const size_t colon = token.find(':'); colon != std::string_view::npos) {
    mode = token.substr(0, colon);
    label = token.substr(colon + 1);
  }
  v = {};
  v.resource = resource;
  if (const size_t star = mode.find('*'); star != std::string_view::npos) {
    const std::string number(mode.substr(star + 1));
    char* end = nullptr;
    v.scale = std::strtof(number.c_str(), &end);
    if (number.empty() || *end != '\0' || !std::isfinite(v.scale) || v.scale <= 0.0f) return false;
    mode = mode.substr(0, star);
  }
  static constexpr std::pair<const char*, ViewMode> kModes[] = {
      {"colour", ViewMode::Colour}, {"display", ViewMode::Display}, {"normal", ViewMode::Normal},
      {"linear", ViewMode::Linear}, {"raw", ViewMode::Raw},         {"luminance", ViewMode::Luminance}};
  bool known = false;
  for (const auto& [n, m] : kModes)
    if (mode == n) v.mode = m, known = true;
  if (mode.size() == 1 && std::string_view("rgba").find(mode[0]) != std::string_view::npos) {
    v.mode = ViewMode::Component;
    v.component = static_cast<int>(std::string_view("rgba").find(mode[0]));
    known = true;
  }
  v.label = std::string(label.empty() ? token : label);
  return known;
}

// The modes a texture is shown in: its G-buffer row's, else its format's.
std::string modesOf(const std::string& name, GLenum format) {
  for (const GBufferChannel& c : kGBufferChannels)
    if (name == c.name) return c.views;
  if (isDepthFormat(format)) return "linear";
  if (isFloatColour(format)) return "luminance colour";
  return format == GL_RGBA8 || format == GL_SRGB8_ALPHA8 ? "display" : "colour";
}

}  // namespace

std::vector<ViewSpec> listViews(const RenderGraph& graph) {
  std::vector<ViewSpec> out;
  for (uint32_t i = 0; i < graph.count(); ++i) {
    const std::string& name = graph.name(TexId{i});
    // Not this frame's: an effect switched off leaves its textures in the graph, stale.
    if (drawnAfterViews(name) || !graph.declaredThisFrame(TexId{i})) continue;
    std::vector<ViewSpec> mine;
    const std::string modes = modesOf(name, graph.format(TexId{i}));
    size_t at = 0;
    while (at < modes.size()) {
      const size_t end = std::min(modes.find(' ', at), modes.size());
      ViewSpec v;
      if (end > at && parseMode(std::string_view(modes).substr(at, end - at), name, v)) mine.push_back(v);
      at = end + 1;
    }
    for (ViewSpec& v : mine) v.name = mine.size() == 1 ? name : name + ":" + v.label;
    out.insert(out.end(), mine.begin(), mine.end());
  }
  return out;
}

bool findView(const RenderGraph& graph, std::string_view name, ViewSpec& view, std::string& error) {
  const std::vector<ViewSpec> all = listViews(graph);
  for (const ViewSpec& v : all)
    if (v.name == name || v.resource == name) {
      view = v;
      return true;
    }
  const size_t colon = name.find(':');
  if (colon != std::string_view::npos) {
    const std::string resource(name.substr(0, colon));
    const TexId id = graph.find(resource);
    if (id.valid() && graph.declaredThisFrame(id) && !drawnAfterViews(resource) && parseMode(name.substr(colon + 1), resource, view)) {
      view.name = std::string(name);
      return true;
    }
  }
  std::string names;
  for (const ViewSpec& v : all) names += (names.empty() ? "" : ", ") + v.name;
  error = "no debug view '" + std::string(name) + "' (views: " + names +
          "; or TEXTURE:MODE with a mode of colour, display, normal, r, g, b, a, linear, raw, luminance)";
  return false;
}

bool hasColourBar(ViewMode m) {
  return m == ViewMode::Component || m == ViewMode::Linear || m == ViewMode::Raw || m == ViewMode::Luminance;
}

glm::vec3 barColour(ViewMode m, float t) {
  t = std::clamp(t, 0.0f, 1.0f);
  if (m == ViewMode::Luminance) return colourMap("turbo", t);
  // Depth: near bright, far dark.
  if (m == ViewMode::Linear || m == ViewMode::Raw) return colourMap("viridis", 1.0f - t);
  return colourMap("viridis", t);
}

float linearDepth(float window, float n, float f) {
  const float z = window * 2.0f - 1.0f;
  return 2.0f * n * f / (f + n - z * (f - n));
}

glm::vec2 projectionPlanes(const glm::mat4& p) {
  // Third column of a GL projection: -(f + n) / (f - n) and -2 f n / (f - n).
  const float a = p[2][2], b = p[3][2];
  return {b / (a - 1.0f), b / (a + 1.0f)};
}

glm::vec3 mapTexel(const ViewSpec& v, glm::vec4 texel, const ViewRange& r) {
  const auto along = [&](float x) { return (x - r.lo) / (r.hi - r.lo); };
  switch (v.mode) {
    case ViewMode::Colour:
      return {srgbEncode(texel.x * v.scale), srgbEncode(texel.y * v.scale), srgbEncode(texel.z * v.scale)};
    case ViewMode::Display: return glm::clamp(glm::vec3(texel), 0.0f, 1.0f);
    case ViewMode::Normal: return glm::clamp(glm::vec3(texel) * 0.5f + 0.5f, 0.0f, 1.0f);
    case ViewMode::Component: return barColour(v.mode, along(texel[v.component] * v.scale));
    case ViewMode::Linear:
      return texel.x >= 1.0f ? glm::vec3(0.0f) : barColour(v.mode, along(linearDepth(texel.x, r.nearZ, r.farZ)));
    case ViewMode::Raw: return texel.x >= 1.0f ? glm::vec3(0.0f) : barColour(v.mode, along(texel.x));
    case ViewMode::Luminance: {
      const float l = luminance(glm::vec3(texel) * v.scale);
      return l > 0.0f ? barColour(v.mode, along(std::log2(l / r.reference))) : glm::vec3(0.0f);
    }
  }
  return glm::vec3(0.0f);
}

glm::vec3 colourMap(const char* name, float t) {
  const float value = std::clamp(t, 0.0f, 1.0f);
  OIIO::ImageBuf src(OIIO::ImageSpec(1, 1, 1, OIIO::TypeDesc::FLOAT), &const_cast<float&>(value));
  const OIIO::ImageBuf mapped = OIIO::ImageBufAlgo::color_map(src, 0, name);
  glm::vec3 c(0.0f);
  mapped.get_pixels(mapped.roi(), OIIO::TypeDesc::FLOAT, &c[0]);
  return c;
}

std::vector<float> colourMapTable(const char* name) {
  std::vector<float> ramp(VIEW_LUT_SIZE), rgb(VIEW_LUT_SIZE * 3);
  for (int i = 0; i < VIEW_LUT_SIZE; ++i) ramp[i] = static_cast<float>(i) / (VIEW_LUT_SIZE - 1);
  OIIO::ImageBuf src(OIIO::ImageSpec(VIEW_LUT_SIZE, 1, 1, OIIO::TypeDesc::FLOAT), ramp.data());
  const OIIO::ImageBuf mapped = OIIO::ImageBufAlgo::color_map(src, 0, name);
  mapped.get_pixels(mapped.roi(), OIIO::TypeDesc::FLOAT, rgb.data());
  return rgb;
}

}  // namespace ew
