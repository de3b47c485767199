// One frame captured through RenderDoc's in-app API (renderdoc_app.h), for `frame --capture
// FILE.rdc`. RenderDoc has to be in the process before the GL library is bound (LD_PRELOAD of
// librenderdoc.so, or the program started by `renderdoccmd capture`), so this only looks for the
// library already loaded and never loads it itself: loading it late would capture nothing. The
// capture is written under a temporary name beside FILE.rdc and renamed onto it, so a failed
// capture leaves no file there.
#pragma once
#include <filesystem>
#include <memory>
#include <string>

namespace ew {

class RenderDocCapture {
public:
  // Null, with `error` saying how to run under RenderDoc, when RenderDoc is not in the process;
  // null with `error` naming the file when `out` cannot be written.
  static std::unique_ptr<RenderDocCapture> attach(const std::filesystem::path& out, std::string& error);
  ~RenderDocCapture();

  // Bracket one frame; the GL context current on this thread (a window's or EGL surfaceless) is
  // the one captured. end() writes exactly `out`, or returns false with `error` and leaves no file.
  void begin();
  bool end(std::string& error);

private:
  RenderDocCapture() = default;
  void* api_ = nullptr;  // RENDERDOC_API_1_1_2, owned by the library
  std::filesystem::path out_, partial_;
};

}  // namespace ew
