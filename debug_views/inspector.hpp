// What the executable uses of debug_views/: the chosen debug view (one, split beside the final
// image, or the grid of all), hooked into the renderer after Tonemap; the window's keys and the
// view chooser in its panel; the pixel probe under the mouse; EXR dumps. It fills the overlay's
// lines (the keys, the probe), its panel (the view) and its labels (names, colour-bar numbers).
// Keys (on press; 1-9, Escape, Space and the arrows belong to the tour): V / Shift+V next /
// previous view (then none), G grid, C split (view beside the final image), P probe under the
// mouse, X dump an EXR into the current directory. The panel's list, grid and split boxes and
// the keys change one ViewState, so they always agree.
#pragma once
#include <nlohmann/json.hpp>

#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "debug_views/exr_dump.hpp"
#include "debug_views/view_pass.hpp"
#include "gl/context.hpp"
#include "renderer.hpp"
#include "ui.hpp"


namespace ew {

// What the debug views show, as the keys and the panel change it. `names` are listViews' names,
// in its order.
struct ViewState {
  enum class Layout { Single, Split, Grid };
  Layout layout = Layout::Single;
  std::string view;  // the view shown (alone, or beside the final image); empty: the final image

  // Where `view` is in `names`; -1 for none (or a TEXTURE:MODE view the list does not hold).
  int index(std::span<const std::string> names) const;
  // V (1) and Shift+V (-1): through the list, then none, round again.
  void step(std::span<const std::string> names, int by);
  // The panel's list: names[i], or none (the final image) for i = -1. Out of the grid: the
  // choice is shown.
  void choose(std::span<const std::string> names, int i);
  // G and the panel's grid box.
  void setGrid(bool on);
  // C and the panel's split box: the view beside the final image, the first when none is chosen.
  void setSplit(bool on, std::span<const std::string> names);
};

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
  void poll(gl::Context& context);

  // At the last frame drawn (pixel from the top left); throws when outside the frame.
  nlohmann::json probe(int x, int y) const;
  // Writes the last frame's dump to `path` (exrDumpPath), with `tour` in its header; returns the
  // path, throws naming it on failure.
  std::filesystem::path dumpExr(const std::filesystem::path& path, int frameNumber) const;

  ExrTourPlace tour;  // where the tour is at the frame being drawn (set by the tour), for the dump
  DebugViewSettings& settings() { return pass_.settings; }
  // What the next frame shows; the keys and the panel change it, tests may too.
  ViewState& state() { return state_; }
  // The names the panel lists: the last frame's views.
  const std::vector<std::string>& names() const { return names_; }
  // Whether the last frame showed a view (alone, split or the grid) rather than the final image.
  bool viewShown() const { return viewShown_; }

private:
  TexId draw(RenderGraph& graph, const FrameInputs& frame, TexId ldr);
  void panel();  // the view chooser, in the overlay's window (windowed only)
  Renderer& renderer_;
  UiInfo& info_;
  bool windowed_;
  DebugViewPass pass_;
  ViewState state_;
  bool viewShown_ = false;
  std::vector<std::string> names_;
  std::string choice_;       // as select() was given it, resolved at the next draw
  bool probing_ = false, dumpRequested_ = false;
  glm::ivec2 mouse_{-1};
  std::optional<FrameInputs> last_;
  int frames_ = 0;
};

}  // namespace ew
