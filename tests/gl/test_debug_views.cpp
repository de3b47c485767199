// Debug views, the pixel probe and the EXR dump (debug_views/), headless on small frames.
// Views: every view of a synthetic frame (random G-buffer, HDR over 14 stops, a shadow map at its
// own size) against mapTexel, the CPU reference of view.frag, at every pixel; the colour bars;
// the depth linearisation against distances placed by hand; the layouts. Probe: its values
// against the buffers read back whole, its world position against the CPU's, its PCF result
// against the lighting pass's own output. Dump: the test room read back with OpenImageIO equals
// the GPU's buffers (float channels bit for bit), the header's matrices rebuild world positions
// the CPU ray cast agrees with, and a write that fails (a file-size limit, a missing directory)
// leaves no file.
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imageio.h>
#include <Imath/half.h>
#include <imgui.h>
#include <glm/gtc/matrix_transform.hpp>

#include <sys/resource.h>
#include <unistd.h>

#include <csignal>
#include <cstring>
#include <filesystem>
#include <random>
#include <set>

#include "debug_views/exr_dump.hpp"
#include "debug_views/inspector.hpp"
#include "debug_views/probe.hpp"
#include "debug_views/view_pass.hpp"
#include "debug_views/views.hpp"
#include "gl_test.hpp"
#include "file_io.hpp"
#include "image_io.hpp"
#include "bloom.hpp"
#include "lighting.hpp"
#include "renderer.hpp"
#include "scene_reference.hpp"
#include "tour.hpp"
#ifdef EDELWEISS_ASSET_DIR
#include "gltf_scene.hpp"
#endif

namespace ew {
namespace {

constexpr int W = 48, H = 24, S = 24;  // frame; the shadow map, square, so it shows letterboxed 1:1

class DebugViews : public test::GlTest {
protected:
  void SetUp() override {
    test::GlTest::SetUp();
    fill(W, H);
    frame = test::syntheticFrame(W, H);
  }

  // A frame of w x h with random buffers (every texture declared in it: the views list only those).
  void fill(int w, int h) {
    graph.setFrameSize(w, h);
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    for (const auto& c : kGBufferChannels) g.channel(c.name) = graph.texture(c.name, {c.format, SizeRule::Full});
    std::vector<float> albedo(w * h * 4), normal(w * h * 4), spec(w * h * 4), depth(w * h), hdr(w * h * 4);
    for (int i = 0; i < w * h; ++i) {
      for (int c = 0; c < 3; ++c) albedo[i * 4 + c] = u(rng);
      albedo[i * 4 + 3] = 1;
      const glm::vec3 n = glm::normalize(glm::vec3(u(rng) - 0.5f, u(rng) - 0.3f, u(rng) - 0.5f));
      normal[i * 4] = n.x, normal[i * 4 + 1] = n.y, normal[i * 4 + 2] = n.z;
      spec[i * 4] = u(rng), spec[i * 4 + 1] = u(rng) * 0.6f;
      depth[i] = i % 17 == 0 ? 1.0f : 0.9f + 0.0995f * u(rng);  // some "nothing drawn"
      const float stops = -10.0f + 14.0f * u(rng);  // beyond the legend's -8..+4 both ways
      const glm::vec3 tint(0.5f + u(rng), 0.5f + u(rng), 0.5f + u(rng));
      const glm::vec3 c = tint * (0.18f * std::exp2(stops) / luminance(tint));
      hdr[i * 4] = c.x, hdr[i * 4 + 1] = c.y, hdr[i * 4 + 2] = c.z, hdr[i * 4 + 3] = 1;
      if (i % 23 == 0) hdr[i * 4] = hdr[i * 4 + 1] = hdr[i * 4 + 2] = 0;  // black: no luminance
    }
    graph.upload(g.albedo, albedo);
    graph.upload(g.normal, normal);
    graph.upload(g.specular, spec);
    graph.upload(g.depth, depth);
    graph.upload(graph.texture("Lighting.HDR", {GL_RGBA16F, SizeRule::Full}), hdr);
    std::vector<float> map(S * S), ldr(w * h * 4);
    for (float& d : map) d = u(rng) < 0.2f ? 1.0f : 0.3f + 0.6f * u(rng);
    for (float& v : ldr) v = std::round(u(rng) * 255.0f) / 255.0f;
    graph.upload(graph.texture("Shadow.Depth", {GL_DEPTH_COMPONENT32F, SizeRule::Fixed, S, S}), map);
    graph.upload(graph.texture("Tonemap.LDR", {GL_RGBA8, SizeRule::Full}), ldr);
  }

  glm::vec4 texel(const std::vector<float>& t, TexId id, glm::ivec2 p) const {
    const glm::ivec2 s = graph.size(id);
    const size_t i = static_cast<size_t>(p.y) * s.x + p.x;
    if (isDepthFormat(graph.format(id))) return {t[i], 0, 0, 0};
    return {t[i * 4], t[i * 4 + 1], t[i * 4 + 2], t[i * 4 + 3]};
  }

