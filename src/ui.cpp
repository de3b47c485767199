#include "ui.hpp"

#include <imgui.h>
#include <backends/imgui_impl_glfw.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>

namespace ew {

Ui::Ui(GLFWwindow* window) : window_(window) {
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;  // nothing to remember between runs
  io.LogFilename = nullptr;
  if (std::filesystem::is_regular_file(EDELWEISS_FONT)) {
    io.Fonts->AddFontFromFileTTF(EDELWEISS_FONT, 17.0f);
  } else {
    std::fprintf(stderr, "overlay: font %s not found (package fonts-dejavu-core); using ImGui's built-in font\n",
                 EDELWEISS_FONT);
    io.Fonts->AddFontDefault();
  }
  // Build the atlas now: NewFrame insists on it; the overlay pass uploads it on first use.
  unsigned char* pixels = nullptr;
  int w = 0, h = 0;
  io.Fonts->GetTexDataAsAlpha8(&pixels, &w, &h);
  ImGui::StyleColorsDark();
  if (window_) ImGui_ImplGlfw_InitForOpenGL(window_, true);
}

Ui::~Ui() {
  if (window_) ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
}

const ImDrawData* Ui::build(const UiInfo& info, int width, int height, float dt) {
  // ImGui sizes new windows and tables in one frame and shows them from the next. A headless
  // frame is a snapshot written to a file, so it is laid out twice; a window catches up by itself.
  if (!window_ || ImGui::GetFrameCount() == 0) {
    layout(info, width, height, dt);
    ImGui::EndFrame();
  }
  layout(info, width, height, dt);
  ImGui::Render();
  return ImGui::GetDrawData();
}

void Ui::layout(const UiInfo& info, int width, int height, float dt) {
  ImGuiIO& io = ImGui::GetIO();
  if (window_) {
    ImGui_ImplGlfw_NewFrame();  // display size, HiDPI scale, input
  } else {
    io.DisplaySize = ImVec2(static_cast<float>(width), static_cast<float>(height));
    io.DisplayFramebufferScale = ImVec2(1, 1);
  }
  io.DeltaTime = dt > 0.0f ? dt : 1.0f / 60.0f;
  // Text sized for the frame: readable at 720p, not covering a 320x180 test frame.
  io.FontGlobalScale = std::clamp(io.DisplaySize.y / 720.0f, 0.6f, 2.0f);
  ImGui::NewFrame();

  const ImGuiWindowFlags fixed = ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize |
                                 ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoFocusOnAppearing |
                                 ImGuiWindowFlags_NoNav | ImGuiWindowFlags_NoMove;
  const bool wanted = info.details || !info.lines.empty() || !info.inspect.empty() || info.panel;
  // The box scaled as a whole (font, paddings, spacings) to fit a small frame, below the font's
  // floor above if need be: the tour's counts at 160x90 ran off its right edge, the window's
  // times off its bottom. Measured before the window exists, at the unscaled font; the window's
  // panel is left out (its widgets size themselves, and the window it appears in can grow).
  const ImGuiStyle& style = ImGui::GetStyle();
  const std::string heading = "Edelweiss - " + info.title, where = info.renderer + ", " + info.platform,
                    size = std::to_string(width) + " x " + std::to_string(height);
  const bool table = info.details && info.profiler && !info.profiler->passes().empty();
  float wide = 0.0f, tall = 0.0f;
  const auto measure = [&](const std::string& text, float fixedWide, float fixedHigh) {
    wide = std::max(wide, ImGui::CalcTextSize(text.c_str()).x + fixedWide);
    tall += ImGui::GetFontSize() + style.ItemSpacing.y + fixedHigh;
  };
  if (info.details)
    for (const std::string* t : {&heading, &where, &size}) measure(*t, 0.0f, 0.0f);
  if (table) {  // a row: the name and "%8.2f ms" in two cells, each padded on both sides
    const float cells = 4.0f * style.CellPadding.x + style.ItemSpacing.x;
    for (const auto& pass : info.profiler->passes()) measure(pass + "12345.78 ms", cells, 2.0f * style.CellPadding.y);
    measure("frame12345.78 ms", cells, 2.0f * style.CellPadding.y);
    measure(std::string("(") + info.profiler->modeName() + ")", 0.0f, 0.0f);
  }
  for (const std::string& line : info.lines) measure(line, 0.0f, 0.0f);
  for (const std::string& line : info.inspect) measure(line, 0.0f, 0.0f);
  if (!info.inspect.empty() || info.panel) tall += style.ItemSpacing.y;  // the separator
  wide += 2.0f * style.WindowPadding.x;
  tall += 2.0f * style.WindowPadding.y;
  const float fit = std::min(1.0f, std::min((io.DisplaySize.x - 20.0f) / wide, (io.DisplaySize.y - 20.0f) / tall));
  const bool stats = wanted && fit >= 0.01f;  // a frame with no room inside the 10-pixel margin gets no box
  if (stats) {
    ImGui::SetNextWindowPos(ImVec2(10, 10));
    ImGui::SetNextWindowBgAlpha(0.55f);
    ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(style.WindowPadding.x * fit, style.WindowPadding.y * fit));
    ImGui::PushStyleVar(ImGuiStyleVar_ItemSpacing, ImVec2(style.ItemSpacing.x * fit, style.ItemSpacing.y * fit));
    ImGui::PushStyleVar(ImGuiStyleVar_CellPadding, ImVec2(style.CellPadding.x * fit, style.CellPadding.y * fit));
    // and ImGui's least window size (32x32) too: at 64x36 it ran the box to the bottom row
    ImGui::PushStyleVar(ImGuiStyleVar_WindowMinSize, ImVec2(style.WindowMinSize.x * fit, style.WindowMinSize.y * fit));
  }
  if (stats && ImGui::Begin("Stats", nullptr, fixed)) {
    ImGui::SetWindowFontScale(fit);
    if (info.details) {
      ImGui::TextUnformatted(heading.c_str());
      ImGui::TextDisabled("%s", where.c_str());
      ImGui::TextDisabled("%s", size.c_str());
    }
    if (table && ImGui::BeginTable("passes", 2, ImGuiTableFlags_SizingFixedFit)) {
      double total = 0;
      const auto row = [](const char* name, double ms) {
        ImGui::TableNextRow();
        ImGui::TableNextColumn();
        ImGui::TextUnformatted(name);
        ImGui::TableNextColumn();
        ImGui::Text("%8.2f ms", ms);
      };
      for (const auto& pass : info.profiler->passes()) {
        const double ms = info.profiler->figure(pass).meanMs;
        total += ms;
        row(pass.c_str(), ms);
      }
      row("frame", total);
      ImGui::EndTable();
      ImGui::TextDisabled("(%s)", info.profiler->modeName());
    }
    for (const std::string& line : info.lines) ImGui::TextUnformatted(line.c_str());
    if (!info.inspect.empty() || info.panel) ImGui::Separator();
    if (info.panel) info.panel();
    for (const std::string& line : info.inspect) ImGui::TextUnformatted(line.c_str());
  }
  if (stats) {
    ImGui::End();  // whatever Begin returned
    ImGui::PopStyleVar(4);
  }

