// Whole frames of the test room at 320x180: lit and shadowed where the geometry says, not flat,
// close to the committed golden image, and robust to any frame size including 0x0.
#include <OpenImageIO/imageio.h>
#include <glm/gtc/packing.hpp>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <set>

#include "gl_test.hpp"
#include "image_io.hpp"
#include "renderer.hpp"
#include "golden.hpp"
#include "scene_reference.hpp"
#include "ui.hpp"

#include <imgui.h>
#include <cfloat>

namespace ew {
namespace {

constexpr int W = 320, H = 180;

class Frame : public test::GlTest {
protected:
  // The default view, and one at the short wall behind the pillar, whose shadow climbs the wall.
  std::vector<Camera> cameras() const {
    Camera wall = scene.camera;
    wall.position = {-1.0f, 2.5f, 4.0f};
    wall.target = {-10.0f, 1.2f, -0.5f};
    return {scene.camera, wall};
  }

  // The CPU's view of pixel (x, y): the ray through its centre, and what it hits.
  std::optional<test::SurfaceHit> hitAt(const FrameInputs& f, int x, int y) const {
    const glm::vec2 ndc = (glm::vec2(x, y) + 0.5f) / glm::vec2(W, H) * 2.0f - 1.0f;
    const glm::vec4 a = f.invViewProj * glm::vec4(ndc, -1.0f, 1.0f), b = f.invViewProj * glm::vec4(ndc, 1.0f, 1.0f);
    const glm::vec3 from = glm::vec3(a) / a.w, dir = glm::normalize(glm::vec3(b) / b.w - from);
    return reference.cast(from, dir, 1e4f, false);
  }

  // Pixels well inside one face: the pixel and its four neighbours hit the same item, the same
  // plane and the same checker cell. Every third pixel in each direction.
  std::vector<std::pair<glm::ivec2, test::SurfaceHit>> interiorPixels(const FrameInputs& f) const {
    std::vector<std::pair<glm::ivec2, test::SurfaceHit>> out;
    for (int y = 1; y < H - 1; y += 3)
      for (int x = 1; x < W - 1; x += 3) {
        const auto h = hitAt(f, x, y);
        if (!h) continue;
        bool interior = true;
        for (const glm::ivec2 d : {glm::ivec2(1, 0), glm::ivec2(-1, 0), glm::ivec2(0, 1), glm::ivec2(0, -1)}) {
          const auto n = hitAt(f, x + d.x, y + d.y);
          interior = interior && n && n->item == h->item && glm::dot(n->faceNormal, h->faceNormal) > 0.9999f &&
                     reference.checkerCell(*n) == reference.checkerCell(*h);
        }
        if (interior) out.push_back({{x, y}, *h});
      }
    return out;
  }

  // 0 when the light is blocked from every point of a 10 cm disc around the hit, 1 when from
  // none, -1 when the disc straddles a shadow edge (PCF and the normal offset blur it there).
  float cpuShadow(const test::SurfaceHit& h) const {
    const glm::vec3 n = h.faceNormal, t = glm::normalize(glm::cross(n, std::abs(n.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0)));
    const glm::vec3 b = glm::cross(n, t);
    int blocked = 0, samples = 0;
    for (int i = -1; i < 8; ++i) {
      const float a = 0.785398f * static_cast<float>(i);
      const glm::vec3 p = h.position + n * 1e-3f + (i < 0 ? glm::vec3(0) : 0.1f * (std::cos(a) * t + std::sin(a) * b));
      blocked += reference.occluded(p, scene.light.position);
      ++samples;
    }
    return blocked == samples ? 0.0f : blocked == 0 ? 1.0f : -1.0f;
  }