  RenderGraph graph{gl::Profiler::Mode::CpuSync};
  GBufferOut g;
  FrameInputs frame;
};

// Every view, alone in the frame, at every pixel of its image against the CPU's mapping of the
// texel there (the LUT's interpolation of OpenImageIO's map and 8-bit output: 1.5 steps).
TEST_F(DebugViews, EveryViewMatchesTheCpuMapping) {
  DebugViewPass pass;
  pass.settings.colourBars = false;
  const std::vector<ViewSpec> views = listViews(graph);
  ASSERT_EQ(views.size(), 10u);  // albedo, normal, 2 specular, 2 depth, shadow, 2 HDR, LDR
  for (const ViewSpec& v : views) {
    SCOPED_TRACE(v.name);
    const ViewCell cell{v, pass.range(graph, frame, v), {}};
    const TexId out = pass.add(graph, std::span<const ViewCell>(&cell, 1));
    const glm::ivec4 r = pass.rects().at(0);
    const TexId src = graph.find(v.resource);
    ASSERT_EQ(glm::ivec2(r.z, r.w), graph.size(src)) << "shown 1:1";
    const std::vector<float> shown = graph.readRGBA(out), values = graph.readRGBA(src);
    int background = 0;
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) {
        const glm::vec3 got(shown[(y * W + x) * 4], shown[(y * W + x) * 4 + 1], shown[(y * W + x) * 4 + 2]);
        const glm::ivec2 t(x - r.x, y - r.y);
        if (t.x < 0 || t.y < 0 || t.x >= r.z || t.y >= r.w) {  // letterbox
          ASSERT_NEAR(got.x, 0.12f, 0.5f / 255) << x << "," << y;
          ++background;
          continue;
        }
        const glm::vec3 want = mapTexel(v, texel(values, src, t), cell.range);
        for (int c = 0; c < 3; ++c) ASSERT_NEAR(got[c], want[c], 1.5f / 255) << "pixel " << x << "," << y << " channel " << c;
      }
    EXPECT_EQ(background, W * H - r.z * r.w);
  }
}

// A view smaller than its texture (the grid's cells, the shadow map): each pixel the mean of the
// mapped texels its taps fall on, against the CPU at every pixel. view.frag's loop runs only
// here: a view at 1:1 gets the program without it. Footprints of 4 (4x4 taps) and 2.5 (3x3) keep
// every tap clear of a texel's edge, so CPU and GPU fetch the same texels.
TEST_F(DebugViews, ASmallerViewAveragesTheMappedTexelsOfItsFootprint) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::vector<float> hdr(192 * 96 * 4), depth(120 * 60);
  for (float& v : hdr) v = 0.01f + 3.0f * u(rng) * u(rng);
  for (float& d : depth) d = u(rng) < 0.1f ? 1.0f : 0.9f + 0.0995f * u(rng);
  graph.upload(graph.texture("Test.Big", {GL_RGBA16F, SizeRule::Fixed, 192, 96}), hdr);
  graph.upload(graph.texture("Test.BigDepth", {GL_DEPTH_COMPONENT32F, SizeRule::Fixed, 120, 60}), depth);
  DebugViewPass pass;
  pass.settings.colourBars = false;
  for (const char* name : {"Test.Big:luminance", "Test.Big:colour", "Test.Big:g", "Test.BigDepth:linear", "Test.BigDepth:raw"}) {
    SCOPED_TRACE(name);
    ViewSpec v;
    std::string error;
    ASSERT_TRUE(findView(graph, name, v, error)) << error;
    const ViewCell cell{v, pass.range(graph, frame, v), {}};
    const std::vector<float> shown = graph.readRGBA(pass.add(graph, std::span<const ViewCell>(&cell, 1)));
    const glm::ivec4 r = pass.rects().at(0);
    const TexId src = graph.find(v.resource);
    const glm::ivec2 size = graph.size(src);
    const glm::vec2 footprint = glm::vec2(size) / glm::vec2(r.z, r.w);
    ASSERT_EQ(r, glm::ivec4(0, 0, W, H)) << "the frame's aspect: filled";
    const glm::ivec2 taps = glm::clamp(glm::ivec2(glm::ceil(footprint - 1e-3f)), glm::ivec2(1), glm::ivec2(4));
    ASSERT_GT(taps.x * taps.y, 8);
    const std::vector<float> values = graph.readRGBA(src);
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) {
        glm::vec3 want(0.0f);
        for (int j = 0; j < taps.y; ++j)
          for (int i = 0; i < taps.x; ++i) {
            const glm::vec2 at = (glm::vec2(x, y) + (glm::vec2(i, j) + 0.5f) / glm::vec2(taps)) * footprint;
            want += mapTexel(v, texel(values, src, glm::clamp(glm::ivec2(glm::floor(at)), glm::ivec2(0), size - 1)), cell.range);
          }
        want /= static_cast<float>(taps.x * taps.y);
        for (int c = 0; c < 3; ++c) ASSERT_NEAR(shown[(y * W + x) * 4 + c], want[c], 1.5f / 255) << "pixel " << x << "," << y << " channel " << c;
      }
  }
}

// The listed views: from the channel table and the formats, and a new texture joins by itself.
TEST_F(DebugViews, TheListComesFromTheGraphAndTheChannelTable) {
  std::vector<std::string> names;
  for (const ViewSpec& v : listViews(graph)) names.push_back(v.name);
  const std::vector<std::string> expected = {"GBuffer.Albedo", "GBuffer.Normal", "GBuffer.Specular:intensity", "GBuffer.Specular:shininess",
                                             "GBuffer.Depth:linear", "GBuffer.Depth:raw", "Lighting.HDR:luminance", "Lighting.HDR:colour",
                                             "Shadow.Depth", "Tonemap.LDR"};
  // listViews keeps the graph's order; compare as sets of names.
  std::sort(names.begin(), names.end());
  std::vector<std::string> sorted = expected;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(names, sorted);
  graph.texture("Test.Extra", {GL_RGBA16F, SizeRule::Quarter});
  graph.texture("Overlay.LDR", {GL_RGBA8, SizeRule::Full});  // drawn after the views: left out
  const std::vector<ViewSpec> more = listViews(graph);
  EXPECT_EQ(more.size(), expected.size() + 2);
  EXPECT_EQ(more[more.size() - 2].name, "Test.Extra:luminance");
  ViewSpec v;
  std::string error;
  EXPECT_TRUE(findView(graph, "GBuffer.Normal:g*2", v, error)) << error;
  EXPECT_EQ(v.mode, ViewMode::Component);
  EXPECT_EQ(v.component, 1);
  EXPECT_EQ(v.scale, 2.0f);
  EXPECT_TRUE(findView(graph, "GBuffer.Depth", v, error));
  EXPECT_EQ(v.name, "GBuffer.Depth:linear");
  EXPECT_FALSE(findView(graph, "GBuffer.Nope", v, error));
  EXPECT_NE(error.find("no debug view 'GBuffer.Nope' (views: GBuffer.Albedo, "), std::string::npos) << error;
  EXPECT_FALSE(findView(graph, "Overlay.LDR:colour", v, error));
  EXPECT_FALSE(findView(graph, "GBuffer.Albedo:sparkle", v, error));
}

