// What the executable uses of debug_views/: the chosen debug view (one, split beside the final
// image, or the grid of all), hooked into the renderer after Tonemap; the window's keys; the
// pixel probe under the mouse; EXR dumps. It fills the overlay's lines (the view, its keys, the
// probe) and labels (names, colour-bar numbers). Keys (on press; 1-9, Escape, Space and the
// arrows belong to the tour): V / Shift+V next / previous view (then none), G grid, C split
// (view beside the final image), P probe under the mouse, X dump an EXR into the current
// directory.
#pragma once
#include <nlohmann/json.hpp>

#include <filesystem>
#include <optional>
#include <string>

#include "debug_views/view_pass.hpp"
#include "renderer.hpp"
#include "ui.hpp"

struct GLFWwindow;

namespace ew {

class Inspector {
public:
  Inspector(Renderer& renderer, UiInfo& info, bool windowed);
  ~Inspector();
  Inspector(const Inspector&) = delete;
  Inspector& operator=(const Inspector&) = delete;

  // "" (none), a view's name (see findView), "grid", or "split:NAME". Checked against the
  // graph's textures when the next frame is drawn (they exist only then): a bad name throws there.
  void select(const std::string& choice);
  // The window's keys and mouse; call once per frame before rendering.
  void poll(GLFWwindow* window);

  // At the last frame drawn (pixel from the top left); throws when outside the frame.
  nlohmann::json probe(int x, int y) const;
  // Writes the last frame's dump into `dir`; returns the file, throws naming it on failure.
  std::filesystem::path dumpExr(const std::filesystem::path& dir, int frameNumber, const std::string& stop) const;

  std::string stop;  // the tour stop being shown, for the dump's header (set by the tour)
  DebugViewSettings& settings() { return pass_.settings; }

private:
  TexId draw(RenderGraph& graph, const FrameInputs& frame, TexId ldr);
  Renderer& renderer_;
  UiInfo& info_;
  bool windowed_;
  DebugViewPass pass_;
  enum class Layout { Single, Split, Grid } layout_ = Layout::Single;
  std::string choice_;       // as select() was given it, resolved at the next draw
  std::string view_;         // the resolved view's name; empty: none
  int cycleStep_ = 0;        // pending V / Shift+V presses
  bool probing_ = false, dumpRequested_ = false;
  glm::ivec2 mouse_{-1};
  std::optional<FrameInputs> last_;
  int frames_ = 0;
  bool down_[5] = {};
};

}  // namespace ew
