// EXR dumps of a frame, written with OpenEXR's own API: every texture of the render graph at full
// precision (16-bit float and unorm formats as half, 32-bit float and depth as float, so nothing
// is lost: a 10-bit step stays recoverable, a depth bit-exact), as channels named after the
// textures (GBuffer.Albedo.R, ..., GBuffer.Depth.Z, Lighting.HDR.R, ...), one part per resolution
// ("frame" at the frame's size, then e.g. "Bloom" at half and "Shadow" at the map's), rows top
// down. Every part's header carries what a position needs to be rebuilt from depth offline:
// worldToCamera (the view), worldToNDC (projection * view), cameraProjection, lightViewProjection
// (M44f, stored so that OpenEXR's row vectors give GL's p' = M p), near, far, lightNear,
// lightFar, cameraPosition, frame and, for a tour frame, tourStop (the stop dwelt at or flown
// to), tourPhase ("dwell" or "flight") and tourTime (seconds into the loop). The file is written to a
// temporary name beside the target through a stream that remembers any failed write, and renamed
// only when all of it was written: a full disk or a missing directory leaves no file.
#pragma once
#include <glm/glm.hpp>

#include <filesystem>
#include <string>
#include <vector>

#include "render_graph.hpp"
#include "scene.hpp"

namespace ew {

struct ExrChannel {
  std::string name;  // "GBuffer.Albedo.R"
  bool half = true;  // else 32-bit float
  std::vector<float> values;  // width * height, rows top down
};

struct ExrPart {
  std::string name;
  int width = 0, height = 0;
  std::vector<ExrChannel> channels;
};

// Where a tour frame is in the tour; no stop: not a tour frame.
struct ExrTourPlace {
  std::string stop;       // the stop the camera is at, or flying to
  bool dwelling = false;  // at it
  double seconds = 0.0;   // the tour's clock
};

struct ExrDump {
  std::vector<ExrPart> parts;  // parts[0] is the frame's size
  int frameWidth = 0, frameHeight = 0;
  glm::mat4 view{1.0f}, proj{1.0f}, viewProj{1.0f}, lightViewProj{1.0f};
  float nearZ = 0, farZ = 0, lightNear = 0, lightFar = 0;
  glm::vec3 cameraPos{0.0f};
  int frame = 0;
  ExrTourPlace tour;
};

// The components a format's texture holds, as EXR channel suffixes ("RGBA", "RG", "Z"), and
// whether they are stored as float (32-bit formats) or half.
std::string exrComponents(GLenum format);
bool exrStoresFloat(GLenum format);

// Reads every texture of the graph back (all but those drawn after the views: Overlay.*, Debug.*).
// The textures a pass asked for this frame only: one switched off still holds an earlier frame's.
ExrDump gatherExrDump(const RenderGraph& graph, const FrameInputs& frame, int frameNumber, const ExrTourPlace& tour = {});

// Writes the dump to `path` (temporary file, then rename). False with `error` naming the file.
bool writeExrDump(const std::filesystem::path& path, const ExrDump& dump, std::string& error);

// DIR/frame_NNNNN.exr, or DIR/STOP_NNNNN.exr for a tour stop.
std::filesystem::path exrDumpPath(const std::filesystem::path& dir, int frameNumber, const std::string& stop);

}  // namespace ew