// Window depths of points at chosen distances come back as those distances, through the planes
// read off the projection; the range spans exactly the drawn texels' depths.
TEST_F(DebugViews, DepthIsLinearisedWithTheProjectionsPlanes) {
  const glm::vec2 planes = projectionPlanes(frame.proj);
  EXPECT_NEAR(planes.x, 0.1f, 1e-5f);
  EXPECT_NEAR(planes.y, 50.0f, 5e-3f);
  const glm::vec2 light = projectionPlanes(frame.lightView.proj);
  EXPECT_NEAR(light.x, frame.lightView.nearZ, 1e-5f);
  EXPECT_NEAR(light.y, frame.lightView.farZ, 1e-3f);
  for (float z : {0.1f, 0.37f, 2.0f, 13.0f, 49.0f}) {
    const glm::vec4 clip = frame.proj * glm::vec4(0.2f, -0.1f, -z, 1.0f);
    const float window = clip.z / clip.w * 0.5f + 0.5f;
    EXPECT_NEAR(linearDepth(window, planes.x, planes.y), z, 1e-4f * z + 1e-4f) << z;
  }
  DebugViewPass pass;
  ViewSpec v;
  std::string error;
  ASSERT_TRUE(findView(graph, "GBuffer.Depth:linear", v, error));
  const ViewRange r = pass.range(graph, frame, v);
  float lo = 1e9f, hi = -1e9f;
  for (float d : graph.readRGBA(g.depth))
    if (d < 1.0f) lo = std::min(lo, linearDepth(d, 0.1f, 50.0f)), hi = std::max(hi, linearDepth(d, 0.1f, 50.0f));
  EXPECT_NEAR(r.lo, lo, 1e-3f * lo);
  EXPECT_NEAR(r.hi, hi, 1e-3f * hi);
  // Near is bright: the range's near end maps to viridis' top (yellow), its far end to its bottom.
  const auto windowAt = [&](float z) {
    const glm::vec4 c = frame.proj * glm::vec4(0.0f, 0.0f, -z, 1.0f);
    return c.z / c.w * 0.5f + 0.5f;
  };
  const ViewRange twoToTen{2.0f, 10.0f, 0.1f, 50.0f};
  const glm::vec3 nearEnd = mapTexel(v, {windowAt(2.0f), 0, 0, 0}, twoToTen), farEnd = mapTexel(v, {windowAt(10.0f), 0, 0, 0}, twoToTen);
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(nearEnd[c], colourMap("viridis", 1.0f)[c], 2e-3f);
    EXPECT_NEAR(farEnd[c], colourMap("viridis", 0.0f)[c], 2e-3f);
  }
  EXPECT_GT(luminance(nearEnd), 4.0f * luminance(farEnd));
  EXPECT_EQ(mapTexel(v, {1.0f, 0, 0, 0}, r), glm::vec3(0.0f)) << "nothing drawn is black";
}

// The colour bars hold the mapping's colours from lo (left) to hi (right), and the labels name
// the range's ends.
TEST_F(DebugViews, ColourBarsShowTheMappingAndItsNumbers) {
  fill(640, 360);
  DebugViewPass pass;
  ViewSpec v;
  std::string error;
  for (const char* name : {"GBuffer.Depth:linear", "Lighting.HDR:luminance", "GBuffer.Specular:shininess"}) {
    SCOPED_TRACE(name);
    ASSERT_TRUE(findView(graph, name, v, error));
    const ViewCell cell{v, pass.range(graph, frame, v), {}};
    const std::vector<float> shown = graph.readRGBA(pass.add(graph, std::span<const ViewCell>(&cell, 1)));
    ASSERT_EQ(pass.bars().size(), 1u);
    const glm::ivec4 b = pass.bars()[0];
    for (int x = b.x; x < b.x + b.z; x += 7) {
      const size_t i = (static_cast<size_t>(b.y + b.w / 2) * 640 + x) * 4;
      const glm::vec3 want = barColour(v.mode, (static_cast<float>(x - b.x) + 0.5f) / static_cast<float>(b.z));
      for (int c = 0; c < 3; ++c) ASSERT_NEAR(shown[i + c], want[c], 1.5f / 255) << x;
    }
    bool named = false, lo = false;
    for (const ScreenLabel& l : pass.labels()) {
      named = named || l.text.starts_with(name);
      lo = lo || l.text.find(v.mode == ViewMode::Luminance ? "-8" : v.mode == ViewMode::Linear ? "near " : "0") == 0;
    }
    EXPECT_TRUE(named && lo);
  }
}

// Grid: every view, none overlapping, each at its texture's aspect; split: side by side.
TEST_F(DebugViews, GridAndSplitLayouts) {
  fill(640, 320);  // the textures' aspect
  DebugViewPass pass;
  std::vector<ViewCell> cells;
  for (const ViewSpec& v : listViews(graph)) cells.push_back({v, pass.range(graph, frame, v), {}});
  pass.add(graph, cells);
  const auto& r = pass.rects();
  ASSERT_EQ(r.size(), cells.size());
  for (size_t i = 0; i < r.size(); ++i) {
    const glm::ivec2 s = graph.size(graph.find(cells[i].view.resource));
    EXPECT_NEAR(static_cast<float>(r[i].z) / r[i].w, static_cast<float>(s.x) / s.y, 0.03f) << cells[i].view.name;
    EXPECT_GE(r[i].w, 60) << "cells of a 640x320 grid stay readable";
    for (size_t j = 0; j < i; ++j)
      EXPECT_TRUE(r[i].x >= r[j].x + r[j].z || r[j].x >= r[i].x + r[i].z || r[i].y >= r[j].y + r[j].w || r[j].y >= r[i].y + r[i].w);
  }
  cells.resize(2);
  pass.add(graph, cells);
  EXPECT_EQ(pass.rects()[0].y, pass.rects()[1].y);
  EXPECT_LT(pass.rects()[0].x + pass.rects()[0].z, pass.rects()[1].x + 1);
}

