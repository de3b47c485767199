#include "gl/context.hpp"

#include <epoxy/egl.h>
#include <epoxy/gl.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <cstdlib>
#include <cstring>
#include <vector>

#include "gl/gl.hpp"

namespace ew::gl {

bool displayAvailable() {
  const char* x = std::getenv("DISPLAY");
  const char* w = std::getenv("WAYLAND_DISPLAY");
  return (x && *x) || (w && *w);
}

namespace {
bool hasExtension(const char* list, const char* name) {
  if (!list) return false;
  const size_t n = std::strlen(name);
  for (const char* p = list; (p = std::strstr(p, name)); p += n)
    if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
  return false;
}

// The first EGL device that is real hardware, if the client supports device enumeration.
EGLDisplay hardwareDeviceDisplay(const char* clientExts) {
  if (!hasExtension(clientExts, "EGL_EXT_device_enumeration") ||
      !hasExtension(clientExts, "EGL_EXT_platform_device"))
    return EGL_NO_DISPLAY;
  EGLDeviceEXT devices[16];
  EGLint count = 0;
  if (!eglQueryDevicesEXT(16, devices, &count)) return EGL_NO_DISPLAY;
  for (EGLint i = 0; i < count; ++i) {
    const char* exts = eglQueryDeviceStringEXT(devices[i], EGL_EXTENSIONS);
    if (hasExtension(exts, "EGL_MESA_device_software")) continue;
    EGLDisplay d = eglGetPlatformDisplayEXT(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr);
    if (d != EGL_NO_DISPLAY) return d;
  }
  return EGL_NO_DISPLAY;
}
}  // namespace

void Context::createEgl(bool preferDevice, bool debug) {
  // Only the EXT entry points: epoxy's core eglGetPlatformDisplay needs a display to exist first.
  const char* clientExts = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (!hasExtension(clientExts, "EGL_EXT_platform_base"))
    throw ContextError("EGL: the client lacks EGL_EXT_platform_base (install libegl-mesa0)");

  EGLDisplay display = preferDevice ? hardwareDeviceDisplay(clientExts) : EGL_NO_DISPLAY;
  platform_ = "EGL device";
  if (display == EGL_NO_DISPLAY) {
    if (!hasExtension(clientExts, "EGL_MESA_platform_surfaceless"))
      throw ContextError("EGL: no GPU device and no EGL_MESA_platform_surfaceless (install libegl-mesa0)");
    display = eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    platform_ = "EGL surfaceless";
  }
  EGLint major = 0, minor = 0;
  if (display == EGL_NO_DISPLAY || !eglInitialize(display, &major, &minor))
    throw ContextError("EGL: eglInitialize failed (error " + hex(static_cast<unsigned>(eglGetError())) + ")");
  eglDisplay_ = display;
  if (!eglBindAPI(EGL_OPENGL_API)) throw ContextError("EGL: desktop OpenGL is not supported");

  const EGLint configAttribs[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_SURFACE_TYPE, 0, EGL_NONE};
  EGLConfig config = nullptr;
  EGLint numConfigs = 0;
  const char* displayExts = eglQueryString(display, EGL_EXTENSIONS);
  if (!hasExtension(displayExts, "EGL_KHR_no_config_context") &&
      (!eglChooseConfig(display, configAttribs, &config, 1, &numConfigs) || numConfigs < 1))
    throw ContextError("EGL: no OpenGL config");
  if (!hasExtension(displayExts, "EGL_KHR_surfaceless_context"))
    throw ContextError("EGL: the display lacks EGL_KHR_surfaceless_context");

  const EGLint contextAttribs[] = {EGL_CONTEXT_MAJOR_VERSION, 4, EGL_CONTEXT_MINOR_VERSION, 5,
                                   EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                   EGL_CONTEXT_OPENGL_DEBUG, debug ? EGL_TRUE : EGL_FALSE, EGL_NONE};
  EGLContext ctx = eglCreateContext(display, config, EGL_NO_CONTEXT, contextAttribs);
  if (ctx == EGL_NO_CONTEXT) throw ContextError("EGL: no OpenGL 4.5 core context on this driver");
  eglContext_ = ctx;
  if (!eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, ctx))
    throw ContextError("EGL: eglMakeCurrent failed");
  platform_ += " (EGL " + std::to_string(major) + "." + std::to_string(minor) + ")";
}

