#include "capture.hpp"

#include <renderdoc_app.h>

#include <dlfcn.h>

#include <system_error>

#include "file_io.hpp"
#include "gl/gl.hpp"
#include "image_io.hpp"

namespace ew {

namespace {
RENDERDOC_API_1_1_2* rdoc(void* api) { return static_cast<RENDERDOC_API_1_1_2*>(api); }

// RenderDoc appends to the template (_frame<N>.rdc in its header's example; _capture.rdc measured
// for an in-app capture with RenderDoc 1.24), so anything <template>_*.rdc is ours.
bool isOurs(const std::filesystem::path& file, const std::string& prefix) {
  const std::string name = file.filename().string();
  return name.starts_with(prefix + "_") && name.ends_with(".rdc");
}

// Removes whatever RenderDoc left under the temporary template (a failed write's partial file).
void removePartials(const std::filesystem::path& partial) {
  std::error_code ec;
  const std::string prefix = partial.filename().string();
  for (const auto& entry : std::filesystem::directory_iterator(partial.parent_path(), ec))
    if (isOurs(entry.path(), prefix)) std::filesystem::remove(entry.path(), ec);
}
}  // namespace

std::unique_ptr<RenderDocCapture> RenderDocCapture::attach(const std::filesystem::path& out, std::string& error) {
  // RTLD_NOLOAD: only a RenderDoc that hooked GL from the start can capture it.
  void* lib = dlopen("librenderdoc.so", RTLD_NOW | RTLD_NOLOAD);
  const auto getApi = lib ? reinterpret_cast<pRENDERDOC_GetAPI>(dlsym(lib, "RENDERDOC_GetAPI")) : nullptr;
  void* api = nullptr;
  if (!getApi || getApi(eRENDERDOC_API_Version_1_1_2, &api) != 1 || !api) {
    error = "--capture needs RenderDoc in the process from the start: run under "
            "`LD_PRELOAD=/usr/lib/librenderdoc.so edelweiss ...` or `renderdoccmd capture edelweiss ...` "
            "(Debian: apt-get install librenderdoc renderdoccmd)";
    return nullptr;
  }
  if (out.extension() != ".rdc") {
    error = out.string() + ": a RenderDoc capture is a .rdc file";
    return nullptr;
  }
  if (!checkOutputPath(out, error)) return nullptr;
  std::unique_ptr<RenderDocCapture> c(new RenderDocCapture());
  c->api_ = api;
  c->out_ = std::filesystem::absolute(out);
  c->partial_ = partialPath(c->out_).replace_extension();
  rdoc(api)->SetCaptureFilePathTemplate(c->partial_.c_str());
  return c;
}

RenderDocCapture::~RenderDocCapture() {
  if (rdoc(api_)->IsFrameCapturing()) rdoc(api_)->DiscardFrameCapture(nullptr, nullptr);
}

// Null device and window: RenderDoc takes the current context, which is the only way to name an
// EGL surfaceless one (it has no window). Measured on Mesa llvmpipe with RenderDoc 1.24.
void RenderDocCapture::begin() { rdoc(api_)->StartFrameCapture(nullptr, nullptr); }

bool RenderDocCapture::end(std::string& error) {
  const uint32_t before = rdoc(api_)->GetNumCaptures();
  gl::drainErrors("the captured frame");
  const bool ended = rdoc(api_)->EndFrameCapture(nullptr, nullptr) == 1;
  // RenderDoc reads the default framebuffer for the capture's thumbnail, and an EGL surfaceless
  // context has none: GL_INVALID_FRAMEBUFFER_OPERATION, RenderDoc's error, not the frame's (whose
  // errors were counted just above).
  while (glGetError() != GL_NO_ERROR) {}
  std::string written;
  if (ended && rdoc(api_)->GetNumCaptures() > before) {
    uint32_t length = 0;
    rdoc(api_)->GetCapture(before, nullptr, &length, nullptr);
    written.resize(length);
    rdoc(api_)->GetCapture(before, written.data(), &length, nullptr);
    written.resize(written.find('\0') == std::string::npos ? written.size() : written.find('\0'));
  }
  std::error_code ec;
  if (written.empty() || !std::filesystem::is_regular_file(written, ec)) {
    error = out_.string() + ": RenderDoc wrote no capture (" +
            (ended ? "it reported none; see its log in /tmp/RenderDoc" : "EndFrameCapture failed: no frame was being captured on this context") + ")";
    removePartials(partial_);
    return false;
  }
  std::filesystem::rename(written, out_, ec);
  removePartials(partial_);
  if (ec) {
    error = out_.string() + ": " + ec.message();
    return false;
  }
  return true;
}

}  // namespace ew