// The probe's numbers are the buffers' own; its position and shadow lookup those the lighting
// pass used: shading with its PCF result gives the pass's Lighting.HDR at that pixel.
TEST_F(DebugViews, ProbeReportsTheBuffersAndTheLightingPassesShadowLookup) {
  // A shadow map whose every 3x3 lookup inside the frustum is partly lit.
  std::vector<float> map(S * S);
  for (int i = 0; i < S * S; ++i) map[i] = (i % S + i / S) % 2 ? 0.0f : 1.0f;  // a texel checker: every lookup partial
  const TexId shadow = graph.find("Shadow.Depth");
  graph.upload(shadow, map);
  LightingPass lighting;
  const TexId hdr = lighting.add(graph, g, shadow, frame);
  const auto hdrValues = graph.readRGBA(hdr), depth = graph.readRGBA(g.depth), normal = graph.readRGBA(g.normal);
  const auto albedo = graph.readRGBA(g.albedo), spec = graph.readRGBA(g.specular);
  BloomPass bloom;  // a quarter of the frame: the probe reads the texel its pixel falls in
  const TexId glow = bloom.add(graph, hdr).blurV;
  const auto glowValues = graph.readRGBA(glow);
  const int glowWidth = graph.size(glow).x;
  int inside = 0, partial = 0;
  for (int y = 0; y < H; y += 3)
    for (int x = 0; x < W; x += 2) {
      const nlohmann::json j = probePixel(graph, frame, lighting.settings, x, y);
      const glm::ivec2 p(x, H - 1 - y);
      const size_t i = static_cast<size_t>(p.y) * W + p.x;
      ASSERT_EQ(j["buffers"]["GBuffer.Depth"]["value"][0].get<float>(), depth[i]);
      for (int c = 0; c < 4; ++c) {
        ASSERT_EQ(j["buffers"]["GBuffer.Albedo"]["value"][c].get<float>(), albedo[i * 4 + c]);
        ASSERT_EQ(j["buffers"]["Lighting.HDR"]["value"][c].get<float>(), hdrValues[i * 4 + c]);
        const size_t b = static_cast<size_t>(p.y / BLOOM_DOWNSAMPLE) * glowWidth + p.x / BLOOM_DOWNSAMPLE;
        ASSERT_EQ(j.at("buffers").at("Bloom.BlurV").at("value").at(c).get<float>(), glowValues[b * 4 + c]);
      }
      ASSERT_EQ(j["buffers"]["GBuffer.Specular"]["value"].size(), 2u);
      if (depth[i] >= 1.0f) {
        EXPECT_TRUE(j["world"].is_null());
        continue;
      }
      const glm::vec2 ndc = (glm::vec2(p) + 0.5f) / glm::vec2(W, H) * 2.0f - 1.0f;
      const glm::vec4 w = frame.invViewProj * glm::vec4(ndc, depth[i] * 2.0f - 1.0f, 1.0f);
      const glm::vec3 P = glm::vec3(w) / w.w;
      for (int c = 0; c < 3; ++c) ASSERT_NEAR(j["world"][c].get<float>(), P[c], 1e-5f * (1 + std::abs(P[c])));
      const glm::vec3 N = glm::normalize(glm::vec3(normal[i * 4], normal[i * 4 + 1], normal[i * 4 + 2]));
      const glm::vec4 clip = frame.lightView.viewProj * glm::vec4(P + N * lighting.settings.normalOffset, 1.0f);
      for (int c = 0; c < 4; ++c) ASSERT_NEAR(j["shadow"]["lightClip"][c].get<float>(), clip[c], 1e-4f);
      const float pcf = j["shadow"]["pcf"].get<float>();
      if (j["shadow"]["inside"].get<bool>()) {
        ++inside;
        partial += pcf > 0.0f && pcf < 1.0f;
        const glm::ivec2 t(j["shadow"]["texel"][0].get<int>(), j["shadow"]["texel"][1].get<int>());
        ASSERT_EQ(j["shadow"]["storedDepth"].get<float>(), map[static_cast<size_t>(t.y) * S + t.x]);
      }
      const glm::vec3 lit = shadePoint(P, N, glm::vec3(albedo[i * 4], albedo[i * 4 + 1], albedo[i * 4 + 2]), spec[i * 4],
                                       std::max(spec[i * 4 + 1], 1.0f), frame.cameraPos, frame.light,
                                       frame.ambient, pcf);
      for (int c = 0; c < 3; ++c) ASSERT_TRUE(test::near(hdrValues[i * 4 + c], lit[c], 2e-3f, 1e-4f)) << x << "," << y << " pcf " << pcf;
    }
  EXPECT_GT(inside, 50);
  EXPECT_GT(partial, 5) << "the map should give partial PCF results";
  EXPECT_THROW(probePixel(graph, frame, lighting.settings, W, 0), std::runtime_error);
}

// The test room, dumped and read back with OpenImageIO.
class Dump : public test::GlTest {
protected:
  static constexpr int DW = 96, DH = 54;
  void SetUp() override {
    test::GlTest::SetUp();
    dir = std::filesystem::temp_directory_path() / ("edelweiss_dump_" + std::to_string(getpid()));
    std::filesystem::create_directories(dir);
  }
  void TearDown() override {
    std::filesystem::remove_all(dir);
    test::GlTest::TearDown();
  }
  std::filesystem::path dir;
};

