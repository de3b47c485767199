// The geometry pass on meshes the loaders would refuse: a zero or a non-finite normal must not
// reach the G-buffer as a NaN (the shader falls back to the triangle's own normal).
#include <glm/gtc/matrix_transform.hpp>

#include <cmath>
#include <limits>

#include "gbuffer.hpp"
#include "gl_test.hpp"
#include "lighting.hpp"

namespace ew {
namespace {

class GBufferInput : public test::GlTest {};

TEST_F(GBufferInput, ZeroAndNonFiniteNormalsFallBackToTheFaceNormal) {
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  const int W = 32, H = 16;
  for (const glm::vec3 bad : {glm::vec3(0.0f), glm::vec3(nan, 0.0f, 1.0f), glm::vec3(0.0f, inf, 0.0f)}) {
    // A square facing the camera (+z), turned 30 degrees about y; every vertex brings `bad`.
    MeshData quad = makeBox({1.0f, 1.0f, 0.0f});
    quad.indices.resize(6 * 4 + 6);  // keep the +z face only (faces: +x, -x, +y, -y, +z, -z)
    quad.indices.erase(quad.indices.begin(), quad.indices.begin() + 24);
    for (Vertex& v : quad.vertices) v.normal = bad;
    const GpuMesh mesh(quad, "Test.BadNormals");
    const glm::mat4 model = glm::rotate(glm::mat4(1.0f), glm::radians(30.0f), glm::vec3(0, 1, 0));
    const Material plain;
    const DrawItem item{&mesh, model, &plain};

    RenderGraph graph(gl::Profiler::Mode::CpuSync);
    graph.setFrameSize(W, H);
    FrameInputs f;
    f.width = W, f.height = H;
    f.cameraPos = {0, 0, 4};
    f.view = glm::lookAt(f.cameraPos, glm::vec3(0), glm::vec3(0, 1, 0));
    f.proj = glm::perspective(glm::radians(50.0f), float(W) / H, 0.1f, 20.0f);
    f.viewProj = f.proj * f.view;
    f.invViewProj = glm::inverse(f.viewProj);
    f.light = {{1, 2, 3}, glm::vec3(1), 3.0f, {1, 0, 0}};
    f.lightView = fitShadowFrustum(f.light, {}, {{-2, -2, -2}, {2, 2, 2}});
    GBufferPass pass;
    const GBufferOut g = pass.add(graph, f, std::span(&item, 1));
    const auto normal = graph.readRGBA(g.normal), depth = graph.readRGBA(g.depth);
    const glm::vec3 face = glm::vec3(model * glm::vec4(0, 0, 1, 0));
    int covered = 0;
    for (int i = 0; i < W * H; ++i) {
      for (int c = 0; c < 3; ++c) ASSERT_TRUE(std::isfinite(normal[i * 4 + c])) << "texel " << i;
      if (depth[i] >= 1.0f) continue;
      ++covered;
      for (int c = 0; c < 3; ++c) ASSERT_NEAR(normal[i * 4 + c], face[c], 2e-3f) << "texel " << i << " with normal " << bad.x;
    }
    EXPECT_GT(covered, W * H / 10);

    const TexId shadow = graph.texture("Shadow.Depth", {GL_DEPTH_COMPONENT32F, SizeRule::Fixed, 4, 4});
    graph.upload(shadow, std::vector<float>(16, 1.0f));
    LightingPass lighting;
    for (float v : graph.readRGBA(lighting.add(graph, g, shadow, f))) ASSERT_TRUE(std::isfinite(v));
  }
}

}  // namespace
}  // namespace ew
