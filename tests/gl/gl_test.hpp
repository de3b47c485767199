// A headless GL 4.5 context for one test process, and the rule that no test may leave a
// KHR_debug error behind.
#pragma once
#include <gtest/gtest.h>

#include <memory>

#include "gl/context.hpp"
#include "gl/gl.hpp"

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

// Relative closeness with an absolute floor for values near zero.
inline ::testing::AssertionResult near(float actual, float expected, float rel, float abs = 1e-5f) {
  const float tol = std::max(abs, rel * std::abs(expected));
  if (std::abs(actual - expected) <= tol) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << actual << " vs expected " << expected << " (tolerance " << tol << ")";
}

}  // namespace ew::test
