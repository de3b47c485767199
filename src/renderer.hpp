// The frame, in order: Shadow -> GBuffer -> Lighting -> Bloom -> Tonemap -> Overlay. The
// renderer owns the passes and the graph, and the effect switches: it applies them to the passes
// before each frame, so a switch is one field here, whatever pass it reaches.
#pragma once
#include <functional>
#include <span>
#include <string>
#include <string_view>
#include <utility>

#include "bloom.hpp"
#include "gbuffer.hpp"
#include "lighting.hpp"
#include "overlay.hpp"
#include "shadow.hpp"
#include "tonemap.hpp"

namespace ew {

// Every effect of the original, each of which can be turned off (the tour shows before and after).
struct Effects {
  bool normalMapping = true;
  bool specularMapping = true;
  ParallaxMode parallax = ParallaxMode::Occlusion;
  bool anisotropic = true;
  bool culling = true;
  bool animation = true;
  bool bloom = true;
  bool shadows = true;
};

// The switches by name, as flags and keys use them: "normal-map", "specular-map", "parallax",
// "pom", "aniso", "culling", "animation", "bloom", "shadows". Turning "pom" off leaves the
// original's offset parallax; turning "parallax" off leaves none.
inline constexpr const char* kEffectNames[] = {"normal-map", "specular-map", "parallax", "pom", "aniso",
                                               "culling",    "animation",    "bloom",    "shadows"};
bool effectEnabled(const Effects& e, std::string_view name);
// Returns false for an unknown name.
bool setEffect(Effects& e, std::string_view name, bool on);
// `base` with the named switches applied in order (a tour stop's); unknown names change nothing.
Effects withSwitches(Effects base, std::span<const std::pair<std::string, bool>> switches);
// "normal-map on, specular-map off, ..." for the overlay and --stats.
std::string describeEffects(const Effects& e);

class Renderer {
public:
  explicit Renderer(gl::Profiler::Mode timing);
  // Renders one frame at `seconds` (the animation's clock); returns the image to show:
  // Overlay.LDR with an overlay, else Tonemap.LDR. Returns an invalid TexId (and draws nothing)
  // when the size is 0 either way (a minimised window). `overlay`, when given, is called after
  // the frame's other passes, so what it shows (times, counts) is this frame's.
  using OverlayBuilder = std::function<const ImDrawData*()>;
  TexId render(Scene& scene, const Camera& camera, int width, int height, const OverlayBuilder& overlay, double seconds = 0.0);
  // Copies the image render() returned to the default framebuffer (the window).
  void present(TexId ldr, int windowWidth, int windowHeight);

  // When set, called after Tonemap and before the overlay with Tonemap.LDR; what it returns is
  // shown (and drawn over) instead. The debug views (debug_views/) hook in here, so nothing of
  // them runs inside a pass.
  using ViewHook = std::function<TexId(RenderGraph&, const FrameInputs&, TexId ldr)>;
  ViewHook view;

  Effects effects;
  RenderGraph graph;
  ShadowPass shadow;
  GBufferPass gbuffer;
  LightingPass lighting;
  BloomPass bloom;
  TonemapPass tonemap;
  OverlayPass overlay;
};

}  // namespace ew
