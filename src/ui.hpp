// The overlay's content, built with Dear ImGui each frame: the scene and effect label, the
// renderer and platform, and the per-pass times. With a window, ImGui's GLFW backend feeds it
// input, and UiInfo::panel adds widgets; headless, it gets only the frame size and time.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "gl/profiler.hpp"

struct GLFWwindow;
struct ImDrawData;

namespace ew {

// Text at a place in the frame (pixels from the top left), e.g. a debug view's colour-bar labels.
struct ScreenLabel {
  float x = 0, y = 0;
  std::string text;
  float alignX = 0.0f;  // 0: x is the text's left edge, 0.5: its centre, 1: its right edge
};

struct UiInfo {
  std::string title;  // e.g. the scene name
  std::string label;  // the effect being shown, faded in
  float labelAlpha = 1.0f;
  std::string renderer, platform;
  const gl::Profiler* profiler = nullptr;
  std::vector<std::string> lines;  // below the times: counts, memory, the effect switches
  bool details = true;  // the title, renderer and times; without them only `lines` (none: no box)
  std::vector<std::string> inspect;  // after `lines`: the debug views' keys, the pixel probe
  std::function<void()> panel;       // window only: widgets after `inspect` (the debug-view chooser)
  std::vector<ScreenLabel> labels;   // drawn over the frame, outside any window
};

class Ui {
public:
  explicit Ui(GLFWwindow* window);  // null when headless
  ~Ui();
  Ui(const Ui&) = delete;
  Ui& operator=(const Ui&) = delete;
  // Builds this frame's overlay for a target of width x height pixels.
  const ImDrawData* build(const UiInfo& info, int width, int height, float dt);

private:
  void layout(const UiInfo& info, int width, int height, float dt);  // NewFrame and the windows
  GLFWwindow* window_;
};

}  // namespace ew
