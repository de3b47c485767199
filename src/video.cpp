#include "video.hpp"

#include <spawn.h>
#include <sys/wait.h>

#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <string_view>
#include <vector>

#include "file_io.hpp"

extern char** environ;

namespace ew {

std::filesystem::path findFfmpeg() {
  const char* path = std::getenv("PATH");
  if (!path) return {};
  std::string_view rest(path);
  while (!rest.empty()) {
    const size_t colon = rest.find(':');
    const std::filesystem::path candidate = std::filesystem::path(rest.substr(0, colon)) / "ffmpeg";
    std::error_code ec;
    if (std::filesystem::is_regular_file(candidate, ec) && access(candidate.c_str(), X_OK) == 0) return candidate;
    if (colon == std::string_view::npos) break;
    rest.remove_prefix(colon + 1);
  }
  return {};
}

bool encodeVideo(const std::filesystem::path& ffmpeg, const std::filesystem::path& pattern, int fps,
                 const std::filesystem::path& mp4, std::string& error) {
  const std::filesystem::path tmp = partialPath(mp4);
  const std::string rate = std::to_string(fps);
  // yuv420p and even dimensions: what players expect of H.264 (the pad adds a row or column to odd sizes).
  std::vector<std::string> args = {ffmpeg.string(), "-y", "-loglevel", "error", "-framerate", rate, "-i", pattern.string(),
                                   "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-c:v", "libx264", "-pix_fmt", "yuv420p",
                                   "-crf", "20", tmp.string()};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (const int e = posix_spawn(&pid, ffmpeg.c_str(), nullptr, nullptr, argv.data(), environ); e != 0) {
    error = mp4.string() + ": cannot start " + ffmpeg.string();
    return false;
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  std::error_code ec;
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::filesystem::remove(tmp, ec);
    error = mp4.string() + ": ffmpeg failed (exit " + std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) + ")";
    return false;
  }
  std::filesystem::rename(tmp, mp4, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    error = mp4.string() + ": " + ec.message();
    return false;
  }
  return true;
}

}  // namespace ew
