// A headless GL 4.5 context for one test process, and the rule that no test may leave a
// KHR_debug error behind.
#pragma once
#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include <memory>

#include "gl/context.hpp"
#include "gl/gl.hpp"
#include "scene.hpp"
#include "shading.hpp"

namespace ew::test {

class GlTest : public ::testing::Test {
protected:
  static void SetUpTestSuite() {
    if (!context_) {
      gl::ContextOptions o;
      o.headless = true;
      context_ = gl::Context::create(o);
    }
  }
  static void TearDownTestSuite() { context_.reset(); }
  void SetUp() override { gl::resetDebugErrorCount(); }
  void TearDown() override {
    gl::drainErrors("end of test");
    EXPECT_EQ(gl::debugErrorCount(), 0) << "the test left GL errors (logged above)";
  }
  static inline std::unique_ptr<gl::Context> context_;
};

// The frame the pass tests light a synthetic G-buffer with: a camera above and in front of the
// origin, one point light at (1, 4, 1), and the shadow frustum fitted to a 20 x 6 x 14 m room.
inline FrameInputs syntheticFrame(int width, int height) {
  FrameInputs frame;
  frame.width = width;
  frame.height = height;
  frame.cameraPos = {0.5f, 2.0f, 6.0f};
  frame.view = glm::lookAt(frame.cameraPos, glm::vec3(0, 0.5f, 0), glm::vec3(0, 1, 0));
  frame.proj = glm::perspective(glm::radians(60.0f), float(width) / float(height), 0.1f, 50.0f);
  frame.viewProj = frame.proj * frame.view;
  frame.invViewProj = glm::inverse(frame.viewProj);
  frame.light = {{1.0f, 4.0f, 1.0f}, {1.0f, 0.9f, 0.7f}, 5.0f, {1.0f, 0.09f, 0.032f}};
  frame.ambient = {0.05f, 0.06f, 0.07f};
  frame.lightView = fitShadowFrustum(frame.light, {}, {{-10, 0, -7}, {10, 6, 7}});
  return frame;
}

// Relative closeness with an absolute floor for values near zero.
inline ::testing::AssertionResult near(float actual, float expected, float rel, float abs = 1e-5f) {
  const float tol = std::max(abs, rel * std::abs(expected));
  if (std::abs(actual - expected) <= tol) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << actual << " vs expected " << expected << " (tolerance " << tol << ")";
}

}  // namespace ew::test
