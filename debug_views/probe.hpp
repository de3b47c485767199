// The pixel probe: everything the frame holds at one pixel, as JSON. The raw value of every
// texture at the frame's size or half of it (at the texel the pixel falls in, as the tonemap
// pass samples bloom), the world position rebuilt from GBuffer.Depth as the lighting pass does
// (pixel centre, inverse view-projection), its eye distance, and the shadow lookup there through
// shadowLookup (src/shading.hpp), the CPU twin of shaders/common/shadow.glsl: the point moved
// along the normal, its light-space clip position, window position and depth, the stored depth
// of each 3x3 tap and the PCF result. Pixels count from the top left, as in image files and
// under the mouse.
#pragma once
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "lighting.hpp"
#include "render_graph.hpp"
#include "scene.hpp"

namespace ew {

// Throws std::runtime_error when (x, y) lies outside the frame.
nlohmann::json probePixel(const RenderGraph& graph, const FrameInputs& frame, const LightingSettings& lighting, int x, int y);

// A few lines of the probe for the overlay.
std::vector<std::string> probeSummary(const nlohmann::json& probe);

}  // namespace ew
