// The tour as a regression test: one frame of each stop of the museum tour at 320x180, at the
// moment the stop shows its effect (TourPath::showcase), against tests/golden/tour/<stop>.png
// with golden.hpp's tolerance. Only where the build baked the museum.
// Regenerate: EDELWEISS_UPDATE_GOLDEN=1 build/release/tests/gl_tests --gtest_filter='TourGolden.*'
#include "gl_test.hpp"
#include "golden.hpp"
#include "gltf_scene.hpp"
#include "renderer.hpp"
#include "tour.hpp"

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
    Camera camera = museum_->camera;
    camera.position = pose.eye;
    camera.target = pose.look;
    const TexId ldr = renderer.render(*museum_, camera, 320, 180, nullptr, t);
    ASSERT_TRUE(ldr.valid());
    test::expectMatchesGolden(readbackLDR(renderer.graph, ldr), "tour/" + tour_.stops[k].name);
  }
}

}  // namespace
}  // namespace ew
