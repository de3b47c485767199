// Instancing, culling, keyframe animation and the cached static shadow casters, each against the
// plain way of doing the same thing: one draw per item, nothing culled, a static mesh of the
// CPU's pose, every caster redrawn. The results must be the same bytes.
#include <glm/gtc/matrix_transform.hpp>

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

}  // namespace
}  // namespace ew