bool Context::createWindow(const ContextOptions& o) {
  if (!glfwInit()) return false;
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 4);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 5);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  glfwWindowHint(GLFW_OPENGL_DEBUG_CONTEXT, o.debug ? GLFW_TRUE : GLFW_FALSE);
  glfwWindowHint(GLFW_DEPTH_BITS, 0);  // the frame has its own depth buffer; the window only shows it
  window_ = glfwCreateWindow(o.width, o.height, o.title.c_str(), nullptr, nullptr);
  if (!window_) {
    glfwTerminate();
    throw ContextError("GLFW: no window with an OpenGL 4.5 core context");
  }
  // Before ImGui's GLFW backend is set up (src/ui.cpp), which calls the callback it finds.
  glfwSetWindowUserPointer(window_, this);
  glfwSetKeyCallback(window_, [](GLFWwindow* w, int key, int, int action, int mods) {
    auto* c = static_cast<Context*>(glfwGetWindowUserPointer(w));
    if (action != GLFW_PRESS || key < 0 || static_cast<size_t>(key) >= c->presses_.size()) return;
    ++c->presses_[static_cast<size_t>(key)];
    c->mods_[static_cast<size_t>(key)] = mods;
  });
  glfwMakeContextCurrent(window_);
  glfwSwapInterval(1);
  platform_ = "GLFW window";
  return true;
}

static_assert(GLFW_KEY_LAST + 1 == 349, "Context::presses_ holds one count per GLFW key");

bool Context::pressed(int key, int* mods) {
  if (key < 0 || static_cast<size_t>(key) >= presses_.size() || presses_[static_cast<size_t>(key)] == 0) return false;
  --presses_[static_cast<size_t>(key)];
  if (mods) *mods = mods_[static_cast<size_t>(key)];
  return true;
}

std::unique_ptr<Context> Context::create(const ContextOptions& o) {
  std::unique_ptr<Context> c(new Context());
  if (!o.headless && displayAvailable() && !c->createWindow(o)) {
    const char* x = std::getenv("DISPLAY");
    const std::string where = x && *x ? std::string("DISPLAY=") + x : std::string("WAYLAND_DISPLAY=") + std::getenv("WAYLAND_DISPLAY");
    c->fallback_ = "no display answers at " + where + " (glfwInit failed); going on headless";
  }
  if (!c->window_) c->createEgl(true, o.debug);
  if (const int v = epoxy_gl_version(); v < 45)
    throw ContextError("OpenGL 4.5 is required, the driver gives " + std::to_string(v / 10) + "." + std::to_string(v % 10));
  if (o.debug) installDebugCallback();
  return c;
}

Context::~Context() {
  if (window_) {
    glfwDestroyWindow(window_);
    glfwTerminate();
  }
  if (eglDisplay_) {
    eglMakeCurrent(eglDisplay_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (eglContext_) eglDestroyContext(eglDisplay_, eglContext_);
    eglReleaseThread();
    // No eglTerminate: the display is shared by the whole process and goes with it, and Mesa
    // 22.3 leaks a little in eglTerminate and then unloads its driver, which leaves LeakSanitizer
    // with a report it cannot attribute (so cannot suppress).
  }
}

std::string Context::renderer() const { return reinterpret_cast<const char*>(glGetString(GL_RENDERER)); }

bool Context::debug() const {
  GLint flags = 0;
  glGetIntegerv(GL_CONTEXT_FLAGS, &flags);
  return (flags & GL_CONTEXT_FLAG_DEBUG_BIT) != 0;
}

bool Context::softwareRenderer() const {
  const std::string r = renderer();
  return r.find("llvmpipe") != std::string::npos || r.find("softpipe") != std::string::npos ||
         r.find("SWR") != std::string::npos;
}

void Context::framebufferSize(int& w, int& h) const {
  if (window_) glfwGetFramebufferSize(window_, &w, &h);
}

void Context::swapBuffers() {
  if (window_) glfwSwapBuffers(window_);
}

bool Context::shouldClose() const { return window_ && glfwWindowShouldClose(window_); }

}  // namespace ew::gl