  Scene scene = makeTestScene();
  test::SceneReference reference{scene, testSceneMeshes()};
  Renderer renderer{gl::Profiler::Mode::CpuSync};
};

// The step below (up = 0) or above (up = 1) v in a normalised integer of `bits` bits.
float unormStep(float v, int bits, int up) {
  const float steps = static_cast<float>((1 << bits) - 1), x = std::clamp(v, 0.0f, 1.0f) * steps;
  return (up ? std::ceil(x) : std::floor(x)) / steps;
}
// GL's rule for storing v in a normalised integer: one of the two nearest steps.
bool oneOfTheNearestSteps(float stored, float v, int bits) {
  return std::abs(stored - unormStep(v, bits, 0)) < 1e-6f || std::abs(stored - unormStep(v, bits, 1)) < 1e-6f;
}
float half(float v) { return glm::unpackHalf1x16(glm::packHalf1x16(v)); }
// The half float just below (up = 0) or above (up = 1) a positive v, and GL's rule for storing v
// in one: either of the two.
float halfStep(float v, int up) {
  uint16_t h = glm::packHalf1x16(v);
  const float f = glm::unpackHalf1x16(h);
  if (up ? f < v : f > v) h = static_cast<uint16_t>(up ? h + 1 : h - 1);
  return glm::unpackHalf1x16(h);
}
bool oneOfTheNearestHalves(float stored, float v) { return stored == halfStep(v, 0) || stored == halfStep(v, 1); }

// The G-buffer at chosen pixels against the CPU ray cast: albedo (with the checker), the
// interpolated normal, specular and shininess, window depth, each within its format's step.
TEST_F(Frame, GeometryPassMatchesACpuRayCast) {
  for (const Camera& cam : cameras()) {
    ASSERT_TRUE(renderer.render(scene, cam, W, H, nullptr).valid());
    const FrameInputs f = makeFrameInputs(scene, cam, W, H);
    RenderGraph& g = renderer.graph;
    const auto albedo = g.readRGBA(g.find("GBuffer.Albedo")), normal = g.readRGBA(g.find("GBuffer.Normal"));
    const auto spec = g.readRGBA(g.find("GBuffer.Specular")), depth = g.readRGBA(g.find("GBuffer.Depth"));
    std::set<size_t> items;
    int checked = 0;
    for (const auto& [px, h] : interiorPixels(f)) {
      const size_t i = static_cast<size_t>(px.y) * W + px.x;
      const glm::vec3 a = reference.albedo(h);
      const Material& m = reference.material(h);
      const glm::vec4 clip = f.viewProj * glm::vec4(h.position, 1.0f);
      for (int c = 0; c < 3; ++c) {
        ASSERT_TRUE(oneOfTheNearestSteps(albedo[i * 4 + c], a[c], 10)) << "albedo " << albedo[i * 4 + c] << " for " << a[c] << " at " << px.x << "," << px.y;
        ASSERT_NEAR(normal[i * 4 + c], h.normal[c], 1e-3f) << "normal at " << px.x << "," << px.y;
      }
      ASSERT_TRUE(oneOfTheNearestHalves(spec[i * 4], m.specular)) << "specular at " << px.x << "," << px.y;
      ASSERT_TRUE(oneOfTheNearestHalves(spec[i * 4 + 1], m.shininess)) << "shininess at " << px.x << "," << px.y;
      ASSERT_NEAR(depth[i], clip.z / clip.w * 0.5f + 0.5f, 2e-6f) << "depth at " << px.x << "," << px.y;
      items.insert(h.item);
      ++checked;
    }
    EXPECT_GT(checked, 1500);
    EXPECT_GE(items.size(), 4u) << "the pixels should cover the room and several objects";
  }
}

// Lighting.HDR from the CPU's own geometry: where the CPU's ray tests say a pixel is shadowed
// (from every point 10 cm around it) only ambient remains; where nothing blocks the light the
// full formula holds. In both views, so the pillar's shadow must fall on the wall too.
TEST_F(Frame, LitAndShadowedWhereTheGeometrySays) {
  int wallShadowed = 0;
  for (const Camera& cam : cameras()) {
    ASSERT_TRUE(renderer.render(scene, cam, W, H, nullptr).valid());
    const FrameInputs f = makeFrameInputs(scene, cam, W, H);
    const auto hdr = renderer.graph.readRGBA(renderer.graph.find("Lighting.HDR"));
    int shadowed = 0, lit = 0;
    for (const auto& [px, h] : interiorPixels(f)) {
      const float shadow = cpuShadow(h);
      if (shadow < 0.0f) continue;
      const size_t i = static_cast<size_t>(px.y) * W + px.x;
      const Material& m = reference.material(h);
      // As stored: albedo in 10 bits, the normal and the specular terms in half floats. GL lets
      // the conversion to a normalised integer take either of the two nearest steps (llvmpipe
      // truncates), so the expected value is the range between the two.
      glm::vec3 n;
      for (int c = 0; c < 3; ++c) n[c] = half(h.normal[c]);
      glm::vec3 range[2];
      for (int side = 0; side < 2; ++side) {
        glm::vec3 a = reference.albedo(h);
        for (int c = 0; c < 3; ++c) a[c] = unormStep(a[c], 10, side);  // a higher shininess lowers the term
        range[side] = shadePoint(h.position, glm::normalize(n), a, halfStep(m.specular, side),
                                 std::max(halfStep(m.shininess, 1 - side), 1.0f), f.cameraPos,
                                 f.light, f.ambient, shadow);
      }
      for (int c = 0; c < 3; ++c) {
        const float lo = std::min(range[0][c], range[1][c]), hi = std::max(range[0][c], range[1][c]);
        const float tol = std::max(3e-3f * hi, 2e-4f), v = hdr[i * 4 + c];
        ASSERT_TRUE(v >= lo - tol && v <= hi + tol)
            << (shadow > 0 ? "lit" : "shadowed") << " pixel " << px.x << "," << px.y << " channel " << c << ": " << v
            << " vs expected " << lo << ".." << hi << " at " << h.position.x << "," << h.position.y << "," << h.position.z;
      }
      (shadow > 0 ? lit : shadowed) += 1;
      wallShadowed += shadow == 0.0f && h.position.x < -9.99f && h.position.y > 0.5f;
    }
    EXPECT_GE(shadowed, 30) << "the camera should see shadows";
    EXPECT_GE(lit, 500);
  }
  EXPECT_GE(wallShadowed, 20) << "the pillar's shadow should climb the short wall";
}

// The lighting pass's shadow lookup against the same lookup on the CPU, at every pixel of a view
// close to the blocks' feet, where contact shadows are: the position rebuilt from the stored
// depth, moved along the stored normal, projected by the light's matrix, and 3x3 taps of the
// stored shadow map compared with GL_LEQUAL. A bias, an offset or a tap one texel off changes
// k somewhere. Pixels with a tap on a texel boundary or a comparison tie are left out.
TEST_F(Frame, ShadowLookupMatchesTheCpuPcf) {
  Camera cam = scene.camera;
  cam.position = {6.2f, 1.3f, 5.4f};
  cam.target = {4.0f, 0.2f, 3.0f};
  ASSERT_TRUE(renderer.render(scene, cam, W, H, nullptr).valid());
  const FrameInputs f = makeFrameInputs(scene, cam, W, H);
  RenderGraph& g = renderer.graph;
  const auto hdr = g.readRGBA(g.find("Lighting.HDR")), depth = g.readRGBA(g.find("GBuffer.Depth"));
  const auto albedo = g.readRGBA(g.find("GBuffer.Albedo")), normal = g.readRGBA(g.find("GBuffer.Normal"));
  const auto spec = g.readRGBA(g.find("GBuffer.Specular")), map = g.readRGBA(g.find("Shadow.Depth"));
  const int n = renderer.shadow.settings.size;
  const LightingSettings& ls = renderer.lighting.settings;
  int checked = 0, partial = 0;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const size_t i = static_cast<size_t>(y) * W + x;
      if (depth[i] >= 1.0f) continue;
      const glm::vec2 ndc = (glm::vec2(x, y) + 0.5f) / glm::vec2(W, H) * 2.0f - 1.0f;
      const glm::vec4 w = f.invViewProj * glm::vec4(ndc, depth[i] * 2.0f - 1.0f, 1.0f);
      const glm::vec3 P = glm::vec3(w) / w.w;
      const glm::vec3 N = glm::normalize(glm::vec3(normal[i * 4], normal[i * 4 + 1], normal[i * 4 + 2]));
      const glm::vec4 c = f.lightView.viewProj * glm::vec4(P + N * ls.normalOffset, 1.0f);
      float shadow = 1.0f;
      bool ambiguous = false;
      const glm::vec3 s = glm::vec3(c) / c.w * 0.5f + 0.5f;
      if (c.w > 0 && glm::all(glm::greaterThanEqual(s, glm::vec3(0))) && glm::all(glm::lessThanEqual(s, glm::vec3(1)))) {
        int k = 0;
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const glm::vec2 t = (glm::vec2(s) + glm::vec2(dx, dy) / static_cast<float>(n)) * static_cast<float>(n);
            const glm::vec2 fr = t - glm::floor(t);
            ambiguous = ambiguous || glm::any(glm::lessThan(fr, glm::vec2(1e-3f))) || glm::any(glm::greaterThan(fr, glm::vec2(1 - 1e-3f)));
            const glm::ivec2 texel = glm::clamp(glm::ivec2(glm::floor(t)), glm::ivec2(0), glm::ivec2(n - 1));
            const float stored = map[static_cast<size_t>(texel.y) * n + texel.x], ref = s.z - ls.shadowBias;
            ambiguous = ambiguous || std::abs(ref - stored) < 1e-6f;
            k += ref <= stored;
          }
        shadow = static_cast<float>(k) / 9.0f;
        partial += k > 0 && k < 9;
      }
      if (ambiguous) continue;
      const glm::vec3 expected = shadePoint(P, N, glm::vec3(albedo[i * 4], albedo[i * 4 + 1], albedo[i * 4 + 2]), spec[i * 4],
                                            std::max(spec[i * 4 + 1], 1.0f), f.cameraPos, f.light, f.ambient, shadow);
      for (int ch = 0; ch < 3; ++ch)
        ASSERT_TRUE(test::near(hdr[i * 4 + ch], expected[ch], 2e-3f, 1e-4f)) << "pixel " << x << "," << y << " (CPU PCF " << shadow << ")";
      ++checked;
    }
  EXPECT_GT(checked, W * H * 9 / 10);
  EXPECT_GT(partial, 100) << "the view should hold many PCF edge pixels";
}

