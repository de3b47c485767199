// Context creation options.
#include "gl/context.hpp"
#include "gl/gl.hpp"

#include <gtest/gtest.h>

namespace ew {
namespace {

// ContextOptions::debug is honoured: a debug context with a synchronous callback that counts
// errors, or a plain one with neither.
TEST(Context, DebugOptionIsHonoured) {
  for (const bool debug : {false, true}) {
    gl::ContextOptions o;
    o.headless = true;
    o.debug = debug;
    auto c = gl::Context::create(o);
    EXPECT_EQ(c->debug(), debug);
    EXPECT_EQ(glIsEnabled(GL_DEBUG_OUTPUT_SYNCHRONOUS) == GL_TRUE, debug);
    gl::resetDebugErrorCount();
    glBindTexture(GL_TEXTURE_2D, 12345);  // not a texture name: GL_INVALID_OPERATION
    EXPECT_EQ(gl::debugErrorCount(), debug ? 1 : 0) << "the callback counts errors in a debug context only";
    gl::drainErrors("the deliberate error");
    gl::resetDebugErrorCount();
  }
}

}  // namespace
}  // namespace ew