TEST_F(Dump, ExrHoldsEveryBufferAndRebuildsPositions) {
  Scene scene = makeTestScene();
  Renderer renderer(gl::Profiler::Mode::CpuSync);
  ASSERT_TRUE(renderer.render(scene, scene.camera, DW, DH, nullptr).valid());
  const FrameInputs f = makeFrameInputs(scene, scene.camera, DW, DH);
  const RenderGraph& graph = renderer.graph;
  const std::filesystem::path path = exrDumpPath(dir, 7, "bloom");
  std::string error;
  ASSERT_TRUE(writeExrDump(path, gatherExrDump(graph, f, 7, {"bloom", true, 12.25}), error)) << error;
  EXPECT_FALSE(std::filesystem::exists(partialPath(path)));

  auto in = OIIO::ImageInput::open(path.string());
  ASSERT_TRUE(in) << OIIO::geterror();
  int parts = 0;
  std::set<std::string> seen;
  glm::mat4 worldToNDC(0.0f);
  std::vector<float> depth;
  for (int sub = 0; in->seek_subimage(sub, 0); ++sub, ++parts) {
    const OIIO::ImageSpec& spec = in->spec();
    std::vector<float> pixels(static_cast<size_t>(spec.width) * spec.height * spec.nchannels);
    ASSERT_TRUE(in->read_image(sub, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, pixels.data()));
    EXPECT_EQ(spec.get_int_attribute("frame"), 7);
    EXPECT_EQ(spec.get_string_attribute("tourStop"), "bloom");
    EXPECT_EQ(spec.get_string_attribute("tourPhase"), "dwell");
    const OIIO::ParamValue* time = spec.find_attribute("tourTime", OIIO::TypeDesc::DOUBLE);
    ASSERT_TRUE(time);
    EXPECT_EQ(*static_cast<const double*>(time->data()), 12.25);
    if (sub == 0) {
      EXPECT_EQ(spec.get_string_attribute("oiio:subimagename"), "frame");
      const OIIO::ParamValue* m = spec.find_attribute("worldToNDC", OIIO::TypeMatrix44);
      ASSERT_TRUE(m);
      std::memcpy(&worldToNDC[0][0], m->data(), sizeof worldToNDC);
      EXPECT_NEAR(spec.get_float_attribute("near"), scene.camera.nearZ, 1e-5f);
      EXPECT_NEAR(spec.get_float_attribute("far"), scene.camera.farZ, 1e-2f);
    }
    for (int c = 0; c < spec.nchannels; ++c) {
      const std::string& name = spec.channelnames[c];
      seen.insert(name);
      const std::string texture = name.substr(0, name.rfind('.'));
      const TexId id = graph.find(texture);
      ASSERT_TRUE(id.valid()) << name;
      ASSERT_EQ(graph.size(id), glm::ivec2(spec.width, spec.height)) << name;
      const bool depthFormat = isDepthFormat(graph.format(id));
      EXPECT_EQ(spec.channelformat(c), depthFormat ? OIIO::TypeDesc::FLOAT : OIIO::TypeDesc::HALF) << name;
      const std::vector<float> gpu = graph.readRGBA(id);
      // The component the channel's own name says (not exrComponents, which writes the names).
      const int comp = depthFormat ? 0 : static_cast<int>(std::string_view("RGBA").find(name.back()));
      ASSERT_GE(comp, 0) << name;
      for (int y = 0; y < spec.height; ++y)
        for (int x = 0; x < spec.width; ++x) {
          const size_t gi = static_cast<size_t>(spec.height - 1 - y) * spec.width + x;
          const float want = depthFormat ? gpu[gi] : static_cast<float>(half(gpu[gi * 4 + comp]));
          const float got = pixels[(static_cast<size_t>(y) * spec.width + x) * spec.nchannels + c];
          ASSERT_EQ(std::memcmp(&got, &want, sizeof got), 0) << name << " at " << x << "," << y << ": " << got << " vs " << want;
        }
      if (name == "GBuffer.Depth.Z") {
        depth.resize(static_cast<size_t>(spec.width) * spec.height);
        for (size_t i = 0; i < depth.size(); ++i) depth[i] = pixels[i * spec.nchannels + c];
      }
    }
  }
  EXPECT_EQ(parts, 3) << "frame, Bloom (half size), Shadow (the map's size)";
  for (const char* n : {"GBuffer.Albedo.R", "GBuffer.Normal.B", "GBuffer.Specular.G", "GBuffer.Depth.Z", "Lighting.HDR.A", "Bloom.BlurV.B",
                        "Shadow.Depth.Z", "Tonemap.LDR.R"})
    EXPECT_TRUE(seen.count(n)) << n;
  EXPECT_FALSE(seen.count("Overlay.LDR.R"));

  // Positions from the file alone (depth and worldToNDC, rows top down) against the CPU's ray cast:
  // within 1 mm plus 0.05% of the distance (float depth near 1 is the limit).
  ASSERT_EQ(depth.size(), static_cast<size_t>(DW) * DH);
  const glm::mat4 inv = glm::inverse(worldToNDC);
  test::SceneReference reference{scene, testSceneMeshes()};
  int checked = 0;
  for (int y = 1; y < DH; y += 4)
    for (int x = 1; x < DW; x += 4) {
      const float d = depth[static_cast<size_t>(y) * DW + x];
      if (d >= 1.0f) continue;
      const glm::vec2 ndc((x + 0.5f) / DW * 2.0f - 1.0f, 1.0f - (y + 0.5f) / DH * 2.0f);
      const glm::vec4 w = inv * glm::vec4(ndc, d * 2.0f - 1.0f, 1.0f);
      const glm::vec3 P = glm::vec3(w) / w.w;
      const glm::vec4 a = f.invViewProj * glm::vec4(ndc, -1.0f, 1.0f), b = f.invViewProj * glm::vec4(ndc, 1.0f, 1.0f);
      const glm::vec3 from = glm::vec3(a) / a.w, dir = glm::normalize(glm::vec3(b) / b.w - from);
      const auto hit = reference.cast(from, dir, 1e4f, false);
      if (!hit) continue;
      const float distance = glm::length(hit->position - f.cameraPos);
      // Silhouette pixels may see another surface than the ray through their centre.
      if (glm::length(P - hit->position) > 0.05f * distance) continue;
      EXPECT_LT(glm::length(P - hit->position), 1e-3f + 5e-4f * distance) << x << "," << y;
      ++checked;
    }
  EXPECT_GT(checked, DW * DH / 16 * 8 / 10);
}