// The polygon offset the shadow pass asks for is what the map holds on top of the true depth:
// factor * m + units * r (GL 4.5, 14.6.5), with m the triangle's depth slope in window space
// (between max(|dz/dx|, |dz/dy|) and their length, as an implementation chooses) and r the float
// depth buffer's step at the triangle's largest depth.
TEST_F(Frame, ShadowMapHoldsTheAskedPolygonOffset) {
  ASSERT_TRUE(renderer.render(scene, scene.camera, W, H, nullptr).valid());
  const ShadowSettings& s = renderer.shadow.settings;
  ASSERT_GT(s.slopeScale, 0.0f);
  const FrameInputs f = makeFrameInputs(scene, scene.camera, W, H);
  const int n = s.size;
  const auto map = renderer.graph.readRGBA(renderer.graph.find("Shadow.Depth"));
  const glm::mat4 inv = glm::inverse(f.lightView.viewProj);
  const glm::vec3 light = scene.light.position;
  const auto window = [&](glm::vec3 p) {
    const glm::vec4 c = f.lightView.viewProj * glm::vec4(p, 1.0f);
    const glm::vec3 d = glm::vec3(c) / c.w;
    return glm::dvec3((d.x * 0.5 + 0.5) * n, (d.y * 0.5 + 0.5) * n, d.z * 0.5 + 0.5);
  };
  int checked = 0, sloped = 0;
  for (int y = 5; y < n; y += 13)
    for (int x = 5; x < n; x += 13) {
      const glm::vec2 ndc = (glm::vec2(x, y) + 0.5f) / static_cast<float>(n) * 2.0f - 1.0f;
      const glm::vec4 far = inv * glm::vec4(ndc, 1.0f, 1.0f);
      const glm::vec3 dir = glm::normalize(glm::vec3(far) / far.w - light);
      const auto h = reference.cast(light, dir, 1e4f, true);
      if (!h) continue;
      const auto n1 = reference.cast(light, glm::normalize(dir + glm::vec3(2e-3f, 0, 0)), 1e4f, true);
      const auto n2 = reference.cast(light, glm::normalize(dir + glm::vec3(0, 0, 2e-3f)), 1e4f, true);
      if (!n1 || !n2 || n1->triangle != h->triangle || n2->triangle != h->triangle || n1->item != h->item || n2->item != h->item) continue;
      const double expected = window(h->position).z;
      if (expected >= 1.0) continue;
      // The plane z = a x + b y + c through the triangle's window-space corners.
      const auto tri = reference.triangle(*h);
      const glm::dvec3 p0 = window(tri[0]), p1 = window(tri[1]), p2 = window(tri[2]);
      const glm::dvec3 nrm = glm::cross(p1 - p0, p2 - p0);
      if (std::abs(nrm.z) < 1e-9) continue;  // edge-on
      const double a = -nrm.x / nrm.z, b = -nrm.y / nrm.z;
      const double zmax = std::max({p0.z, p1.z, p2.z}), r = std::ldexp(1.0, std::ilogb(zmax) - 23);
      const double lo = s.slopeScale * std::max(std::abs(a), std::abs(b)), hi = s.slopeScale * std::hypot(a, b) + s.units * r;
      const double offset = map[static_cast<size_t>(y) * n + x] - expected;
      ASSERT_GE(offset, 0.95 * lo - 2e-7) << "texel " << x << "," << y;
      ASSERT_LE(offset, 1.05 * hi + 2e-7) << "texel " << x << "," << y;
      sloped += lo > 1e-6;
      ++checked;
    }
  EXPECT_GT(checked, 500);
  EXPECT_GT(sloped, 50) << "some texels should see sloped surfaces, where the slope term dominates";
}

