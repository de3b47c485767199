// Whole frames of the test room at 320x180: lit and shadowed where the geometry says, not flat,
// close to the committed golden image, and robust to any frame size including 0x0.
#include <OpenImageIO/imageio.h>

#include <cstdlib>
#include <filesystem>

#include "gl_test.hpp"
#include "image_io.hpp"
#include "renderer.hpp"
#include "ui.hpp"

namespace ew {
namespace {

constexpr int W = 320, H = 180;

// Whether the segment a-b passes through the box lo-hi (slab test).
bool segmentHitsBox(glm::vec3 a, glm::vec3 b, glm::vec3 lo, glm::vec3 hi) {
  float t0 = 0.0f, t1 = 1.0f;
  const glm::vec3 d = b - a;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(d[i]) < 1e-9f) {
      if (a[i] < lo[i] || a[i] > hi[i]) return false;
      continue;
    }
    float n = (lo[i] - a[i]) / d[i], f = (hi[i] - a[i]) / d[i];
    if (n > f) std::swap(n, f);
    t0 = std::max(t0, n);
    t1 = std::min(t1, f);
    if (t0 > t1) return false;
  }
  return true;
}

class Frame : public test::GlTest {
protected:
  // World boxes of the cubes (exact) and of every object but the room (conservative for the
  // spheres); all test-scene meshes span [-0.5, 0.5]^3.
  std::vector<std::pair<glm::vec3, glm::vec3>> boxes(bool cubesOnly) const {
    std::vector<std::pair<glm::vec3, glm::vec3>> out;
    for (size_t i = 1; i < scene.items.size(); ++i) {
      if (cubesOnly && scene.items[i].mesh != scene.meshes[1].get()) continue;
      const glm::mat4& m = scene.items[i].model;
      out.push_back({glm::vec3(m * glm::vec4(-0.5f, -0.5f, -0.5f, 1)), glm::vec3(m * glm::vec4(0.5f, 0.5f, 0.5f, 1))});
    }
    return out;
  }

  Scene scene = makeTestScene();
  Renderer renderer{gl::Profiler::Mode::CpuSync};
};

