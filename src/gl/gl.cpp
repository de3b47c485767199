#include "gl/gl.hpp"

#include <atomic>
#include <cstdio>
#include <map>
#include <mutex>

namespace ew::gl {
namespace detail {
void deleteBuffer(GLuint id) { glDeleteBuffers(1, &id); }
void deleteTexture(GLuint id) { glDeleteTextures(1, &id); }
void deleteFramebuffer(GLuint id) { glDeleteFramebuffers(1, &id); }
void deleteVertexArray(GLuint id) { glDeleteVertexArrays(1, &id); }
void deleteSampler(GLuint id) { glDeleteSamplers(1, &id); }
void deleteQuery(GLuint id) { glDeleteQueries(1, &id); }
void deleteProgram(GLuint id) { glDeleteProgram(id); }
void deleteShader(GLuint id) { glDeleteShader(id); }
}  // namespace detail

void label(GLenum identifier, GLuint id, std::string_view name) {
  glObjectLabel(identifier, id, static_cast<GLsizei>(name.size()), name.data());
}

std::string hex(unsigned value) {
  char text[16];
  std::snprintf(text, sizeof text, "0x%04x", value);
  return text;
}

Buffer createBuffer(std::string_view name) {
  GLuint id = 0;
  glCreateBuffers(1, &id);
  label(GL_BUFFER, id, name);
  return Buffer(id);
}

Texture createTexture(GLenum target, std::string_view name) {
  GLuint id = 0;
  glCreateTextures(target, 1, &id);
  label(GL_TEXTURE, id, name);
  return Texture(id);
}

Framebuffer createFramebuffer(std::string_view name) {
  GLuint id = 0;
  glCreateFramebuffers(1, &id);
  label(GL_FRAMEBUFFER, id, name);
  return Framebuffer(id);
}

VertexArray createVertexArray(std::string_view name) {
  GLuint id = 0;
  glCreateVertexArrays(1, &id);
  label(GL_VERTEX_ARRAY, id, name);
  return VertexArray(id);
}

Sampler createSampler(std::string_view name) {
  GLuint id = 0;
  glCreateSamplers(1, &id);
  label(GL_SAMPLER, id, name);
  return Sampler(id);
}

Query createQuery(GLenum target, std::string_view name) {
  GLuint id = 0;
  glCreateQueries(target, 1, &id);
  label(GL_QUERY, id, name);
  return Query(id);
}

DebugGroup::DebugGroup(std::string_view name) {
  glPushDebugGroup(GL_DEBUG_SOURCE_APPLICATION, 0, static_cast<GLsizei>(name.size()), name.data());
}
DebugGroup::~DebugGroup() { glPopDebugGroup(); }

namespace {
std::atomic<int> g_errors{0};
std::mutex g_mutex;
std::map<GLuint, int> g_seen;  // message id -> times logged
constexpr int kMaxRepeats = 3;

const char* typeName(GLenum type) {
  switch (type) {
    case GL_DEBUG_TYPE_ERROR: return "error";
    case GL_DEBUG_TYPE_DEPRECATED_BEHAVIOR: return "deprecated";
    case GL_DEBUG_TYPE_UNDEFINED_BEHAVIOR: return "undefined behaviour";
    case GL_DEBUG_TYPE_PORTABILITY: return "portability";
    case GL_DEBUG_TYPE_PERFORMANCE: return "performance";
    case GL_DEBUG_TYPE_MARKER: return "marker";
    default: return "other";
  }
}

const char* severityName(GLenum severity) {
  switch (severity) {
    case GL_DEBUG_SEVERITY_HIGH: return "high";
    case GL_DEBUG_SEVERITY_MEDIUM: return "medium";
    case GL_DEBUG_SEVERITY_LOW: return "low";
    default: return "note";
  }
}

void GLAPIENTRY onDebugMessage(GLenum, GLenum type, GLuint id, GLenum severity, GLsizei length,
                               const GLchar* message, const void*) {
  if (type == GL_DEBUG_TYPE_ERROR) ++g_errors;
  std::lock_guard lock(g_mutex);
  int& n = g_seen[id];
  if (++n > kMaxRepeats && type != GL_DEBUG_TYPE_ERROR) return;
  std::fprintf(stderr, "GL %s (%s, id %u): %.*s\n", typeName(type), severityName(severity), id,
               static_cast<int>(length), message);
}
}  // namespace

void installDebugCallback() {
  glEnable(GL_DEBUG_OUTPUT);
  glEnable(GL_DEBUG_OUTPUT_SYNCHRONOUS);  // so a breakpoint in the callback shows the call
  glDebugMessageCallback(onDebugMessage, nullptr);
  glDebugMessageControl(GL_DONT_CARE, GL_DONT_CARE, GL_DONT_CARE, 0, nullptr, GL_TRUE);
  // Our own push/pop group markers are structure, not news.
  glDebugMessageControl(GL_DONT_CARE, GL_DEBUG_TYPE_PUSH_GROUP, GL_DONT_CARE, 0, nullptr, GL_FALSE);
  glDebugMessageControl(GL_DONT_CARE, GL_DEBUG_TYPE_POP_GROUP, GL_DONT_CARE, 0, nullptr, GL_FALSE);
}

int debugErrorCount() { return g_errors.load(); }
void resetDebugErrorCount() { g_errors = 0; }

int drainErrors(std::string_view where) {
  int n = 0;
  for (GLenum e; (e = glGetError()) != GL_NO_ERROR && n < 16; ++n)
    std::fprintf(stderr, "GL error 0x%04x at %.*s\n", e, static_cast<int>(where.size()), where.data());
  g_errors += n;
  return n;
}

}  // namespace ew::gl
