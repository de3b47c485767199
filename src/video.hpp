// The headless tour's video: its numbered PNG frames encoded into one MP4 by ffmpeg (Debian
// package ffmpeg), when it is installed. ffmpeg writes to a temporary name that is renamed into
// place, so a failed or interrupted encode leaves no partial video.
#pragma once
#include <filesystem>
#include <string>

namespace ew {

// The ffmpeg on PATH, or empty.
std::filesystem::path findFfmpeg();

// Encodes `pattern` (e.g. DIR/frame_%05d.png, numbered from 0) at `fps` into `mp4` with H.264.
// Returns false and sets `error` when ffmpeg fails.
bool encodeVideo(const std::filesystem::path& ffmpeg, const std::filesystem::path& pattern, int fps,
                 const std::filesystem::path& mp4, std::string& error);

}  // namespace ew