// Shadow.Depth at every 7th texel against the CPU: the ray from the light through the texel's
// centre, the nearest caster it meets, projected by the light's matrix. Without polygon offset
// the two agree to float precision; texels that meet nothing keep the cleared 1.
TEST_F(Frame, ShadowMapMatchesACpuProjection) {
  renderer.shadow.settings.slopeScale = 0.0f;
  renderer.shadow.settings.units = 0.0f;
  ASSERT_TRUE(renderer.render(scene, scene.camera, W, H, nullptr).valid());
  const FrameInputs f = makeFrameInputs(scene, scene.camera, W, H);
  const int n = renderer.shadow.settings.size;
  const auto map = renderer.graph.readRGBA(renderer.graph.find("Shadow.Depth"));
  const glm::mat4 inv = glm::inverse(f.lightView.viewProj);
  const glm::vec3 light = scene.light.position;
  int hits = 0, empty = 0;
  for (int y = 3; y < n; y += 7)
    for (int x = 3; x < n; x += 7) {
      const glm::vec2 ndc = (glm::vec2(x, y) + 0.5f) / static_cast<float>(n) * 2.0f - 1.0f;
      const glm::vec4 far = inv * glm::vec4(ndc, 1.0f, 1.0f);
      const glm::vec3 dir = glm::normalize(glm::vec3(far) / far.w - light);
      const auto h = reference.cast(light, dir, 1e4f, true);
      const float stored = map[static_cast<size_t>(y) * n + x];
      if (!h) {
        ASSERT_EQ(stored, 1.0f) << "texel " << x << "," << y << " sees no caster";
        ++empty;
        continue;
      }
      const glm::vec4 c = f.lightView.viewProj * glm::vec4(h->position, 1.0f);
      const float expected = c.z / c.w * 0.5f + 0.5f;
      if (expected >= 1.0f) continue;  // beyond the far plane (below the floor): clipped
      // Edge texels may catch a neighbour's triangle; those differ by far more than this.
      if (std::abs(stored - expected) > 1e-5f) {
        const auto n1 = reference.cast(light, glm::normalize(dir + glm::vec3(1e-3f, 0, 0)), 1e4f, true);
        const auto n2 = reference.cast(light, glm::normalize(dir + glm::vec3(0, 0, 1e-3f)), 1e4f, true);
        if (!n1 || !n2 || n1->item != h->item || n2->item != h->item) continue;
      }
      ASSERT_NEAR(stored, expected, 1e-5f) << "texel " << x << "," << y;
      ++hits;
    }
  EXPECT_GT(hits, 2000);
  EXPECT_GT(empty, 10000);
}

