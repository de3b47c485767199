// The empty vertex array a core context needs to draw shaders/common/fullscreen.vert's triangle.
#pragma once
#include "gl/gl.hpp"

namespace ew {

class FullscreenTriangle {
public:
  explicit FullscreenTriangle(std::string_view label) : vao_(gl::createVertexArray(label)) {}
  void draw() const {
    glBindVertexArray(vao_.id());
    glDrawArrays(GL_TRIANGLES, 0, 3);
  }

private:
  gl::VertexArray vao_;
};

}  // namespace ew