// The views of a rendered frame: every texture it drew has one (the issue's ten by name), the
// list leaves none out.
TEST_F(Dump, EveryTextureOfARenderedFrameHasAView) {
  Scene scene = makeTestScene();
  Renderer renderer(gl::Profiler::Mode::CpuSync);
  ASSERT_TRUE(renderer.render(scene, scene.camera, DW, DH, nullptr).valid());
  const RenderGraph& graph = renderer.graph;
  const std::vector<ViewSpec> views = listViews(graph);
  const auto hasView = [&](const std::string& n) {
    return std::any_of(views.begin(), views.end(), [&](const ViewSpec& v) { return v.resource == n; });
  };
  for (const char* n : {"GBuffer.Albedo", "GBuffer.Normal", "GBuffer.Specular", "GBuffer.Depth", "Shadow.Depth", "Lighting.HDR",
                        "Bloom.Bright", "Bloom.BlurH", "Bloom.BlurV", "Tonemap.LDR"})
    EXPECT_TRUE(hasView(n)) << n;
  for (uint32_t i = 0; i < graph.count(); ++i) {
    const std::string& n = graph.name(TexId{i});
    if (!n.starts_with("Overlay.") && !n.starts_with("Debug.")) EXPECT_TRUE(hasView(n)) << n;
  }
}

// A write cut short by a file-size limit (as a full disk would) fails with the file named and
// leaves neither the file nor its temporary; so does a missing directory.
TEST_F(Dump, AFailedWriteLeavesNoFile) {
  Scene scene = makeTestScene();
  Renderer renderer(gl::Profiler::Mode::CpuSync);
  ASSERT_TRUE(renderer.render(scene, scene.camera, DW, DH, nullptr).valid());
  const ExrDump dump = gatherExrDump(renderer.graph, makeFrameInputs(scene, scene.camera, DW, DH), 0);
  const std::filesystem::path path = exrDumpPath(dir, 0, "");
  std::string error;
  EXPECT_FALSE(writeExrDump(dir / "missing" / "x.exr", dump, error));
  EXPECT_NE(error.find("missing/x.exr: the directory"), std::string::npos) << error;
  EXPECT_FALSE(std::filesystem::exists(dir / "missing"));

  // The limit for this process, for the one write (a forked child would need llvmpipe's threads).
  rlimit saved{};
  ASSERT_EQ(getrlimit(RLIMIT_FSIZE, &saved), 0);
  const auto previous = std::signal(SIGXFSZ, SIG_IGN);  // the write then fails with EFBIG instead of killing us
  rlimit limit = saved;
  limit.rlim_cur = 64 * 1024;
  ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &limit), 0);
  std::string message;
  const bool written = writeExrDump(path, dump, message);
  setrlimit(RLIMIT_FSIZE, &saved);
  std::signal(SIGXFSZ, previous);
  EXPECT_FALSE(written) << "the write should fail under a 64 KiB limit";
  EXPECT_EQ(message.rfind(path.string() + ": ", 0), 0u) << message;
  EXPECT_NE(message.find("File too large"), std::string::npos) << message;
  EXPECT_FALSE(std::filesystem::exists(path));
  EXPECT_FALSE(std::filesystem::exists(partialPath(path)));
  // And without the limit it is written.
  EXPECT_TRUE(writeExrDump(path, dump, error)) << error;
  EXPECT_GT(std::filesystem::file_size(path), 64u * 1024u);
}

// The inspector draws what its state (the keys' and the panel's) says: the chosen view alone, the
// view beside the final image, the grid of every view, or the final image itself.
class DebugViewsInspector : public Dump {
protected:
  // The test room drawn through a renderer with an inspector hooked in, as the program sets them up.
  struct Inspected {
    explicit Inspected(bool windowed = false) : inspector(renderer, info, windowed) {}
    // The texture the frame ends in (Debug.View when a view is shown).
    std::string draw(int w = DW, int h = DH, const Renderer::OverlayBuilder& ui = nullptr) {
      return renderer.graph.name(renderer.render(scene, scene.camera, w, h, ui));
    }
    Scene scene = makeTestScene();
    Renderer renderer{gl::Profiler::Mode::CpuSync};
    UiInfo info;
    Inspector inspector;
  };
};

// An effect switched off leaves its textures in the graph with an earlier frame's contents: the
// probe leaves them out, as the dump does.
TEST_F(DebugViewsInspector, TheProbeLeavesOutWhatThisFrameDidNotDraw) {
  Scene scene = makeTestScene();
  Renderer renderer(gl::Profiler::Mode::CpuSync);
  const auto probe = [&] {
    renderer.render(scene, scene.camera, DW, DH, nullptr);
    return probePixel(renderer.graph, makeFrameInputs(scene, scene.camera, DW, DH), renderer.lighting.settings, DW / 2, DH / 2);
  };
  EXPECT_TRUE(probe()["buffers"].contains("Bloom.BlurV"));
  renderer.effects.bloom = false;
  const nlohmann::json j = probe();
  EXPECT_FALSE(j["buffers"].contains("Bloom.BlurV"));
  EXPECT_TRUE(j["buffers"].contains("Lighting.HDR"));
}

// An effect switched off leaves its textures in the graph: the list leaves them out, and a view of
// one stays chosen, showing the final image with a line saying why, until the effect is back.
TEST_F(DebugViewsInspector, AViewOfASwitchedOffEffectWaitsForIt) {
  Inspected t;
  Renderer& renderer = t.renderer;
  UiInfo& info = t.info;
  Inspector& inspector = t.inspector;
  const auto draw = [&] { return t.draw(); };
  const auto listed = [&](const std::string& n) {
    return std::count(inspector.names().begin(), inspector.names().end(), n) == 1;
  };
  const auto said = [&] {
    return std::any_of(info.inspect.begin(), info.inspect.end(), [](const std::string& l) { return l.find("not drawn this frame") != std::string::npos; });
  };
  inspector.select("Bloom.Bright:colour");
  EXPECT_EQ(draw(), "Debug.View");
  EXPECT_TRUE(listed("Bloom.Bright:colour"));
  renderer.effects.bloom = false;
  EXPECT_EQ(draw(), "Tonemap.LDR");
  EXPECT_FALSE(listed("Bloom.Bright:colour"));
  EXPECT_TRUE(listed("Lighting.HDR:luminance"));
  EXPECT_EQ(inspector.state().view, "Bloom.Bright:colour");
  EXPECT_TRUE(said());
  ViewSpec v;
  std::string error;
  EXPECT_FALSE(findView(renderer.graph, "Bloom.BlurV:colour", v, error)) << "stale texture offered as TEXTURE:MODE";
  renderer.effects.bloom = true;
  EXPECT_EQ(draw(), "Debug.View");
  EXPECT_FALSE(said());
}

