#include "debug_views/view_pass.hpp"

#include <glm/gtc/type_ptr.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "gl/shader.hpp"

namespace ew {

namespace {

gl::Texture lutTexture(const char* name, const std::string& label) {
  gl::Texture t = gl::createTexture(GL_TEXTURE_2D, label);
  const std::vector<float> rgb = colourMapTable(name);
  glTextureStorage2D(t.id(), 1, GL_RGB32F, VIEW_LUT_SIZE, 1);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTextureSubImage2D(t.id(), 0, 0, 0, VIEW_LUT_SIZE, 1, GL_RGB, GL_FLOAT, rgb.data());
  glTextureParameteri(t.id(), GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTextureParameteri(t.id(), GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTextureParameteri(t.id(), GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTextureParameteri(t.id(), GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  return t;
}

std::string number(float v, const char* unit = "") {
  char text[48];
  const float a = std::abs(v);
  std::snprintf(text, sizeof text, a != 0.0f && a < 0.01f ? "%.2e%s" : a < 10.0f ? "%.3g%s" : "%.4g%s", v, unit);
  return text;
}

// Columns and rows for n images of these aspects in a w x h frame: the layout whose images,
// each fitted into its cell, cover the most area.
int bestColumns(std::span<const float> aspects, int w, int h) {
  const int n = static_cast<int>(aspects.size());
  int best = 1;
  double bestArea = -1.0;
  for (int c = 1; c <= n; ++c) {
    const int r = (n + c - 1) / c;
    const double cw = static_cast<double>(w) / c, ch = static_cast<double>(h) / r;
    double area = 0.0;
    for (float a : aspects) {
      const double ih = std::min(ch, cw / a);
      area += ih * ih * a;
    }
    if (area >= bestArea * (1.0 - 1e-4)) bestArea = area, best = c;  // ties: side by side
  }
  return best;
}

}  // namespace

DebugViewPass::DebugViewPass() : viridis_(lutTexture("viridis", "DebugView.Viridis")), turbo_(lutTexture("turbo", "DebugView.Turbo")) {
  variant(ViewMode::Colour, Draw::Taps);  // so a shader error shows at start-up
}

const DebugViewPass::Variant& DebugViewPass::variant(ViewMode mode, Draw draw) {
  if (auto it = variants_.find({mode, draw}); it != variants_.end()) return it->second;
  const bool bar = draw == Draw::Bar;
  const std::string defines = "#define VIEW_MODE " + std::to_string(static_cast<int>(mode)) + "\n#define VIEW_BAR " + (bar ? "1" : "0") +
                              "\n#define VIEW_ONE_TAP " + (draw == Draw::OneTap ? "1" : "0") + "\n";
  const std::string label = "DebugView.Program." + std::to_string(static_cast<int>(mode)) + (bar ? ".Bar" : draw == Draw::OneTap ? ".OneTap" : "");
  gl::Program p = buildProgram(label, {{GL_VERTEX_SHADER, "common/fullscreen.vert"}, {GL_FRAGMENT_SHADER, "debug_views/view.frag"}}, defines);
  Variant v{std::move(p), 0};
  v.rect = requireUniform(v.program, "u_rect");
  // The uniforms each variant's mapping reads (view.frag's mapTexel and bar); the others are
  // compiled out.
  const bool mapped = hasColourBar(mode);
  if (!bar && (mode == ViewMode::Colour || mode == ViewMode::Component || mode == ViewMode::Luminance))
    v.scale = requireUniform(v.program, "u_scale");
  if (!bar && mapped) v.range = requireUniform(v.program, "u_range");
  if (!bar && mode == ViewMode::Component) v.component = requireUniform(v.program, "u_component");
  if (!bar && mode == ViewMode::Linear) v.planes = requireUniform(v.program, "u_planes");
  if (!bar && mode == ViewMode::Luminance) v.reference = requireUniform(v.program, "u_reference");
  return variants_.emplace(std::make_pair(mode, draw), std::move(v)).first->second;
}

ViewRange DebugViewPass::range(const RenderGraph& graph, const FrameInputs& frame, const ViewSpec& v) const {
  ViewRange r;
  const bool light = v.resource.starts_with("Shadow.");
  const glm::vec2 planes = projectionPlanes(light ? frame.lightView.proj : frame.proj);
  r.nearZ = planes.x;
  r.farZ = planes.y;
  r.reference = 0.18f / settings.exposure;
  switch (v.mode) {
    case ViewMode::Component: {  // 0 .. the largest value drawn, so a dim channel still reads
      const TexId id = graph.find(v.resource);
      r.lo = 0.0f, r.hi = 0.0f;
      if (id.valid()) {
        const std::vector<float> t = graph.readRGBA(id);
        for (size_t i = static_cast<size_t>(v.component); i < t.size(); i += 4) r.hi = std::max(r.hi, t[i] * v.scale);
      }
      if (!(r.hi > 0.0f)) r.hi = v.scale;
      break;
    }
    case ViewMode::Luminance: r.lo = settings.stopsMin, r.hi = settings.stopsMax; break;
    case ViewMode::Linear:
    case ViewMode::Raw: {
      const TexId id = graph.find(v.resource);
      float lo = std::numeric_limits<float>::max(), hi = -lo;
      if (id.valid())
        for (float d : graph.readRGBA(id)) {
          if (!(d < 1.0f)) continue;  // nothing drawn there (and no NaN)
          const float x = v.mode == ViewMode::Linear ? linearDepth(d, r.nearZ, r.farZ) : d;
          lo = std::min(lo, x), hi = std::max(hi, x);
        }
      if (lo > hi) lo = v.mode == ViewMode::Linear ? r.nearZ : 0.0f, hi = v.mode == ViewMode::Linear ? r.farZ : 1.0f;
      if (hi <= lo) hi = lo + std::max(std::abs(lo) * 1e-6f, 1e-7f);  // a flat map still maps
      r.lo = lo, r.hi = hi;
      break;
    }
    default: break;
  }
  return r;
}

TexId DebugViewPass::add(RenderGraph& graph, std::span<const ViewCell> cells) {
  auto scope = graph.pass("DebugView");
  const TexId out = graph.texture("Debug.View", {GL_RGBA8, SizeRule::Full});
  const glm::ivec2 size = graph.size(out);
  glBindFramebuffer(GL_FRAMEBUFFER, graph.framebuffer("DebugView.FB", {out}));
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_BLEND);
  glEnable(GL_SCISSOR_TEST);
  const auto fill = [](glm::ivec4 r, float grey) {
    glScissor(r.x, r.y, r.z, r.w);
    const float c[4] = {grey, grey, grey, 1.0f};
    glClearBufferfv(GL_COLOR, 0, c);
  };
  fill({0, 0, size.x, size.y}, 0.12f);  // letterbox: no colour map reaches this grey

  rects_.clear();
  bars_.clear();
  labels_.clear();
  std::vector<float> aspects;
  for (const ViewCell& c : cells) {
    const glm::ivec2 s = graph.size(graph.find(c.view.resource));
    aspects.push_back(static_cast<float>(s.x) / static_cast<float>(std::max(s.y, 1)));
  }
  const int columns = cells.empty() ? 1 : bestColumns(aspects, size.x, size.y);
  const int rows = std::max(1, (static_cast<int>(cells.size()) + columns - 1) / columns);
  const int gap = cells.size() > 1 ? 2 : 0;
  // The overlay's font size at this frame height (ui.cpp scales 17 px by height / 720).
  const float font = 17.0f * std::clamp(static_cast<float>(size.y) / 720.0f, 0.6f, 2.0f);

  glBindTextureUnit(TEX_VIEW_VIRIDIS, viridis_.id());
  glBindTextureUnit(TEX_VIEW_TURBO, turbo_.id());
  for (size_t i = 0; i < cells.size(); ++i) {
    const ViewCell& c = cells[i];
    const int col = static_cast<int>(i) % columns, row = static_cast<int>(i) / columns;
    // Cells from the top left; GL's y runs up.
    const int x0 = size.x * col / columns, x1 = size.x * (col + 1) / columns;
    const int y1 = size.y - size.y * row / rows, y0 = size.y - size.y * (row + 1) / rows;
    const float cw = static_cast<float>(x1 - x0 - gap), ch = static_cast<float>(y1 - y0 - gap);
    const float ih = std::min(ch, cw / aspects[i]), iw = ih * aspects[i];
    const glm::ivec4 img(x0 + static_cast<int>(std::lround((cw - iw) * 0.5f)), y0 + static_cast<int>(std::lround((ch - ih) * 0.5f)),
                         std::max(1, static_cast<int>(std::lround(iw))), std::max(1, static_cast<int>(std::lround(ih))));
    rects_.push_back(img);

    glBindTextureUnit(TEX_VIEW_SOURCE, graph.glName(graph.find(c.view.resource)));
    // One texel a pixel (view.frag's tap count is 1 in both directions): the program without the loop.
    const glm::ivec2 s = graph.size(graph.find(c.view.resource));
    const bool oneTap = std::ceil(static_cast<float>(s.x) / static_cast<float>(img.z) - 1e-3f) <= 1.0f &&
                        std::ceil(static_cast<float>(s.y) / static_cast<float>(img.w) - 1e-3f) <= 1.0f;
    const auto draw = [&](glm::ivec4 r, Draw kind) {
      const Variant& v = variant(c.view.mode, kind);
      const GLuint p = v.program.id();
      glUseProgram(p);
      // Setting location -1 (a uniform this variant does not read) is a no-op in GL.
      glProgramUniform1i(p, v.component, c.view.component);
      glProgramUniform1f(p, v.scale, c.view.scale);
      glProgramUniform2f(p, v.range, c.range.lo, c.range.hi);
      glProgramUniform2f(p, v.planes, c.range.nearZ, c.range.farZ);
      glProgramUniform1f(p, v.reference, c.range.reference);
      glViewport(r.x, r.y, r.z, r.w);
      glScissor(r.x, r.y, r.z, r.w);
      glProgramUniform4f(p, v.rect, static_cast<float>(r.x), static_cast<float>(r.y), static_cast<float>(r.z), static_cast<float>(r.w));
      triangle_.draw();
    };
    draw(img, oneTap ? Draw::OneTap : Draw::Taps);

    const float top = static_cast<float>(size.y - (img.y + img.w));  // ImGui's y of the image's top
    if (cells.size() == 1)
      labels_.push_back({static_cast<float>(img.x) + 0.5f * static_cast<float>(img.z), top + 2.0f, c.view.name + c.caption, 0.5f});
    else
      labels_.push_back({static_cast<float>(img.x) + 4.0f, top + 2.0f, c.view.name});
    if (!settings.colourBars || !hasColourBar(c.view.mode)) continue;
    // The bar along the image's bottom, its numbers above it.
    const int bw = std::max(8, img.z * 3 / 5), bh = std::clamp(img.w / 28, 4, 14);
    const glm::ivec4 bar(img.x + (img.z - bw) / 2, img.y + std::max(3, static_cast<int>(font * 0.4f)), bw, bh);
    bars_.push_back(bar);
    fill({bar.x - 1, bar.y - 1, bar.z + 2, bar.w + 2}, 0.0f);
    draw(bar, Draw::Bar);
    const float labelY = static_cast<float>(size.y - (bar.y + bar.w)) - font - 1.0f;
    const float left = static_cast<float>(bar.x), right = static_cast<float>(bar.x + bar.z);
    const ViewRange& r = c.range;
    const float mid = 0.5f * (left + right);
    const bool roomy = bw > 200, narrow = bw < 140;  // roomy: words; narrow: one label for both ends
    const auto ends = [&](const std::string& lo, const std::string& hi, const char* unit) {
      if (narrow) {
        labels_.push_back({mid, labelY, lo + ".." + hi + unit, 0.5f});
      } else {
        labels_.push_back({left, labelY, (roomy && c.view.mode != ViewMode::Component ? "near " : "") + lo + unit});
        labels_.push_back({right, labelY, (roomy && c.view.mode != ViewMode::Component ? "far " : "") + hi + unit, 1.0f});
      }
    };
    switch (c.view.mode) {
      case ViewMode::Linear: ends(number(r.lo), number(r.hi), " m"); break;
      case ViewMode::Raw: {
        char lo[24], hi[24];
        std::snprintf(lo, sizeof lo, "%.5f", r.lo);
        std::snprintf(hi, sizeof hi, "%.5f", r.hi);
        ends(lo, hi, "");
        break;
      }
      case ViewMode::Component: ends(number(r.lo), number(r.hi), ""); break;
      case ViewMode::Luminance: {
        // A tick label every 2 stops where there is room, else the ends and mid-grey.
        const float span = r.hi - r.lo;
        const int step = bw > 260 ? 2 : bw > 120 ? 4 : 0;
        for (int s = static_cast<int>(std::ceil(r.lo)); s <= static_cast<int>(std::floor(r.hi)); ++s) {
          const bool end = s == static_cast<int>(std::ceil(r.lo)) || s == static_cast<int>(std::floor(r.hi));
          if (!(end || s == 0 || (step > 0 && s % step == 0))) continue;
          char text[16];
          std::snprintf(text, sizeof text, s == 0 ? "0 EV" : "%+d", s);
          labels_.push_back({left + (static_cast<float>(s) - r.lo) / span * static_cast<float>(bw), labelY, text, 0.5f});
        }
        break;
      }
      default: break;
    }
  }
  glDisable(GL_SCISSOR_TEST);
  glViewport(0, 0, size.x, size.y);
  return out;
}

}  // namespace ew
