#include "debug_views/inspector.hpp"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>

#include <stdexcept>

#include "debug_views/exr_dump.hpp"
#include "debug_views/probe.hpp"
#include "gbuffer.hpp"

namespace ew {

int ViewState::index(std::span<const std::string> names) const {
  for (size_t i = 0; i < names.size(); ++i)
    if (!view.empty() && names[i] == view) return static_cast<int>(i);
  return -1;
}

void ViewState::step(std::span<const std::string> names, int by) {
  const int n = static_cast<int>(names.size()) + 1;  // the views and none
  const int at = ((index(names) + 1 + by) % n + n) % n - 1;
  view = at < 0 ? "" : names[static_cast<size_t>(at)];
  if (view.empty() && layout == Layout::Split) layout = Layout::Single;  // nothing beside the frame
}

void ViewState::choose(std::span<const std::string> names, int i) {
  view = i >= 0 && static_cast<size_t>(i) < names.size() ? names[static_cast<size_t>(i)] : "";
  if (layout == Layout::Grid || (view.empty() && layout == Layout::Split)) layout = Layout::Single;
}

void ViewState::setGrid(bool on) {
  if (on) layout = Layout::Grid;
  else if (layout == Layout::Grid) layout = Layout::Single;
}

void ViewState::setSplit(bool on, std::span<const std::string> names) {
  if (!on) {
    if (layout == Layout::Split) layout = Layout::Single;
    return;
  }
  if (view.empty() && !names.empty()) view = names.front();  // something to show beside the frame
  if (!view.empty()) layout = Layout::Split;
}

Inspector::Inspector(Renderer& renderer, UiInfo& info, bool windowed) : renderer_(renderer), info_(info), windowed_(windowed) {
  renderer_.view = [this](RenderGraph& g, const FrameInputs& f, TexId ldr) { return draw(g, f, ldr); };
  if (windowed_) info_.panel = [this] { panel(); };
}

Inspector::~Inspector() {
  renderer_.view = nullptr;
  info_.panel = nullptr;
}

void Inspector::select(const std::string& choice) {
  state_ = {};
  choice_ = choice;
  if (choice == "grid") {
    state_.layout = ViewState::Layout::Grid;
    choice_.clear();
  } else if (choice.starts_with("split:")) {
    state_.layout = ViewState::Layout::Split;
    choice_ = choice.substr(6);
    if (choice_.empty()) throw std::runtime_error("--view split:NAME needs a view's name");
  }
}

void Inspector::poll(gl::Context& context) {
  GLFWwindow* window = context.window();
  int mods = 0;
  // Through the last frame's list (the next frame's is the same unless an effect was switched).
  if (context.pressed(GLFW_KEY_V, &mods)) state_.step(names_, (mods & GLFW_MOD_SHIFT) ? -1 : 1);
  if (context.pressed(GLFW_KEY_G)) state_.setGrid(state_.layout != ViewState::Layout::Grid);
  if (context.pressed(GLFW_KEY_C)) state_.setSplit(state_.layout != ViewState::Layout::Split, names_);
  if (context.pressed(GLFW_KEY_P)) probing_ = !probing_;
  if (context.pressed(GLFW_KEY_X)) dumpRequested_ = true;
  double cx = 0, cy = 0;
  int ww = 0, wh = 0, fw = 0, fh = 0;
  glfwGetCursorPos(window, &cx, &cy);
  glfwGetWindowSize(window, &ww, &wh);
  glfwGetFramebufferSize(window, &fw, &fh);
  mouse_ = ww > 0 && wh > 0 ? glm::ivec2(static_cast<int>(cx * fw / ww), static_cast<int>(cy * fh / wh)) : glm::ivec2(-1);
}

nlohmann::json Inspector::probe(int x, int y) const {
  if (!last_) throw std::runtime_error("--probe: no frame was drawn");
  return probePixel(renderer_.graph, *last_, renderer_.lighting.settings, x, y);
}

std::filesystem::path Inspector::dumpExr(const std::filesystem::path& path, int frameNumber) const {
  if (!last_) throw std::runtime_error("--dump-exr: no frame was drawn");
  std::string error;
  if (!writeExrDump(path, gatherExrDump(renderer_.graph, *last_, frameNumber, tour), error)) throw std::runtime_error(error);
  return path;
}

void Inspector::panel() {
  const std::string preview = state_.view.empty() ? "final image" : state_.view;
  ImGui::SetNextItemWidth(ImGui::GetFontSize() * 14.0f);
  if (ImGui::BeginCombo("view", preview.c_str())) {
    for (int i = -1; i < static_cast<int>(names_.size()); ++i) {
      const std::string& name = i < 0 ? std::string("final image") : names_[static_cast<size_t>(i)];
      const bool selected = i < 0 ? state_.view.empty() : i == state_.index(names_);
      if (ImGui::Selectable(name.c_str(), selected)) state_.choose(names_, i);
    }
    ImGui::EndCombo();
  }
  bool grid = state_.layout == ViewState::Layout::Grid, split = state_.layout == ViewState::Layout::Split;
  if (ImGui::Checkbox("grid", &grid)) state_.setGrid(grid);
  ImGui::SameLine();
  if (ImGui::Checkbox("split", &split)) state_.setSplit(split, names_);
}

TexId Inspector::draw(RenderGraph& graph, const FrameInputs& frame, TexId ldr) {
  last_ = frame;
  ++frames_;
  const std::vector<ViewSpec> views = listViews(graph);
  names_.clear();
  for (const ViewSpec& v : views) names_.push_back(v.name);
  ViewSpec current;
  std::string error;
  if (!choice_.empty()) {  // --view's name, now that the graph holds every texture
    if (!findView(graph, choice_, current, error)) throw std::runtime_error("--view: " + error);
    state_.view = current.name;
    choice_.clear();
  }
  // A view whose texture this frame did not draw (its effect switched off) stays chosen and comes
  // back with the effect; meanwhile the final image is shown, and says why.
  const bool absent = !state_.view.empty() && !findView(graph, state_.view, current, error);
  using Layout = ViewState::Layout;
  if (state_.view.empty() && state_.layout == Layout::Split) state_.layout = Layout::Single;

  info_.inspect.clear();
  info_.labels.clear();
  if (dumpRequested_) {
    dumpRequested_ = false;
    try {
      // Named after the stop during its dwell, as the window shows it.
      info_.inspect.push_back("wrote " + dumpExr(exrDumpPath(".", frames_, tour.dwelling ? tour.stop : ""), frames_).string());
    } catch (const std::exception& e) {
      info_.inspect.push_back(e.what());
    }
  }
  // The panel (panel()) shows the view, the grid and the split; the keys are listed under it.
  if (windowed_) info_.inspect.push_back("V/Shift+V view  G grid  C split  P probe  X dump EXR");
  if (absent && state_.layout != Layout::Grid) info_.inspect.push_back(state_.view + ": not drawn this frame (its effect is off)");
  if (probing_ && mouse_.x >= 0 && mouse_.y >= 0 && mouse_.x < graph.width() && mouse_.y < graph.height())
    for (const std::string& line : probeSummary(probePixel(graph, frame, renderer_.lighting.settings, mouse_.x, mouse_.y)))
      info_.inspect.push_back(line);

  std::vector<ViewCell> cells;
  if (state_.layout == Layout::Grid) {
    for (const ViewSpec& v : views) cells.push_back({v, {}, {}});
  } else if (!state_.view.empty() && !absent) {
    cells.push_back({current, {}, {}});
    for (const GBufferChannel& ch : kGBufferChannels)
      if (current.resource == ch.name) cells.back().caption = std::string(" (") + ch.contents + ")";
    if (current.mode == ViewMode::Luminance)
      cells.back().caption = " (EV: stops from mid-grey, luminance " + std::to_string(0.18f / pass_.settings.exposure).substr(0, 5) + ")";
    if (state_.layout == Layout::Split) {
      ViewSpec final;
      final.name = "final (" + graph.name(ldr) + ")";
      final.resource = graph.name(ldr);
      final.mode = ViewMode::Display;
      cells.push_back({final, {}, {}});
    }
  }
  // Headless, a view is the picture: the stats box would cover it (the window keeps it: keys).
  if (!windowed_ && !cells.empty()) info_.details = false;
  viewShown_ = !cells.empty();
  if (cells.empty()) return ldr;
  for (ViewCell& c : cells) c.range = pass_.range(graph, frame, c.view);
  const TexId out = pass_.add(graph, cells);
  info_.labels = pass_.labels();
  return out;
}

}  // namespace ew
