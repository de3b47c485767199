#include "debug_views/inspector.hpp"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <stdexcept>

#include "debug_views/exr_dump.hpp"
#include "debug_views/probe.hpp"
#include "gbuffer.hpp"

namespace ew {

Inspector::Inspector(Renderer& renderer, UiInfo& info, bool windowed) : renderer_(renderer), info_(info), windowed_(windowed) {
  renderer_.view = [this](RenderGraph& g, const FrameInputs& f, TexId ldr) { return draw(g, f, ldr); };
}

Inspector::~Inspector() { renderer_.view = nullptr; }

void Inspector::select(const std::string& choice) {
  layout_ = Layout::Single;
  view_.clear();
  choice_ = choice;
  if (choice == "grid") {
    layout_ = Layout::Grid;
    choice_.clear();
  } else if (choice.starts_with("split:")) {
    layout_ = Layout::Split;
    choice_ = choice.substr(6);
    if (choice_.empty()) throw std::runtime_error("--view split:NAME needs a view's name");
  }
}

void Inspector::poll(GLFWwindow* window) {
  const int keys[5] = {GLFW_KEY_V, GLFW_KEY_G, GLFW_KEY_C, GLFW_KEY_P, GLFW_KEY_X};
  bool pressed[5];
  for (int k = 0; k < 5; ++k) {
    const bool now = glfwGetKey(window, keys[k]) == GLFW_PRESS;
    pressed[k] = now && !down_[k];
    down_[k] = now;
  }
  const bool shift = glfwGetKey(window, GLFW_KEY_LEFT_SHIFT) == GLFW_PRESS || glfwGetKey(window, GLFW_KEY_RIGHT_SHIFT) == GLFW_PRESS;
  if (pressed[0]) cycleStep_ += shift ? -1 : 1;
  if (pressed[1]) layout_ = layout_ == Layout::Grid ? Layout::Single : Layout::Grid;
  if (pressed[2]) {
    layout_ = layout_ == Layout::Split ? Layout::Single : Layout::Split;
    if (layout_ == Layout::Split && view_.empty()) cycleStep_ = 1;  // something to show beside the frame
  }
  if (pressed[3]) probing_ = !probing_;
  if (pressed[4]) dumpRequested_ = true;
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

std::filesystem::path Inspector::dumpExr(const std::filesystem::path& dir, int frameNumber, const std::string& tourStop) const {
  if (!last_) throw std::runtime_error("--dump-exr: no frame was drawn");
  const std::filesystem::path path = exrDumpPath(dir, frameNumber, tourStop);
  std::string error;
  if (!writeExrDump(path, gatherExrDump(renderer_.graph, *last_, frameNumber, tourStop), error)) throw std::runtime_error(error);
  return path;
}

TexId Inspector::draw(RenderGraph& graph, const FrameInputs& frame, TexId ldr) {
  last_ = frame;
  ++frames_;
  const std::vector<ViewSpec> views = listViews(graph);
  ViewSpec current;
  std::string error;
  if (!choice_.empty()) {  // --view's name, now that the graph holds every texture
    if (!findView(graph, choice_, current, error)) throw std::runtime_error("--view: " + error);
    view_ = current.name;
    choice_.clear();
  }
  if (cycleStep_ != 0 && !views.empty()) {  // V and Shift+V: through the views, then none
    int at = -1;
    for (size_t i = 0; i < views.size(); ++i)
      if (views[i].name == view_) at = static_cast<int>(i);
    const int n = static_cast<int>(views.size()) + 1;
    at = ((at + 1 + cycleStep_) % n + n) % n - 1;
    view_ = at < 0 ? "" : views[static_cast<size_t>(at)].name;
    cycleStep_ = 0;
  }
  if (!view_.empty() && !findView(graph, view_, current, error)) view_.clear();  // its texture went away

  info_.inspect.clear();
  info_.labels.clear();
  if (dumpRequested_) {
    dumpRequested_ = false;
    try {
      info_.inspect.push_back("wrote " + dumpExr(".", frames_, stop).string());
    } catch (const std::exception& e) {
      info_.inspect.push_back(e.what());
    }
  }
  if (windowed_) {
    std::string where = "none";
    for (size_t i = 0; i < views.size(); ++i)
      if (views[i].name == view_) where = view_ + " (" + std::to_string(i + 1) + "/" + std::to_string(views.size()) + ")";
    info_.inspect.push_back("view " + (layout_ == Layout::Grid ? std::string("grid of all") : where) +
                            (layout_ == Layout::Split ? ", split" : ""));
    info_.inspect.push_back("V/Shift+V view  G grid  C split  P probe  X dump EXR");
  }
  if (probing_ && mouse_.x >= 0 && mouse_.y >= 0 && mouse_.x < graph.width() && mouse_.y < graph.height())
    for (const std::string& line : probeSummary(probePixel(graph, frame, renderer_.lighting.settings, mouse_.x, mouse_.y)))
      info_.inspect.push_back(line);

  std::vector<ViewCell> cells;
  if (layout_ == Layout::Grid) {
    for (const ViewSpec& v : views) cells.push_back({v, {}, {}});
  } else if (!view_.empty()) {
    cells.push_back({current, {}, {}});
    for (const GBufferChannel& ch : kGBufferChannels)
      if (current.resource == ch.name) cells.back().caption = std::string(" (") + ch.contents + ")";
    if (current.mode == ViewMode::Luminance)
      cells.back().caption = " (EV: stops from mid-grey, luminance " + std::to_string(0.18f / pass_.settings.exposure).substr(0, 5) + ")";
    if (layout_ == Layout::Split) {
      ViewSpec final;
      final.name = "final (" + graph.name(ldr) + ")";
      final.resource = graph.name(ldr);
      final.mode = ViewMode::Display;
      cells.push_back({final, {}, {}});
    }
  }
  // Headless, a view is the picture: the stats box would cover it (the window keeps it: keys).
  if (!windowed_ && !cells.empty()) info_.details = false;
  if (cells.empty()) return ldr;
  for (ViewCell& c : cells) c.range = pass_.range(graph, frame, c.view);
  const TexId out = pass_.add(graph, cells);
  info_.labels = pass_.labels();
  return out;
}

}  // namespace ew