TEST_F(Frame, IsNotFlat) {
  const TexId ldr = renderer.render(scene, scene.camera, W, H, nullptr);
  const Image8 img = readbackLDR(renderer.graph, ldr);
  double sum = 0, sum2 = 0;
  std::vector<bool> levels(256);
  for (size_t i = 0; i < img.rgba.size(); i += 4) {
    const double l = (0.2126 * img.rgba[i] + 0.7152 * img.rgba[i + 1] + 0.0722 * img.rgba[i + 2]) / 255.0;
    sum += l;
    sum2 += l * l;
    levels[static_cast<size_t>(l * 255.0 + 0.5)] = true;
  }
  const double n = W * H, mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_GT(mean, 0.2);
  EXPECT_LT(mean, 0.85);
  EXPECT_GT(sd, 0.1);
  EXPECT_GT(std::count(levels.begin(), levels.end(), true), 100);
  for (float v : renderer.graph.readRGBA(renderer.graph.find("Lighting.HDR"))) ASSERT_TRUE(std::isfinite(v));
}

// Golden image: tests/golden/frame_320x180.png, made on llvmpipe (bounds in golden.hpp).
// Regenerate with EDELWEISS_UPDATE_GOLDEN=1 after a deliberate change, and look at it first.
TEST_F(Frame, MatchesTheGoldenImage) {
  test::expectMatchesGolden(readbackLDR(renderer.graph, renderer.render(scene, scene.camera, W, H, nullptr)),
                            "frame_320x180");
}

