// GL 4.5 core context creation: a GLFW window, or EGL with no window at all (Mesa's surfaceless
// platform, or an EGL device such as an NVIDIA GPU without X). After create() returns, the rest
// of the program does not care which it got.
#pragma once
#include <array>
#include <memory>
#include <stdexcept>
#include <string>

struct GLFWwindow;

namespace ew::gl {

struct ContextError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct ContextOptions {
  bool headless = false;  // no window even when a display exists
  int width = 1280, height = 720;
  std::string title = "Edelweiss";
  // A debug context with a synchronous KHR_debug callback that logs and counts every error (tests,
  // and --gl-debug); off, the driver skips that work (the benchmark, the plain program).
  bool debug = true;
};

class Context {
public:
  // Throws ContextError with the reason when no GL 4.5 core context can be had.
  static std::unique_ptr<Context> create(const ContextOptions& options);
  ~Context();
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;

  GLFWwindow* window() const { return window_; }  // null when headless
  const std::string& platform() const { return platform_; }
  std::string renderer() const;  // GL_RENDERER
  bool debug() const;             // GL_CONTEXT_FLAG_DEBUG_BIT is set
  bool softwareRenderer() const;  // llvmpipe, softpipe and their kin: timer queries lie there
  // Why a window was asked for and not made (a DISPLAY that does not answer); empty otherwise.
  const std::string& fallback() const { return fallback_; }

  // Whether `key` (GLFW_KEY_*) went down since the last call that returned true for it; `mods`
  // gets that press's GLFW_MOD_* bits. Presses are counted as they arrive (a key callback), one
  // handed out per call: the program reads its keys once a frame, and polled key state lost a tap
  // shorter than a frame, or the second of two taps of one key read in consecutive frames (sticky
  // keys kept the first pressed). False headless.
  bool pressed(int key, int* mods = nullptr);
  void framebufferSize(int& width, int& height) const;
  void swapBuffers();
  bool shouldClose() const;

private:
  Context() = default;
  void createEgl(bool preferDevice, bool debug);
  bool createWindow(const ContextOptions& options);  // false when GLFW cannot reach the display

  GLFWwindow* window_ = nullptr;
  std::array<int, 349> presses_{}, mods_{};  // by GLFW_KEY_* (GLFW_KEY_LAST is 348)
  std::string fallback_;
  void* eglDisplay_ = nullptr;
  void* eglContext_ = nullptr;
  std::string platform_;
};

// Whether a windowed context is possible here (an X or Wayland display is named).
bool displayAvailable();

}  // namespace ew::gl