  // Labels with a one-pixel shadow, so they read on any colour.
  ImDrawList* fg = ImGui::GetForegroundDrawList();
  for (const ScreenLabel& l : info.labels) {
    const ImVec2 size = ImGui::CalcTextSize(l.text.c_str());
    const ImVec2 at(l.x - l.alignX * size.x, l.y);
    fg->AddText(ImVec2(at.x + 1, at.y + 1), IM_COL32(0, 0, 0, 255), l.text.c_str());
    fg->AddText(at, IM_COL32(255, 255, 255, 255), l.text.c_str());
  }

  if (!info.label.empty() && info.labelAlpha > 0.0f) {
    // 1.6 times the text size, less where the label would not fit in 90% of a small frame. The
    // window's size is set here, not auto-fitted: auto-fit lags a frame behind a new font scale,
    // which clipped the label of a single rendered frame (the sheet's).
    const ImVec2 text = ImGui::CalcTextSize(info.label.c_str()), pad = ImGui::GetStyle().WindowPadding;
    const float scale = std::min(1.6f, 0.9f * io.DisplaySize.x / std::max(text.x + 2.0f * pad.x, 1.0f));
    ImGui::SetNextWindowPos(ImVec2(io.DisplaySize.x * 0.5f, io.DisplaySize.y * 0.95f), 0, ImVec2(0.5f, 1.0f));
    ImGui::SetNextWindowSize(ImVec2(text.x * scale + 2.0f * pad.x, text.y * scale + 2.0f * pad.y));
    ImGui::SetNextWindowBgAlpha(0.45f * info.labelAlpha);
    ImGui::PushStyleVar(ImGuiStyleVar_Alpha, info.labelAlpha);
    if (ImGui::Begin("Label", nullptr, fixed)) {
      ImGui::SetWindowFontScale(scale);
      ImGui::TextUnformatted(info.label.c_str());
    }
    ImGui::End();
    ImGui::PopStyleVar();
  }
}

}  // namespace ew
