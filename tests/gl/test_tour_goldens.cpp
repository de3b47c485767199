// The tour as a regression test: one frame of each stop of the museum tour at 320x180, at the
// moment the stop shows its effect (TourPath::showcase), against tests/golden/tour/<stop>.png
// with golden.hpp's tolerance. Only where the build baked the museum.
// Regenerate: EDELWEISS_UPDATE_GOLDEN=1 build/release/tests/gl_tests --gtest_filter='TourGolden.*'
// Then each effect switched off and on at its own stop: it changes the picture where and how it
// should (the buffers it must not touch stay bit-identical).
#include "gl_test.hpp"
#include "golden.hpp"
#include "gltf_scene.hpp"
#include "renderer.hpp"
#include "tour.hpp"

#include <algorithm>
#include <cmath>

namespace ew {
namespace {

class TourGolden : public test::GlTest {
protected:
  static void SetUpTestSuite() {
    GlTest::SetUpTestSuite();
    SceneData data;
    std::string error;
    ASSERT_TRUE(loadGltfScene(std::filesystem::path(EDELWEISS_ASSET_DIR) / "museum.gltf", {}, data, error)) << error;
    museum_ = std::make_unique<Scene>(makeScene(std::move(data), "museum"));
    ASSERT_TRUE(loadTour(EDELWEISS_TOUR_FILE, kEffectNames, tour_, error)) << error;
  }
  static void TearDownTestSuite() {
    museum_.reset();
    GlTest::TearDownTestSuite();
  }
  static inline std::unique_ptr<Scene> museum_;
  static inline Tour tour_;
};

TEST_F(TourGolden, EveryStopMatchesItsGolden) {
  ASSERT_TRUE(museum_);
  const TourPath path(tour_);
  Renderer renderer(gl::Profiler::Mode::CpuSync);
  for (size_t k = 0; k < tour_.stops.size(); ++k) {
    SCOPED_TRACE("stop " + tour_.stops[k].name);
    const double t = path.showcase(k);
    const TourPose pose = path.at(t);
    renderer.effects = withSwitches(Effects{}, pose.switches);
    const Camera camera = museum_->tourCamera(pose.eye, pose.look);
    const TexId ldr = renderer.render(*museum_, camera, 320, 180, nullptr, t);
    ASSERT_TRUE(ldr.valid());
    test::expectMatchesGolden(readbackLDR(renderer.graph, ldr), "tour/" + tour_.stops[k].name);
  }
}

// `frame` without --eye/--look: the overview sees every statue, pedestal, dragon and the raptor
// whole (every vertex of theirs, every pose of the raptor's, inside the frame) at 16:9 and at
// narrower and wider frames; a portrait one keeps the sides of the hall in view.
TEST_F(TourGolden, TheOverviewSeesEveryModelWholeAtAnyAspect) {
  ASSERT_TRUE(museum_);
  SceneData data;
  std::string error;
  ASSERT_TRUE(loadGltfScene(std::filesystem::path(EDELWEISS_ASSET_DIR) / "museum.gltf", {}, data, error)) << error;
  for (const auto [w, h] : {std::pair{1280, 720}, {960, 720}, {720, 720}, {405, 720}, {1680, 720}}) {
    SCOPED_TRACE(std::to_string(w) + "x" + std::to_string(h));
    const glm::mat4 viewProj = makeFrameInputs(*museum_, museum_->camera, w, h).viewProj;
    size_t models = 0, outside = 0;
    float reach = 0.0f;  // the largest |NDC x| or |NDC y| of any vertex
    for (const InstanceData& inst : data.instances) {
      const MeshGroupData& group = data.meshes[static_cast<size_t>(inst.mesh)];
      if (group.roomShell) continue;
      ++models;
      const glm::mat4 toClip = viewProj * inst.world;
      for (const PrimitiveData& prim : group.primitives) {
        std::vector<glm::vec3> points;
        for (const Vertex& v : prim.view().vertices) points.push_back(v.position);
        for (size_t k = 0; k < prim.ewmesh.keyCount(); ++k)
          for (size_t v = 0; v < prim.view().vertices.size(); ++v) points.push_back(prim.ewmesh.keyVertex(k, v).position);
        for (const glm::vec3& p : points) {
          const glm::vec4 c = toClip * glm::vec4(p, 1.0f);
          const float r = c.w > 0.0f ? std::max(std::abs(c.x), std::abs(c.y)) / c.w : 1e9f;
          reach = std::max(reach, r);
          outside += r > 1.0f;
        }
      }
    }
    EXPECT_EQ(models, 13u);  // the raptor, 4 statues, 6 pedestals, 2 dragons
    EXPECT_EQ(outside, 0u) << "reach " << reach;
  }
}

// One render of a stop's showcase moment with `effect` set to `on` on top of the stop's switches.
struct Shot {
  std::vector<float> albedo, normal, specular, depth, hdr;  // RGBA, rows bottom-up
  Image8 ldr;
};

class MuseumEffects : public TourGolden {
protected:
  static constexpr int W = 320, H = 180;
  Shot shoot(const std::string& stop, const char* effect, bool on) {
    const TourPath path(tour_);
    const TourStop* s = tour_.find(stop);
    EXPECT_TRUE(s) << stop;
    const double t = path.showcase(s ? static_cast<size_t>(s - tour_.stops.data()) : 0);
    const TourPose pose = path.at(t);
    renderer_.effects = withSwitches(Effects{}, pose.switches);
    setEffect(renderer_.effects, effect, on);
    const Camera camera = museum_->tourCamera(pose.eye, pose.look);
    const TexId ldr = renderer_.render(*museum_, camera, W, H, nullptr, t);
    RenderGraph& g = renderer_.graph;
    return {g.readRGBA(g.find("GBuffer.Albedo")), g.readRGBA(g.find("GBuffer.Normal")), g.readRGBA(g.find("GBuffer.Specular")),
            g.readRGBA(g.find("GBuffer.Depth")),  g.readRGBA(g.find("Lighting.HDR")),   readbackLDR(g, ldr)};
  }
  // Pixels whose RGB differ by more than `by` in any channel.
  static int changed(const std::vector<float>& a, const std::vector<float>& b, float by) {
    int n = 0;
    for (size_t i = 0; i < a.size(); i += 4)
      n += std::abs(a[i] - b[i]) > by || std::abs(a[i + 1] - b[i + 1]) > by || std::abs(a[i + 2] - b[i + 2]) > by;
    return n;
  }
  Renderer renderer_{gl::Profiler::Mode::CpuSync};
};

constexpr int kPixels = 320 * 180;

TEST_F(MuseumEffects, NormalMappingChangesTheShadingNotTheGeometry) {
  ASSERT_TRUE(museum_);
  const Shot on = shoot("normal-mapping", "normal-map", true), off = shoot("normal-mapping", "normal-map", false);
  EXPECT_EQ(on.depth, off.depth);
  EXPECT_EQ(on.albedo, off.albedo);
  const int normals = changed(on.normal, off.normal, 0.05f), lit = changed(on.hdr, off.hdr, 0.02f);
  // Measured: 16,019 normals and 2,150 lit pixels of 57,600 (the statues' relief, the floor's joints).
  EXPECT_GT(normals, kPixels / 8);
  EXPECT_GT(lit, 1000);
}

TEST_F(MuseumEffects, SpecularMappingChangesOnlyTheSpecularChannel) {
  ASSERT_TRUE(museum_);
  const Shot on = shoot("specular", "specular-map", true), off = shoot("specular", "specular-map", false);
  EXPECT_EQ(on.depth, off.depth);
  EXPECT_EQ(on.albedo, off.albedo);
  EXPECT_EQ(on.normal, off.normal);
  const int spec = changed(on.specular, off.specular, 0.01f);
  EXPECT_GT(spec, kPixels / 2) << "every material of the museum has a specular map";
}

TEST_F(MuseumEffects, ParallaxShiftsTheMapsNotTheDepth) {
  ASSERT_TRUE(museum_);
  for (const auto& [stop, effect] : {std::pair{"parallax", "parallax"}, std::pair{"pom", "pom"}}) {
    const Shot on = shoot(stop, effect, true), off = shoot(stop, effect, false);
    EXPECT_EQ(on.depth, off.depth) << stop;
    const int albedo = changed(on.albedo, off.albedo, 0.02f);
    // Measured: 2,503 (offset parallax against none) and 951 (occlusion against offset).
    EXPECT_GT(albedo, std::string(effect) == "pom" ? 400 : 1000) << stop;
  }
}

// Anisotropic filtering keeps the detail that trilinear filtering blurs where the floor recedes:
// the albedo's change from one row to the next, over the farther half of the drawn pixels (by
// window depth), is larger with it.
TEST_F(MuseumEffects, AnisotropicFilteringSharpensTheFarFloor) {
  ASSERT_TRUE(museum_);
  const Shot on = shoot("aniso", "aniso", true), off = shoot("aniso", "aniso", false);
  EXPECT_EQ(on.depth, off.depth);
  std::vector<float> d;
  for (size_t i = 0; i < on.depth.size(); i += 4)
    if (on.depth[i] < 1.0f) d.push_back(on.depth[i]);
  ASSERT_FALSE(d.empty());
  std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
  const float median = d[d.size() / 2];
  const auto detail = [&](const std::vector<float>& albedo, bool far) {
    double sum = 0;
    int n = 0;
    for (int y = 0; y + 1 < H; ++y)
      for (int x = 0; x < W; ++x) {
        const size_t i = (static_cast<size_t>(y) * W + x) * 4, j = i + W * 4;
        if (on.depth[i] >= 1.0f || on.depth[j] >= 1.0f || (on.depth[i] > median) != far) continue;
        for (int c = 0; c < 3; ++c) sum += std::abs(albedo[i + c] - albedo[j + c]);
        ++n;
      }
    return sum / std::max(n, 1);
  };
  const double farOn = detail(on.albedo, true), farOff = detail(off.albedo, true);
  const double nearOn = detail(on.albedo, false), nearOff = detail(off.albedo, false);
  // Measured: far 0.0659 with, 0.0409 without; near 0.0420 and 0.0331.
  EXPECT_GT(farOn, 1.3 * farOff);
  EXPECT_GT(farOn / farOff, nearOn / nearOff) << "the far floor gains more than the near";
}

TEST_F(MuseumEffects, ShadowsOnlyDarken) {
  ASSERT_TRUE(museum_);
  const Shot on = shoot("shadows", "shadows", true), off = shoot("shadows", "shadows", false);
  EXPECT_EQ(on.depth, off.depth);
  int darker = 0, lighter = 0;
  for (size_t i = 0; i < on.hdr.size(); i += 4)
    for (int c = 0; c < 3; ++c) {
      darker += on.hdr[i + c] > off.hdr[i + c] * (1.0f + 1e-5f) + 1e-6f;  // more light in shadow
      lighter += on.hdr[i + c] < off.hdr[i + c] * 0.8f && c == 0;
    }
  EXPECT_EQ(darker, 0) << "a channel brighter with the shadows on";
  EXPECT_GT(lighter, 2000) << "pixels more than 20% darker in shadow (measured 5,036)";
}

TEST_F(MuseumEffects, BloomOnlyAddsLight) {
  ASSERT_TRUE(museum_);
  const Shot on = shoot("bloom", "bloom", true), off = shoot("bloom", "bloom", false);
  EXPECT_EQ(on.hdr, off.hdr);
  int darker = 0, brighter8 = 0;
  for (size_t i = 0; i < on.ldr.rgba.size(); i += 4)
    for (int c = 0; c < 3; ++c) {
      darker += on.ldr.rgba[i + c] + 1 < off.ldr.rgba[i + c];
      brighter8 += c == 0 && on.ldr.rgba[i + c] > off.ldr.rgba[i + c] + 8;
    }
  EXPECT_EQ(darker, 0) << "a channel more than a level darker with bloom";
  EXPECT_GT(brighter8, 300) << "pixels more than 8 levels brighter (measured 723)";
}

}  // namespace
}  // namespace ew
