// Instancing, culling, keyframe animation and the cached static shadow casters, each against the
// plain way of doing the same thing: one draw per item, nothing culled, a static mesh of the
// CPU's pose, every caster redrawn. The results must be the same bytes.
#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>

#include "gl_test.hpp"
#include "renderer.hpp"

namespace ew {
namespace {

constexpr int W = 160, H = 90;

// The test room plus an animated sphere at (2, 1.2, 1.5): keys at 0, 1 and 2 s, the middle one
// stretched 1.6 times along x, the last the rest pose again.
Scene animatedScene() {
  Scene s = makeTestScene();
  MeshData sphere = makeSphere(0.5f, 24, 12);
  std::vector<Keyframe> keys(3);
  for (int k = 0; k < 3; ++k) {
    keys[static_cast<size_t>(k)].time = static_cast<float>(k);
    const float sx = k == 1 ? 1.6f : 1.0f;
    for (const Vertex& v : sphere.vertices) {
      const glm::vec3 n = glm::normalize(v.normal / glm::vec3(sx, 1, 1));  // the inverse transpose of the stretch
      const glm::vec3 t = glm::normalize(glm::vec3(v.tangent) * glm::vec3(sx, 1, 1));
      keys[static_cast<size_t>(k)].vertices.push_back({v.position * glm::vec3(sx, 1, 1), n, t});
    }
  }
  BoundingSphere bounds{{0, 0, 0}, 0.8f};
  s.meshes.push_back(std::make_unique<GpuMesh>(sphere, "Mesh.Animated", true, bounds, Aabb{{-0.8f, -0.5f, -0.5f}, {0.8f, 0.5f, 0.5f}}));
  s.animated.push_back({s.meshes.back().get(), KeyframeTrack(std::move(keys)), {}});
  s.items.push_back({s.meshes.back().get(), glm::translate(glm::mat4(1.0f), glm::vec3(2, 1.2f, 1.5f)), s.materials[2].get()});
  return s;
}

std::vector<float> gbuffer(Renderer& r, const char* name) { return r.graph.readRGBA(r.graph.find(name)); }

class SceneFeatures : public test::GlTest {};

// The test room's 8 items share 4 (mesh, material) pairs: the room, the plaster cubes (plinth,
// two blocks, pillar), the gold sphere, the bronze spheres. Drawn as 4 instanced calls, the
// G-buffer is the one 8 separate calls make (each item given a material of its own).
TEST_F(SceneFeatures, InstancedDrawsEqualOneDrawPerItem) {
  Scene instanced = makeTestScene();
  Renderer a(gl::Profiler::Mode::CpuSync), b(gl::Profiler::Mode::CpuSync);
  a.render(instanced, instanced.camera, W, H, nullptr);
  EXPECT_EQ(a.gbuffer.stats().drawCalls, 4u);
  EXPECT_EQ(a.gbuffer.stats().drawn, 8u);
  Scene separate = makeTestScene();
  for (DrawItem& item : separate.items) {
    separate.materials.push_back(std::make_unique<Material>(*item.material));
    item.material = separate.materials.back().get();
  }
  b.render(separate, separate.camera, W, H, nullptr);
  EXPECT_EQ(b.gbuffer.stats().drawCalls, 8u);
  for (const char* name : {"GBuffer.Albedo", "GBuffer.Normal", "GBuffer.Specular", "GBuffer.Depth", "Shadow.Depth", "Tonemap.LDR"})
    EXPECT_EQ(gbuffer(a, name), gbuffer(b, name)) << name;
}

// Culling leaves out what the camera cannot see, and nothing it can: for views that see all,
// some or almost none of the room's contents the frame is the unculled one, byte for byte.
TEST_F(SceneFeatures, CullingChangesNoPixel) {
  Scene scene = makeTestScene();
  Renderer on(gl::Profiler::Mode::CpuSync), off(gl::Profiler::Mode::CpuSync);
  off.effects.culling = false;
  struct View {
    glm::vec3 eye, target;
    size_t minCulled;
  };
  size_t culledSomewhere = 0;
  for (const View v : {View{scene.camera.position, scene.camera.target, 0}, View{{-1, 2.5f, 4}, {-10, 1.2f, -0.5f}, 3},
                       View{{9, 1.5f, 6}, {10, 1.5f, 7}, 6}}) {
    Camera cam = scene.camera;
    cam.position = v.eye, cam.target = v.target;
    on.render(scene, cam, W, H, nullptr);
    off.render(scene, cam, W, H, nullptr);
    const GBufferStats& s = on.gbuffer.stats();
    EXPECT_EQ(s.drawn + s.culled, scene.items.size());
    EXPECT_GE(s.culled, v.minCulled) << "looking from " << v.eye.x << "," << v.eye.y << "," << v.eye.z;
    EXPECT_EQ(off.gbuffer.stats().culled, 0u);
    culledSomewhere += s.culled;
    EXPECT_EQ(gbuffer(on, "Tonemap.LDR"), gbuffer(off, "Tonemap.LDR"));
    EXPECT_EQ(gbuffer(on, "GBuffer.Depth"), gbuffer(off, "GBuffer.Depth"));
  }
  EXPECT_GT(culledSomewhere, 0u);
}

// The animated mesh at 0.5 s is the static mesh of the CPU's pose at 0.5 s, in the G-buffer and
// in the shadow map; the SSE blend and the scalar one draw the same frame.
TEST_F(SceneFeatures, AnimatedMeshIsTheCpuPose) {
  Scene animated = animatedScene();
  Renderer a(gl::Profiler::Mode::CpuSync), b(gl::Profiler::Mode::CpuSync);
  a.render(animated, animated.camera, W, H, nullptr, 0.5);
  Scene posed = makeTestScene();
  std::vector<KeyVertex> pose(animated.animated[0].track.vertexCount());
  animated.animated[0].track.evaluateScalar(0.5, pose);
  MeshData m = makeSphere(0.5f, 24, 12);
  for (size_t i = 0; i < pose.size(); ++i) {
    m.vertices[i].position = pose[i].position;
    m.vertices[i].normal = pose[i].normal;
    m.vertices[i].tangent = glm::vec4(pose[i].tangent, m.vertices[i].tangent.w);
  }
  posed.meshes.push_back(std::make_unique<GpuMesh>(m, "Mesh.Posed"));
  posed.items.push_back({posed.meshes.back().get(), animated.items.back().model, posed.materials[2].get()});
  b.render(posed, posed.camera, W, H, nullptr);
  for (const char* name : {"GBuffer.Normal", "GBuffer.Depth", "Shadow.Depth"}) EXPECT_EQ(gbuffer(a, name), gbuffer(b, name)) << name;
  // It moves: at 1 s the stretched pose covers other pixels than at 0 s.
  const auto at0 = (a.render(animated, animated.camera, W, H, nullptr, 0.0), gbuffer(a, "GBuffer.Depth"));
  const auto at1 = (a.render(animated, animated.camera, W, H, nullptr, 1.0), gbuffer(a, "GBuffer.Depth"));
  size_t moved = 0;
  for (size_t i = 0; i < at0.size(); ++i) moved += at0[i] != at1[i];
  EXPECT_GT(moved, 50u);
  // Switched off, the mesh holds its first pose whatever the time.
  a.effects.animation = false;
  a.render(animated, animated.camera, W, H, nullptr, 1.0);
  EXPECT_EQ(gbuffer(a, "GBuffer.Depth"), at0);
}

// The static casters are drawn once into Shadow.Static; each frame copies them and draws the
// animated caster on top. That must be the map a full redraw makes, frame after frame, and the
// static part is redrawn exactly when the light or a static caster changes.
TEST_F(SceneFeatures, CachedStaticShadowsEqualAFullRedraw) {
  Scene scene = animatedScene();
  Renderer cached(gl::Profiler::Mode::CpuSync), full(gl::Profiler::Mode::CpuSync);
  full.shadow.settings.cacheStatic = false;
  const bool redrawn[] = {true, false, false, true, false};
  for (int frame = 0; frame < 5; ++frame) {
    if (frame == 3) {  // the plinth moves a little: the light's frustum stays, the casters do not
      const glm::mat4 before = makeFrameInputs(scene, scene.camera, W, H).lightView.viewProj;
      scene.items[1].model = glm::translate(scene.items[1].model, glm::vec3(0.1f, 0, 0));
      ASSERT_EQ(makeFrameInputs(scene, scene.camera, W, H).lightView.viewProj, before);
    }
    const double t = 0.37 * frame;
    cached.render(scene, scene.camera, W, H, nullptr, t);
    full.render(scene, scene.camera, W, H, nullptr, t);
    EXPECT_EQ(cached.shadow.stats().staticRedrawn, redrawn[frame]) << "frame " << frame;
    EXPECT_EQ(cached.shadow.stats().animatedCasters, 1u);
    EXPECT_EQ(gbuffer(cached, "Shadow.Depth"), gbuffer(full, "Shadow.Depth")) << "frame " << frame;
  }
  scene.light.position.x += 0.1f;  // the light moves: everything is redrawn
  cached.render(scene, scene.camera, W, H, nullptr, 2.0);
  EXPECT_TRUE(cached.shadow.stats().staticRedrawn);
}

// Items go nearest first by the far side of their bounding sphere (distance to the centre plus
// the radius), worked out here by hand: a cube of half-size 0.5 has radius sqrt(3)/2 scaled.
TEST_F(SceneFeatures, NearestFirstOrdersByTheFarSideOfTheBounds) {
  const GpuMesh cube(makeBox(glm::vec3(0.5f)), "Mesh.Cube");
  const auto at = [&](glm::vec3 p, float scale) {
    return DrawItem{&cube, glm::scale(glm::translate(glm::mat4(1.0f), p), glm::vec3(scale)), nullptr};
  };
  const float r = std::sqrt(3.0f) / 2.0f;
  // Far sides from the origin: 3 + r, 2 + 4 r (nearer centre, but bigger), sqrt(17) + r / 2, then
  // a shell around the eye, 5 + 20 r; and 3 + r again after the first, which must keep its place.
  const std::vector<DrawItem> items{at({0, 0, 5}, 20), at({0, 0, -2}, 4), at({1, 0, -4}, 0.5f), at({0, 0, -3}, 1),
                                    at({0, 3, 0}, 1)};
  const float expected[] = {3 + r, 3 + r, std::sqrt(17.0f) + r / 2, 2 + 4 * r, 5 + 20 * r};
  const size_t order[] = {3, 4, 2, 1, 0};
  const std::vector<DrawItem> sorted = nearestFirst(items, glm::vec3(0));
  ASSERT_EQ(sorted.size(), items.size());
  for (size_t i = 0; i < sorted.size(); ++i) {
    EXPECT_EQ(sorted[i].model, items[order[i]].model) << "place " << i;
    const BoundingSphere b = worldBounds(sorted[i]);
    EXPECT_TRUE(test::near(glm::length(b.center) + b.radius, expected[i], 1e-5f)) << "place " << i;
  }
}

// The geometry pass draws in that order: two squares facing the camera in one plane, so at every
// pixel both have the same depth and (depth test LESS) the first drawn keeps it. Listed large
// first, the small one is drawn first because its far side is nearer.
TEST_F(SceneFeatures, GeometryPassDrawsNearestFirst) {
  Scene s = makeTestScene();
  s.items.clear();
  s.meshes.push_back(std::make_unique<GpuMesh>(makeBox({2.0f, 2.0f, 0.05f}), "Mesh.Large"));
  s.meshes.push_back(std::make_unique<GpuMesh>(makeBox({0.5f, 0.5f, 0.05f}), "Mesh.Small"));
  for (glm::vec3 albedo : {glm::vec3(1, 0, 0), glm::vec3(0, 0, 1)}) {
    s.materials.push_back(std::make_unique<Material>());
    s.materials.back()->albedo = albedo;
  }
  const size_t n = s.meshes.size(), m = s.materials.size();
  const glm::mat4 place = glm::translate(glm::mat4(1.0f), glm::vec3(0, 0, -3));
  s.items.push_back({s.meshes[n - 2].get(), place, s.materials[m - 2].get()});
  s.items.push_back({s.meshes[n - 1].get(), place, s.materials[m - 1].get()});
  s.camera.position = glm::vec3(0);
  s.camera.target = glm::vec3(0, 0, -1);
  Renderer r(gl::Profiler::Mode::CpuSync);
  r.render(s, s.camera, W, H, nullptr);
  const std::vector<float> albedo = gbuffer(r, "GBuffer.Albedo"), depth = gbuffer(r, "GBuffer.Depth");
  const auto at = [](int x, int y) { return static_cast<size_t>(y) * W + static_cast<size_t>(x); };
  ASSERT_EQ(depth.size(), at(0, H));  // one value per pixel
  EXPECT_LT(depth[at(W / 2, H / 2)], 1.0f);
  EXPECT_EQ(depth[at(W / 2, H / 2)], depth[at(W / 2 + 30, H / 2)]) << "one plane, one depth";
  EXPECT_EQ(albedo[4 * at(W / 2, H / 2) + 2], 1.0f) << "the small square, drawn first";
  EXPECT_EQ(albedo[4 * at(W / 2, H / 2)], 0.0f);
  EXPECT_EQ(albedo[4 * at(W / 2 + 30, H / 2)], 1.0f) << "the large one around it";
}

// Effects switched off do what they say: no shadow pass and no bloom pass run, and the frame
// differs from the full one.
TEST_F(SceneFeatures, ShadowsAndBloomSwitchOff) {
  Scene scene = makeTestScene();
  Renderer r(gl::Profiler::Mode::CpuSync);
  r.render(scene, scene.camera, W, H, nullptr);
  const auto full = gbuffer(r, "Tonemap.LDR");
  r.effects.shadows = false;
  r.effects.bloom = false;
  r.graph.profiler().reset();
  r.render(scene, scene.camera, W, H, nullptr);
  EXPECT_EQ(r.graph.profiler().passes(), (std::vector<std::string>{"GBuffer", "Lighting", "Tonemap"}));
  EXPECT_NE(gbuffer(r, "Tonemap.LDR"), full);
}

// The room's maps get 16x anisotropic filtering where the driver has it (llvmpipe: 16), none
// with the switch off; read back from the sampler GL holds, after a frame.
TEST_F(SceneFeatures, AnisotropicFilteringIsSixteenTimesOrTheDriversMost) {
  GLfloat most = 1.0f;
  glGetFloatv(GL_MAX_TEXTURE_MAX_ANISOTROPY, &most);
  ASSERT_GT(most, 1.0f) << "GL 4.6 / ARB_texture_filter_anisotropic expected";
  Scene scene = makeTestScene();
  Renderer r(gl::Profiler::Mode::CpuSync);
  r.render(scene, scene.camera, W, H, nullptr);
  EXPECT_EQ(r.gbuffer.anisotropy(), std::min(16.0f, most));
  r.effects.anisotropic = false;
  r.render(scene, scene.camera, W, H, nullptr);
  EXPECT_EQ(r.gbuffer.anisotropy(), 1.0f);
}

TEST(Effects, NamesRoundTrip) {
  Effects e;
  for (const char* n : kEffectNames) {
    ASSERT_TRUE(setEffect(e, n, false)) << n;
    EXPECT_FALSE(effectEnabled(e, n)) << n;
    ASSERT_TRUE(setEffect(e, n, true)) << n;
    EXPECT_TRUE(effectEnabled(e, n)) << n;
  }
  EXPECT_FALSE(setEffect(e, "glow", true));
  setEffect(e, "pom", false);
  EXPECT_EQ(e.parallax, ParallaxMode::Offset) << "without occlusion mapping, the original's parallax remains";
  setEffect(e, "parallax", false);
  EXPECT_EQ(e.parallax, ParallaxMode::Off);
}

// Each name reaches its own switch and no other: turning one off from the defaults changes
// exactly the field the table below names (a name pointing at another effect's field still
// round-trips through effectEnabled, so NamesRoundTrip cannot tell).
TEST(Effects, EachNameSwitchesExactlyItsOwnEffect) {
  const auto fields = [](const Effects& e) {
    return std::vector<int>{e.normalMapping, e.specularMapping, static_cast<int>(e.parallax), e.anisotropic,
                            e.culling,       e.animation,       e.bloom,                      e.shadows};
  };
  const struct { const char* name; size_t field; int off; } table[] = {
      {"normal-map", 0, 0}, {"specular-map", 1, 0}, {"parallax", 2, static_cast<int>(ParallaxMode::Off)},
      {"pom", 2, static_cast<int>(ParallaxMode::Offset)}, {"aniso", 3, 0}, {"culling", 4, 0},
      {"animation", 5, 0}, {"bloom", 6, 0}, {"shadows", 7, 0}};
  ASSERT_EQ(std::size(table), std::size(kEffectNames));
  for (const auto& row : table) {
    Effects e;
    ASSERT_TRUE(setEffect(e, row.name, false)) << row.name;
    std::vector<int> expected = fields(Effects{});
    expected[row.field] = row.off;
    EXPECT_EQ(fields(e), expected) << row.name;
  }
  // Both parallax switches off, in either order, leave no parallax: "pom" off must not bring the
  // offset mapping back once "parallax" is off (--disable parallax --disable pom).
  Effects e;
  setEffect(e, "parallax", false);
  setEffect(e, "pom", false);
  EXPECT_EQ(e.parallax, ParallaxMode::Off);
  // "parallax" on keeps the offset mapping when "pom" is off, and brings occlusion back from none.
  setEffect(e, "parallax", true);
  EXPECT_EQ(e.parallax, ParallaxMode::Occlusion);
  setEffect(e, "pom", false);
  setEffect(e, "parallax", true);
  EXPECT_EQ(e.parallax, ParallaxMode::Offset);
}

}  // namespace
}  // namespace ew
