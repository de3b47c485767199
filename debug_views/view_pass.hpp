// The visualisation pass. Reads: any textures of the graph (the views' resources), after Tonemap.
// Writes: Debug.View (RGBA8, display-encoded like Tonemap.LDR), the views laid out in as many
// columns and rows as show them largest, each at its texture's aspect (the shadow map whole and
// square), with a colour bar under every mapped view; the bar's numbers, the view's name and its
// legend come back as labels() for the ImGui overlay. One view fills the frame; split mode is a
// view beside Tonemap.LDR; grid mode is every view. It is a pass of its own, after the frame's:
// nothing of it lives in the lighting shader or any other.
#pragma once
#include <map>
#include <span>
#include <vector>

#include "debug_views/views.hpp"
#include "fullscreen.hpp"
#include "render_graph.hpp"
#include "scene.hpp"
#include "ui.hpp"

namespace ew {

struct ViewCell {
  ViewSpec view;
  ViewRange range;
  std::string caption;  // after the name when the view fills the frame
};

struct DebugViewSettings {
  float stopsMin = -8.0f, stopsMax = 4.0f;  // the false-colour luminance range, in stops from mid-grey
  float exposure = 1.0f;                    // mid-grey is 0.18 / exposure
  bool colourBars = true;                   // off: the images alone (tests compare every pixel)
};

class DebugViewPass {
public:
  DebugViewPass();
  // The range a view maps over this frame: a depth view spans the depths drawn (read back: the
  // nearest and farthest texel below 1), linearised through the camera's projection, or the
  // light's for a Shadow.* texture; a component 0 .. its largest value; luminance the settings' stops.
  ViewRange range(const RenderGraph& graph, const FrameInputs& frame, const ViewSpec& view) const;
  // Draws the cells into Debug.View and returns it.
  TexId add(RenderGraph& graph, std::span<const ViewCell> cells);
  // Where add() put each cell's image (x, y, width, height; GL pixels, from the bottom left).
  const std::vector<glm::ivec4>& rects() const { return rects_; }
  const std::vector<glm::ivec4>& bars() const { return bars_; }  // the colour bars, likewise
  // The names, colour-bar numbers and legends of the last add(), for UiInfo::labels.
  const std::vector<ScreenLabel>& labels() const { return labels_; }
  DebugViewSettings settings;

private:
  // One program per mode and kind of draw (VIEW_MODE; VIEW_BAR, VIEW_ONE_TAP), compiled when
  // first drawn, as the G-buffer's material variants are: llvmpipe runs both sides of a branch on
  // a uniform, so one program of every mode cost every mode's work (see view.frag).
  enum class Draw { Taps, OneTap, Bar };
  struct Variant {
    gl::Program program;
    GLint rect;
    GLint component = -1, scale = -1, range = -1, planes = -1, reference = -1;  // where it uses them
  };
  const Variant& variant(ViewMode mode, Draw draw);
  std::map<std::pair<ViewMode, Draw>, Variant> variants_;
  gl::Texture viridis_, turbo_;
  FullscreenTriangle triangle_{"DebugView.Triangle"};
  std::vector<glm::ivec4> rects_, bars_;
  std::vector<ScreenLabel> labels_;
};

}  // namespace ew