TEST_F(Frame, SurvivesEverySize) {
  const glm::ivec2 sizes[] = {{W, H}, {0, 0}, {1, 1}, {317, 179}, {318, 178}, {0, 50}, {50, 0}, {2, 3}, {W, H}};
  for (const glm::ivec2 s : sizes) {
    const TexId ldr = renderer.render(scene, scene.camera, s.x, s.y, nullptr);
    EXPECT_EQ(gl::drainErrors("resize"), 0) << s.x << "x" << s.y;
    if (s.x == 0 || s.y == 0) {
      EXPECT_FALSE(ldr.valid()) << "a 0-sized frame renders nothing";
      continue;
    }
    ASSERT_TRUE(ldr.valid());
    RenderGraph& g = renderer.graph;
    EXPECT_EQ(g.size(ldr), s);
    EXPECT_EQ(g.size(g.find("GBuffer.Depth")), s);
    EXPECT_EQ(g.size(g.find("Bloom.BlurV")), (s + 3) / 4);  // rounded up
    EXPECT_EQ(g.size(g.find("Shadow.Depth")), glm::ivec2(2048));
  }
}

TEST_F(Frame, OverlayDrawsOverTheFrameAndEveryPassIsTimed) {
  const Image8 plain = readbackLDR(renderer.graph, renderer.render(scene, scene.camera, W, H, nullptr));
  Ui ui(nullptr);
  UiInfo info{"test", "Label", 1.0f, "renderer", "platform", &renderer.graph.profiler()};
  const TexId shown = renderer.render(scene, scene.camera, W, H, [&] { return ui.build(info, W, H, 0.016f); });
  ASSERT_EQ(renderer.graph.name(shown), "Overlay.LDR");
  const Image8 withText = readbackLDR(renderer.graph, shown);
  EXPECT_EQ(readbackLDR(renderer.graph, renderer.graph.find("Tonemap.LDR")).rgba, plain.rgba)
      << "Tonemap.LDR is the frame without the overlay: the overlay writes its own image";
  size_t changedTopLeft = 0, changedTopRight = 0;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const size_t i = (static_cast<size_t>(y) * W + x) * 4;
      const bool changed = std::memcmp(&plain.rgba[i], &withText.rgba[i], 3) != 0;
      if (x < 100 && y < 40) changedTopLeft += changed;
      if (x > 250 && y < 60) changedTopRight += changed;
    }
  EXPECT_GT(changedTopLeft, 200u) << "the stats panel should be drawn top left";
  EXPECT_EQ(changedTopRight, 0u) << "the overlay should leave the top right of the frame alone";
  const auto& passes = renderer.graph.profiler().passes();
  EXPECT_EQ(passes, (std::vector<std::string>{"Shadow", "GBuffer", "Lighting", "Bloom", "Tonemap", "Overlay"}));
  for (const auto& p : passes) EXPECT_GT(renderer.graph.profiler().figure(p).lastMs, 0.0);
}