TEST_F(DebugViewsInspector, ShowsWhatItsStateSays) {
  Inspected t;
  Renderer& renderer = t.renderer;
  UiInfo& info = t.info;
  Inspector& inspector = t.inspector;
  const auto draw = [&] { return t.draw(); };
  EXPECT_EQ(draw(), "Tonemap.LDR") << "no view chosen: the final image";
  const std::vector<std::string> names = inspector.names();
  ASSERT_GE(names.size(), 10u);
  const auto texts = [&] {
    std::vector<std::string> t;
    for (const ScreenLabel& l : info.labels) t.push_back(l.text);
    return t;
  };
  for (int i : {0, 4, static_cast<int>(names.size()) - 1}) {
    SCOPED_TRACE(names[static_cast<size_t>(i)]);
    inspector.state().choose(names, i);
    EXPECT_EQ(draw(), "Debug.View");
    ASSERT_FALSE(info.labels.empty());
    EXPECT_TRUE(info.labels[0].text.starts_with(names[static_cast<size_t>(i)])) << info.labels[0].text;
    for (const std::string& t : texts()) EXPECT_FALSE(t.starts_with("final")) << t;
  }
  inspector.state().setSplit(true, names);
  EXPECT_EQ(draw(), "Debug.View");
  std::vector<std::string> shown = texts();
  EXPECT_TRUE(shown.at(0).starts_with(names.back()));
  EXPECT_EQ(std::count(shown.begin(), shown.end(), "final (Tonemap.LDR)"), 1);
  inspector.state().setGrid(true);
  EXPECT_EQ(draw(), "Debug.View");
  shown = texts();
  for (const std::string& n : names) EXPECT_EQ(std::count(shown.begin(), shown.end(), n), 1) << n;
  inspector.state().choose(names, -1);
  EXPECT_EQ(draw(), "Tonemap.LDR");
}

// The window's panel, clicked through ImGui's own input (a headless Ui has no backend to feed it,
// so the test sets the mouse as the GLFW backend would): the split box, then an entry of the view
// list; the state, and the frame, follow each click.
TEST_F(DebugViewsInspector, ThePanelsClicksChooseTheView) {
  constexpr int PW = 1280, PH = 720;  // font scale 1: the list's popup fits below its box
  Inspected t(true);  // windowed: the panel is in the overlay
  UiInfo& info = t.info;
  Inspector& inspector = t.inspector;
  Ui ui(nullptr);
  ASSERT_TRUE(info.panel);
  const std::function<void()> panel = info.panel;
  ImVec2 listAt, splitMin, splitMax;
  float frameHeight = 0, lineHeight = 0, fontSize = 0;
  info.panel = [&] {  // where the panel's widgets are, as ImGui lays them out
    listAt = ImGui::GetCursorScreenPos();
    frameHeight = ImGui::GetFrameHeight();
    lineHeight = ImGui::GetTextLineHeightWithSpacing();
    fontSize = ImGui::GetFontSize();
    panel();
    splitMin = ImGui::GetItemRectMin();  // the last widget: the split box
    splitMax = ImGui::GetItemRectMax();
  };
  const auto draw = [&] { return t.draw(PW, PH, [&] { return ui.build(info, PW, PH, 1.0f / 60.0f); }); };
  const auto click = [&](ImVec2 p) {
    ImGuiIO& io = ImGui::GetIO();
    io.MousePos = p;
    io.MouseDown[0] = true;
    draw();
    io.MouseDown[0] = false;
    draw();
  };
  EXPECT_EQ(draw(), "Overlay.LDR");
  ASSERT_GT(splitMax.x, splitMin.x);
  const std::vector<std::string> names = inspector.names();
  ASSERT_GE(names.size(), 10u);

  click(ImVec2(0.5f * (splitMin.x + splitMax.x), 0.5f * (splitMin.y + splitMax.y)));
  EXPECT_EQ(inspector.state().layout, ViewState::Layout::Split);
  EXPECT_EQ(inspector.state().view, names.front()) << "split with nothing chosen shows the first view";
  draw();
  EXPECT_TRUE(t.renderer.graph.declaredThisFrame(t.renderer.graph.find("Debug.View")));

  click(ImVec2(listAt.x + 40.0f, listAt.y + 0.5f * frameHeight));  // opens the list
  // Its entries below the box: the final image, then the views; the popup's padding is 8 pixels.
  const int entry = 3;  // names[2]
  click(ImVec2(listAt.x + 40.0f, listAt.y + frameHeight + 8.0f + static_cast<float>(entry) * lineHeight + 0.5f * fontSize));
  EXPECT_EQ(inspector.state().view, names[2]);
  EXPECT_EQ(inspector.state().layout, ViewState::Layout::Split) << "choosing keeps the split";
  click(ImVec2(0.5f * (splitMin.x + splitMax.x), 0.5f * (splitMin.y + splitMax.y)));
  EXPECT_EQ(inspector.state().layout, ViewState::Layout::Single);
  EXPECT_EQ(inspector.state().view, names[2]);
}

// One frame of a tour as `edelweiss tour` draws it (src/main.cpp's tourFrame): the stop's
// switches over the defaults, the camera at the pose, the animation's clock at the tour's time.
FrameInputs drawTourFrame(Renderer& renderer, Scene& scene, const TourPath& path, double t, int w, int h) {
  const TourPose pose = path.at(t);
  renderer.effects = withSwitches(Effects{}, pose.switches);
  const Camera camera = scene.tourCamera(pose.eye, pose.look);
  EXPECT_TRUE(renderer.render(scene, camera, w, h, nullptr, t).valid());
  return makeFrameInputs(scene, camera, w, h);
}