// Scans the floor on a 25 cm grid. A point the camera sees is "shadowed" when a cube blocks the
// light from it and from every point 30 cm around it, "lit" when no object's box is in the way
// of any of them; both by ray-box tests on the CPU. Then the frame must agree: the shadowed
// pixels hold only the ambient term, the lit ones far more.
TEST_F(Frame, LitAndShadowedWhereTheGeometrySays) {
  ASSERT_TRUE(renderer.render(scene, scene.camera, W, H, nullptr).valid());
  RenderGraph& g = renderer.graph;
  const auto hdr = g.readRGBA(g.find("Lighting.HDR"));
  const auto albedo = g.readRGBA(g.find("GBuffer.Albedo"));
  const auto depth = g.readRGBA(g.find("GBuffer.Depth"));
  const auto normal = g.readRGBA(g.find("GBuffer.Normal"));
  const auto spec = g.readRGBA(g.find("GBuffer.Specular"));
  const FrameInputs f = makeFrameInputs(scene, scene.camera, W, H);
  const glm::vec3 light = scene.light.position;
  const auto cubes = boxes(true), all = boxes(false);
  const auto blocked = [&](glm::vec3 p, const auto& list) {
    for (const auto& [lo, hi] : list)
      if (segmentHitsBox(p, light, lo, hi)) return true;
    return false;
  };
  int shadowed = 0, lit = 0;
  double litLuminance = 0;
  for (float x = -9.5f; x <= 9.5f; x += 0.25f)
    for (float z = -6.5f; z <= 6.5f; z += 0.25f) {
      const glm::vec3 p{x, 0.0f, z};
      const glm::vec4 c = f.viewProj * glm::vec4(p, 1.0f);
      const glm::vec2 ndc = glm::vec2(c) / c.w;
      if (c.w <= 0 || glm::any(glm::greaterThanEqual(glm::abs(ndc), glm::vec2(1.0f)))) continue;
      const glm::ivec2 px((ndc * 0.5f + 0.5f) * glm::vec2(W, H));
      const size_t i = static_cast<size_t>(px.y) * W + px.x;
      // What the pixel shows, from its depth: it must be this floor point, not something in front.
      const glm::vec2 centre = (glm::vec2(px) + 0.5f) / glm::vec2(W, H) * 2.0f - 1.0f;
      const glm::vec4 w = f.invViewProj * glm::vec4(centre, depth[i] * 2.0f - 1.0f, 1.0f);
      if (glm::distance(glm::vec3(w) / w.w, p) > 0.2f) continue;
      bool allBlocked = true, noneBlocked = true;
      for (float dx : {-0.3f, 0.0f, 0.3f})
        for (float dz : {-0.3f, 0.0f, 0.3f}) {
          allBlocked = allBlocked && blocked(p + glm::vec3(dx, 0, dz), cubes);
          noneBlocked = noneBlocked && !blocked(p + glm::vec3(dx, 0, dz), all);
        }
      const glm::vec3 radiance(hdr[i * 4], hdr[i * 4 + 1], hdr[i * 4 + 2]);
      if (allBlocked) {
        ++shadowed;
        for (int ch = 0; ch < 3; ++ch)
          EXPECT_TRUE(test::near(radiance[ch], scene.ambient[ch] * albedo[i * 4 + ch], 2e-3f, 1e-4f)) << "shadowed at " << x << "," << z;
      } else if (noneBlocked) {
        ++lit;
        litLuminance += luminance(radiance);
        // Fully lit: exactly the unshadowed formula at what the pixel shows.
        const glm::vec3 expected = shadePoint(glm::vec3(w) / w.w, glm::normalize(glm::vec3(normal[i * 4], normal[i * 4 + 1], normal[i * 4 + 2])),
                                              glm::vec3(albedo[i * 4], albedo[i * 4 + 1], albedo[i * 4 + 2]), spec[i * 4],
                                              std::max(spec[i * 4 + 1] * 256.0f, 1.0f), f.cameraPos, f.light, f.ambient, 1.0f);
        for (int ch = 0; ch < 3; ++ch)
          EXPECT_TRUE(test::near(radiance[ch], expected[ch], 2e-3f, 1e-4f)) << "lit at " << x << "," << z;
      }
    }
  EXPECT_GE(shadowed, 5) << "the camera should see some shadow on the floor";
  EXPECT_GE(lit, 100);
  EXPECT_GT(litLuminance / lit, 10.0 * luminance(scene.ambient * 0.6f)) << "lit floor should be far brighter than ambient";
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

// Golden image: tests/golden/frame_320x180.png, made on llvmpipe. Regenerate with
// EDELWEISS_UPDATE_GOLDEN=1 after a deliberate change, and look at it before committing.
TEST_F(Frame, MatchesTheGoldenImage) {
  const Image8 img = readbackLDR(renderer.graph, renderer.render(scene, scene.camera, W, H, nullptr));
  const std::filesystem::path golden = std::filesystem::path(EDELWEISS_GOLDEN_DIR) / "frame_320x180.png";
  if (std::getenv("EDELWEISS_UPDATE_GOLDEN")) {
    std::string error;
    ASSERT_TRUE(writeImage(golden, img, error)) << error;
    GTEST_SKIP() << "wrote " << golden;
  }
  auto in = OIIO::ImageInput::open(golden.string());
  ASSERT_TRUE(in) << "cannot read " << golden << ": " << OIIO::geterror();
  const OIIO::ImageSpec& spec = in->spec();
  ASSERT_EQ(spec.width, W);
  ASSERT_EQ(spec.height, H);
  ASSERT_EQ(spec.nchannels, 4);
  std::vector<uint8_t> ref(img.rgba.size());
  ASSERT_TRUE(in->read_image(0, 0, 0, 4, OIIO::TypeDesc::UINT8, ref.data()));
  // Tolerance: rasterisers may differ on edge pixels and in the last bit of a shader; the mean
  // difference stays below 1 level and no more than 1% of channels differ by more than 8.
  double total = 0;
  size_t far = 0;
  for (size_t i = 0; i < ref.size(); ++i) {
    const int d = std::abs(int(ref[i]) - int(img.rgba[i]));
    total += d;
    far += d > 8;
  }
  EXPECT_LT(total / ref.size(), 1.0);
  EXPECT_LT(far, ref.size() / 100);
}

TEST_F(Frame, SurvivesEverySize) {
  const glm::ivec2 sizes[] = {{W, H}, {0, 0}, {1, 1}, {317, 179}, {0, 50}, {50, 0}, {2, 3}, {W, H}};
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
    EXPECT_EQ(g.size(g.find("Bloom.BlurV")), glm::max(s / 2, glm::ivec2(1)));
    EXPECT_EQ(g.size(g.find("Shadow.Depth")), glm::ivec2(2048));
  }
}

TEST_F(Frame, OverlayDrawsOverTheFrameAndEveryPassIsTimed) {
  const Image8 plain = readbackLDR(renderer.graph, renderer.render(scene, scene.camera, W, H, nullptr));
  Ui ui(nullptr);
  UiInfo info{"test", "Label", 1.0f, "renderer", "platform", &renderer.graph.profiler()};
  const Image8 withText = readbackLDR(renderer.graph, renderer.render(scene, scene.camera, W, H, ui.build(info, W, H, 0.016f)));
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

// The timestamp-query path (used on GPUs) runs here too; llvmpipe's figures under-report, so
// only completeness is checked: every pass collected, every frame counted, no negative time.
TEST_F(Frame, TimestampQueriesCollectEveryPass) {
  Renderer gpuTimed(gl::Profiler::Mode::GpuQuery);
  for (int i = 0; i < 3; ++i) gpuTimed.render(scene, scene.camera, W, H, nullptr);
  gpuTimed.graph.profiler().collect(true);
  const auto& p = gpuTimed.graph.profiler();
  EXPECT_EQ(p.passes(), (std::vector<std::string>{"Shadow", "GBuffer", "Lighting", "Bloom", "Tonemap"}));
  for (const auto& pass : p.passes()) {
    EXPECT_EQ(p.figure(pass).samples, 3) << pass;
    EXPECT_GE(p.figure(pass).lastMs, 0.0) << pass;
  }
}

}  // namespace
}  // namespace ew