// The tour's counts at 160x90 ran off the frame's right edge: the box's lines shrink to fit it.
// The headless tour's box (only the lines) and the window's (title, renderer, the pass table and
// the inspector's lines as well), each inside a 160x90, a 400x90 (where the height limits the
// fit, not the width) and a 64x36 frame (there ImGui's 32-pixel least window size ran the box to
// the bottom row): the last 4 columns and rows untouched; at 1280x720 it keeps its full size. A 16x16
// frame has no room inside the box's 10-pixel margin: there it is left out, not run off the edge.
TEST_F(Frame, TheOverlaysLinesFitASmallFrame) {
  for (const auto [w, h] : {std::pair{160, 90}, {400, 90}, {64, 36}, {16, 16}, {1280, 720}}) {
    renderer.render(scene, scene.camera, w, h, nullptr);  // the profiler's passes, for the window's box
    const Image8 plain = readbackLDR(renderer.graph, renderer.render(scene, scene.camera, w, h, nullptr));
    for (const bool window : {false, true}) {
      SCOPED_TRACE(std::to_string(w) + "x" + std::to_string(h) + (window ? ", the window's box" : ", the headless tour's box"));
      Ui ui(nullptr);
      UiInfo info{"museum", "", 0.0f, "llvmpipe (LLVM 15.0.6, 256 bits)", "EGL surfaceless (EGL 1.5)", nullptr};
      info.details = window;
      info.lines = {"16 drawn, 0 culled, 7 draw calls", "textures 46.7 MiB (as RGBA8 272.0 MiB)"};
      if (window) {
        info.profiler = &renderer.graph.profiler();
        info.lines.push_back("+normal-map +specular-map +parallax +pom +aniso +culling +animation +bloom +shadows");
        info.inspect = {"view: GBuffer.Normal (V: next, B: back)", "probe 80, 45: albedo 0.5 0.5 0.5"};
      }
      for (int frame = 0; frame < 2; ++frame) {  // the second: a window's size follows its content a frame late
        const Image8 shown = readbackLDR(renderer.graph, renderer.render(scene, scene.camera, w, h, [&] { return ui.build(info, w, h, 0.016f); }));
        size_t box = 0, rightEdge = 0, bottomEdge = 0;
        int right = 0;  // one past the box's rightmost column
        for (int y = 0; y < h; ++y)
          for (int x = 0; x < w; ++x) {
            const size_t i = (static_cast<size_t>(y) * w + x) * 4;
            const bool changed = std::memcmp(&plain.rgba[i], &shown.rgba[i], 3) != 0;
            box += changed;
            if (x >= w - 4) rightEdge += changed;
            if (y >= h - 4) bottomEdge += changed;  // rows top-down
            if (changed) right = std::max(right, x + 1);
          }
        if (w == 1280) {  // room to spare: the box keeps its full size, as wide as its widest line unscaled
          ImFont* font = ImGui::GetFont();
          float widest = 0.0f;
          for (const std::string& line : info.lines)
            widest = std::max(widest, font->CalcTextSizeA(font->FontSize * ImGui::GetIO().FontGlobalScale, FLT_MAX, 0.0f, line.c_str()).x);
          EXPECT_GE(right - 10, static_cast<int>(widest + 2.0f * ImGui::GetStyle().WindowPadding.x)) << "frame " << frame;
        }
        if (w > 20) EXPECT_GT(box, std::min<size_t>(static_cast<size_t>(w * h) / 30, 5000)) << "frame " << frame << ": the box should be drawn";
        EXPECT_EQ(rightEdge, 0u) << "frame " << frame << ": the box should end inside the frame";
        EXPECT_EQ(bottomEdge, 0u) << "frame " << frame << ": the box should end above the bottom";
      }
    }
  }
}

}  // namespace
}  // namespace ew