// Two dumps hold the same parts, channels and values bit for bit, and the same matrices.
void expectSameDump(const ExrDump& a, const ExrDump& b) {
  ASSERT_EQ(a.parts.size(), b.parts.size());
  for (size_t p = 0; p < a.parts.size(); ++p) {
    const ExrPart &pa = a.parts[p], &pb = b.parts[p];
    SCOPED_TRACE(pa.name);
    ASSERT_EQ(pa.name, pb.name);
    ASSERT_EQ(glm::ivec2(pa.width, pa.height), glm::ivec2(pb.width, pb.height));
    ASSERT_EQ(pa.channels.size(), pb.channels.size());
    for (size_t c = 0; c < pa.channels.size(); ++c) {
      ASSERT_EQ(pa.channels[c].name, pb.channels[c].name);
      ASSERT_EQ(pa.channels[c].values.size(), pb.channels[c].values.size());
      size_t differ = 0;
      for (size_t i = 0; i < pa.channels[c].values.size(); ++i)
        differ += std::memcmp(&pa.channels[c].values[i], &pb.channels[c].values[i], sizeof(float)) != 0;
      EXPECT_EQ(differ, 0u) << pa.channels[c].name << ": texels that differ";
    }
  }
  EXPECT_EQ(a.viewProj, b.viewProj);
  EXPECT_EQ(a.lightViewProj, b.lightViewProj);
}

// The channels' textures, for checking what a dump left out.
std::set<std::string> dumpedTextures(const ExrDump& d) {
  std::set<std::string> t;
  for (const ExrPart& p : d.parts)
    for (const ExrChannel& c : p.channels) t.insert(c.name.substr(0, c.name.rfind('.')));
  return t;
}

// `tour --dump-exr --frame N` draws frame N alone: it must dump what the whole run, frames 0 to N,
// drew at N. Here a run of a two-stop tour of the test room at 10 frames a second, checked at a
// flight and at a dwell whose effects are switched off after frames that had them on (the map and
// the bloom then hold an earlier frame's contents, which the dump must leave out: a frame drawn
// alone has none).
TEST_F(Dump, ATourFrameDrawnAloneIsTheWholeRunsFrame) {
  const char* text = R"(stop near
  label near
  eye 2 1.5 2.5
  look 0 0.5 0
  dwell 1
  travel 1
stop far
  label far
  eye -2.5 1.2 2
  look 0.5 0.4 0
  set shadows off
  compare bloom
  dwell 1
  travel 1
)";
  Tour tour;
  std::string error;
  ASSERT_TRUE(parseTour(text, "test", kEffectNames, tour, error)) << error;
  const TourPath path(tour);
  Scene scene = makeTestScene();
  Renderer run(gl::Profiler::Mode::CpuSync);
  int checked = 0;
  for (int f = 0; f <= 35; ++f) {
    const double t = f / 10.0;
    const FrameInputs inputs = drawTourFrame(run, scene, path, t, DW, DH);
    if (f != 15 && f != 22 && f != 35) continue;  // flying to far, far without shadows and bloom, flying back
    SCOPED_TRACE("frame " + std::to_string(f));
    const ExrDump whole = gatherExrDump(run.graph, inputs, f);
    Renderer alone(gl::Profiler::Mode::CpuSync);
    const ExrDump single = gatherExrDump(alone.graph, drawTourFrame(alone, scene, path, t, DW, DH), f);
    expectSameDump(whole, single);
    const std::set<std::string> textures = dumpedTextures(whole);
    EXPECT_TRUE(textures.count("GBuffer.Depth") && textures.count("Lighting.HDR"));
    EXPECT_EQ(textures.count("Shadow.Depth") + textures.count("Bloom.BlurV"), f == 22 ? 0u : 2u) << "switched off: not this frame's";
    ++checked;
  }
  EXPECT_EQ(checked, 3);
}

#ifdef EDELWEISS_ASSET_DIR
// The same on the museum's own tour, where the raptor is animated and casts its shadow over the
// map's static copy: frames every 2 s of the loop, checked in the first halves of the shadows,
// bloom and animation comparisons (the effect off after frames with it on) and in a flight.
TEST_F(Dump, AMuseumTourFrameDrawnAloneIsTheWholeRunsFrame) {
  SceneData data;
  std::string error;
  ASSERT_TRUE(loadGltfScene(std::filesystem::path(EDELWEISS_ASSET_DIR) / "museum.gltf", {}, data, error)) << error;
  Scene museum = makeScene(std::move(data), "museum");
  Tour tour;
  ASSERT_TRUE(loadTour(EDELWEISS_TOUR_FILE, kEffectNames, tour, error)) << error;
  const TourPath path(tour);
  const auto stop = [&](const char* name) {
    for (size_t k = 0; k < tour.stops.size(); ++k)
      if (tour.stops[k].name == name) return k;
    ADD_FAILURE() << "no stop " << name;
    return size_t{0};
  };
  std::map<double, std::string> checks;
  for (const char* name : {"shadows", "bloom", "animation"})
    checks[path.dwellStart(stop(name)) + 0.25 * tour.stops[stop(name)].dwell] = name;  // its effect off
  checks[path.dwellStart(stop("aniso")) - 1.0] = "flying to aniso";
  std::map<double, std::string> frames = checks;
  for (double t = 0.0; t < checks.rbegin()->first; t += 2.0) frames.emplace(t, "");
  Renderer run(gl::Profiler::Mode::CpuSync);
  for (const auto& [t, what] : frames) {
    const FrameInputs inputs = drawTourFrame(run, museum, path, t, DW, DH);
    if (what.empty()) continue;
    SCOPED_TRACE(what);
    const ExrDump whole = gatherExrDump(run.graph, inputs, 0);
    Renderer alone(gl::Profiler::Mode::CpuSync);
    expectSameDump(whole, gatherExrDump(alone.graph, drawTourFrame(alone, museum, path, t, DW, DH), 0));
    const std::set<std::string> textures = dumpedTextures(whole);
    if (what == "shadows") EXPECT_FALSE(textures.count("Shadow.Depth") || textures.count("Shadow.Static"));
    if (what == "bloom") EXPECT_FALSE(textures.count("Bloom.BlurV"));
  }
}
#endif

}  // namespace
}  // namespace ew
