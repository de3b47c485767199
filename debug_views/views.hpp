// The debug-view registry: which views of the frame's textures exist, and how each maps a texel
// to a display colour. The list is derived, never written out: every texture of the render graph
// gets views, a G-buffer channel those its table row names (kGBufferChannels' `views`), any other
// texture those its format suggests (depth: linear depth; float colour: false-colour luminance
// in stops and plain colour; 8-bit: as stored). A new buffer therefore appears by itself.
// mapTexel is the CPU reference of shaders/debug_views/view.frag; the colour maps are
// OpenImageIO's (viridis, turbo), sampled into the LUTs the shader reads.
#pragma once
#include <glm/glm.hpp>

#include <string>
#include <string_view>
#include <vector>

#include "debug_views/view_modes.h"
#include "render_graph.hpp"

namespace ew {

enum class ViewMode {
  Colour = VIEW_COLOUR,
  Display = VIEW_DISPLAY,
  Normal = VIEW_NORMAL,
  Component = VIEW_COMPONENT,
  Linear = VIEW_LINEAR,
  Raw = VIEW_RAW,
  Luminance = VIEW_LUMINANCE,
};

struct ViewSpec {
  std::string name;      // "GBuffer.Normal", or "GBuffer.Depth:raw" where a texture has several
  std::string resource;  // the texture's graph name
  std::string label;     // the mode's label: "raw", "shininess", ...
  ViewMode mode = ViewMode::Colour;
  int component = 0;     // ViewMode::Component: 0..3 = r, g, b, a
  float scale = 1.0f;    // multiplies the value first (colour, component)
};

// Textures drawn after (or by) the debug view pass, left out of views and dumps: what they hold
// is the previous frame's.
bool drawnAfterViews(std::string_view resource);

// The views of every texture in the graph, in the graph's order.
std::vector<ViewSpec> listViews(const RenderGraph& graph);

// `name` as listViews names it, a texture's name (its first view), or RESOURCE:MODE for any
// texture in any mode: colour, display, normal, r, g, b, a, linear, raw, luminance, each with an
// optional *SCALE (e.g. Lighting.HDR:colour*0.25). False with `error` listing the views.
bool findView(const RenderGraph& graph, std::string_view name, ViewSpec& view, std::string& error);

// What a mapping needs besides the texel.
struct ViewRange {
  float lo = 0.0f, hi = 1.0f;             // of the mapped quantity: metres, window depth, stops, value
  float nearZ = 0.1f, farZ = 100.0f;      // the depth's projection (ViewMode::Linear)
  float reference = 0.18f;                // luminance at 0 stops (mid-grey after exposure)
};

bool hasColourBar(ViewMode mode);
// The colour at `t` (0..1, lo..hi) along the view's colour bar.
glm::vec3 barColour(ViewMode mode, float t);
// The display colour (0..1, display-encoded like Tonemap.LDR) that `texel` maps to.
glm::vec3 mapTexel(const ViewSpec& view, glm::vec4 texel, const ViewRange& range);

// Eye-space distance of a window depth under a GL perspective projection with these planes.
float linearDepth(float window, float nearZ, float farZ);
// The planes of a GL perspective projection matrix (glm::perspective, glm::frustum).
glm::vec2 projectionPlanes(const glm::mat4& proj);

// OpenImageIO's colour map `name` ("viridis", "turbo") at t in 0..1.
glm::vec3 colourMap(const char* name, float t);
// The same at t = i / (VIEW_LUT_SIZE - 1), rgb interleaved: the shader's lookup table.
std::vector<float> colourMapTable(const char* name);

}  // namespace ew
