// The GL layer: owning handles for GL objects, labels, debug groups and the KHR_debug callback.
// Every object is created with a label, so RenderDoc, apitrace and the debug log name it the same
// way the render graph does.
#pragma once
#include <epoxy/gl.h>

#include <string>
#include <string_view>
#include <utility>

namespace ew::gl {

// Owns one GL object name; Deleter frees it. Move-only, like the object it stands for.
template <void (*Deleter)(GLuint)>
class Handle {
public:
  Handle() = default;
  explicit Handle(GLuint id) : id_(id) {}
  ~Handle() { reset(); }
  Handle(Handle&& o) noexcept : id_(std::exchange(o.id_, 0)) {}
  Handle& operator=(Handle&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = std::exchange(o.id_, 0);
    }
    return *this;
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;

  GLuint id() const { return id_; }
  explicit operator bool() const { return id_ != 0; }
  void reset() {
    if (id_) Deleter(id_);
    id_ = 0;
  }

private:
  GLuint id_ = 0;
};

namespace detail {
void deleteBuffer(GLuint id);
void deleteTexture(GLuint id);
void deleteFramebuffer(GLuint id);
void deleteVertexArray(GLuint id);
void deleteSampler(GLuint id);
void deleteQuery(GLuint id);
void deleteProgram(GLuint id);
void deleteShader(GLuint id);
}  // namespace detail

using Buffer = Handle<detail::deleteBuffer>;
using Texture = Handle<detail::deleteTexture>;
using Framebuffer = Handle<detail::deleteFramebuffer>;
using VertexArray = Handle<detail::deleteVertexArray>;
using Sampler = Handle<detail::deleteSampler>;
using Query = Handle<detail::deleteQuery>;
using Program = Handle<detail::deleteProgram>;
using Shader = Handle<detail::deleteShader>;

Buffer createBuffer(std::string_view label);
Texture createTexture(GLenum target, std::string_view label);
Framebuffer createFramebuffer(std::string_view label);
VertexArray createVertexArray(std::string_view label);
Sampler createSampler(std::string_view label);
Query createQuery(GLenum target, std::string_view label);

void label(GLenum identifier, GLuint id, std::string_view name);

// "0x8cd6": how GL and EGL enums and error codes are written in their specifications.
std::string hex(unsigned value);

// glPushDebugGroup / glPopDebugGroup for one scope.
class DebugGroup {
public:
  explicit DebugGroup(std::string_view name);
  ~DebugGroup();
  DebugGroup(const DebugGroup&) = delete;
  DebugGroup& operator=(const DebugGroup&) = delete;
};

// Installs the KHR_debug callback: every message goes to stderr (a repeated one at most a few
// times); errors are also counted so a test can fail on any of them.
void installDebugCallback();
int debugErrorCount();
void resetDebugErrorCount();
// Logs and counts glGetError() results too, for the rare error a driver reports only there.
int drainErrors(std::string_view where);

}  // namespace ew::gl