namespace ew {
namespace {

TEST_F(Frame, ExrHoldsTheLinearHdrFrame) {
  renderer.render(scene, scene.camera, W, H, nullptr);
  const ImageF hdr = readbackHDR(renderer.graph, renderer.graph.find("Lighting.HDR"));
  const auto path = std::filesystem::temp_directory_path() / ("edelweiss-hdr-" + std::to_string(::getpid()) + ".exr");
  std::string error;
  ASSERT_TRUE(writeImage(path, hdr, error)) << error;
  auto in = OIIO::ImageInput::open(path.string());
  ASSERT_TRUE(in) << OIIO::geterror();
  ASSERT_EQ(in->spec().format, OIIO::TypeDesc::HALF);
  std::vector<float> back(hdr.rgba.size());
  ASSERT_TRUE(in->read_image(0, 0, 0, 4, OIIO::TypeDesc::FLOAT, back.data()));
  in->close();
  std::filesystem::remove(path);
  float brightest = 0;
  for (size_t i = 0; i < back.size(); ++i) {
    ASSERT_EQ(back[i], hdr.rgba[i]) << "RGBA16F values survive a half-float EXR exactly";
    brightest = std::max(brightest, back[i]);
  }
  EXPECT_GT(brightest, 1.0f) << "the HDR frame should hold values above 1";
}

}  // namespace
}  // namespace ew

namespace ew {
namespace {

// The timestamp-query path (used on GPUs) runs here too. llvmpipe's figures under-report (its
// threads run outside the query), so what is checked is what holds on any driver: every pass of
// every frame is collected, each took some time, and no pass took longer than the whole loop did
// on the CPU's clock (which a wrapped or swapped pair of timestamps would).
TEST_F(Frame, TimestampQueriesCollectEveryPass) {
  Renderer gpuTimed(gl::Profiler::Mode::GpuQuery);
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < 3; ++i) gpuTimed.render(scene, scene.camera, W, H, nullptr);
  gpuTimed.graph.profiler().collect(true);
  const double wallMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  const auto& p = gpuTimed.graph.profiler();
  EXPECT_EQ(p.passes(), (std::vector<std::string>{"Shadow", "GBuffer", "Lighting", "Bloom", "Tonemap"}));
  for (const auto& pass : p.passes()) {
    EXPECT_EQ(p.figure(pass).samples, 3) << pass;
    EXPECT_GT(p.figure(pass).lastMs, 0.0) << pass;
    EXPECT_LT(p.figure(pass).meanMs, wallMs) << pass;
  }
}

}  // namespace
}  // namespace ew
