#include "debug_views/exr_dump.hpp"

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfIO.h>
#include <OpenEXR/ImfIntAttribute.h>
#include <OpenEXR/ImfDoubleAttribute.h>
#include <OpenEXR/ImfFloatAttribute.h>
#include <OpenEXR/ImfMatrixAttribute.h>
#include <OpenEXR/ImfVecAttribute.h>
#include <OpenEXR/ImfMultiPartOutputFile.h>
#include <OpenEXR/ImfOutputPart.h>
#include <OpenEXR/ImfPartType.h>
#include <OpenEXR/ImfStringAttribute.h>
#include <Imath/half.h>
#include <OpenEXR/IexBaseExc.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <map>
#include <stdexcept>

#include "debug_views/views.hpp"
#include "file_io.hpp"
#include "image_io.hpp"

namespace ew {

std::string exrComponents(GLenum f) {
  if (isDepthFormat(f)) return "Z";
  switch (f) {
    case GL_R8: case GL_R16F: case GL_R32F: return "R";
    case GL_RG8: case GL_RG16F: case GL_RG32F: return "RG";
    case GL_R11F_G11F_B10F: case GL_RGB16F: case GL_RGB32F: case GL_RGB8: return "RGB";
    default: return "RGBA";
  }
}

bool exrStoresFloat(GLenum f) {
  return isDepthFormat(f) || f == GL_R32F || f == GL_RG32F || f == GL_RGB32F || f == GL_RGBA32F;
}

ExrDump gatherExrDump(const RenderGraph& graph, const FrameInputs& frame, int frameNumber, const ExrTourPlace& tour) {
  ExrDump d;
  d.frameWidth = graph.width();
  d.frameHeight = graph.height();
  d.view = frame.view;
  d.proj = frame.proj;
  d.viewProj = frame.viewProj;
  d.lightViewProj = frame.lightView.viewProj;
  const glm::vec2 planes = projectionPlanes(frame.proj), light = projectionPlanes(frame.lightView.proj);
  d.nearZ = planes.x, d.farZ = planes.y, d.lightNear = light.x, d.lightFar = light.y;
  d.cameraPos = frame.cameraPos;
  d.frame = frameNumber;
  d.tour = tour;
  d.parts.push_back({"frame", d.frameWidth, d.frameHeight, {}});
  for (uint32_t i = 0; i < graph.count(); ++i) {
    const TexId id{i};
    const std::string& name = graph.name(id);
    // Not this frame's: drawn after the views, or by a pass switched off (an earlier frame's).
    if (drawnAfterViews(name) || !graph.declaredThisFrame(id)) continue;
    const glm::ivec2 s = graph.size(id);
    auto part = std::find_if(d.parts.begin(), d.parts.end(), [&](const ExrPart& p) { return p.width == s.x && p.height == s.y; });
    if (part == d.parts.end()) {
      d.parts.push_back({name.substr(0, name.find('.')), s.x, s.y, {}});
      part = d.parts.end() - 1;
    } else if (part != d.parts.begin() && !name.starts_with(part->name + ".")) {
      part->name = std::to_string(s.x) + "x" + std::to_string(s.y);  // shared by textures of different passes
    }
    const GLenum format = graph.format(id);
    const std::string comps = exrComponents(format);
    const bool depth = isDepthFormat(format);
    const std::vector<float> texels = graph.readRGBA(id);  // rows bottom up
    const size_t stride = depth ? 1 : 4, w = static_cast<size_t>(s.x), h = static_cast<size_t>(s.y);
    for (size_t c = 0; c < comps.size(); ++c) {
      ExrChannel ch{name + "." + comps[c], !exrStoresFloat(format), std::vector<float>(w * h)};
      for (size_t y = 0; y < h; ++y)
        for (size_t x = 0; x < w; ++x) ch.values[y * w + x] = texels[((h - 1 - y) * w + x) * stride + c];
      part->channels.push_back(std::move(ch));
    }
  }
  if (d.parts.front().channels.empty()) d.parts.erase(d.parts.begin());
  return d;
}

namespace {

// An OpenEXR output stream over a FILE that remembers whether any write failed: OpenEXR writes
// the line-offset table from the file's destructor, which swallows errors.
class CheckedStream : public Imf::OStream {
public:
  explicit CheckedStream(const std::filesystem::path& path) : Imf::OStream(path.c_str()), file_(std::fopen(path.c_str(), "wb")) {
    if (!file_) throw std::runtime_error(std::string("cannot create it (") + std::strerror(errno) + ")");
  }
  ~CheckedStream() override {
    if (file_) std::fclose(file_);
  }
  void write(const char c[], int n) override {
    if (std::fwrite(c, 1, static_cast<size_t>(n), file_) != static_cast<size_t>(n)) fail("write failed");
  }
  uint64_t tellp() override { return static_cast<uint64_t>(ftello(file_)); }
  void seekp(uint64_t pos) override {
    if (fseeko(file_, static_cast<off_t>(pos), SEEK_SET) != 0) fail("seek failed");
  }
  // Closes the file; the first error of any write, flush or the close itself, or empty.
  std::string close() {
    if (std::fclose(std::exchange(file_, nullptr)) != 0 && error_.empty()) error_ = std::string("close failed (") + std::strerror(errno) + ")";
    return error_;
  }

private:
  [[noreturn]] void fail(const char* what) {
    if (error_.empty()) error_ = std::string(what) + " (" + std::strerror(errno) + ")";
    throw Iex::IoExc(error_);  // OpenEXR's own kind: its destructors catch that
  }
  std::FILE* file_;
  std::string error_;
};

Imath::M44f toImath(const glm::mat4& m) {
  // Memory order kept: Imath's row vector times M is GL's M times a column vector.
  Imath::M44f out;
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) out[c][r] = m[c][r];
  return out;
}

}  // namespace

std::filesystem::path exrDumpPath(const std::filesystem::path& dir, int frameNumber, const std::string& stop) {
  char name[64];
  std::snprintf(name, sizeof name, "_%05d.exr", frameNumber);
  return dir / ((stop.empty() ? std::string("frame") : stop) + name);
}

bool writeExrDump(const std::filesystem::path& path, const ExrDump& d, std::string& error) {
  if (!checkOutputPath(path, error)) return false;
  if (d.parts.empty()) {
    error = path.string() + ": nothing to dump (no frame rendered)";
    return false;
  }
  const std::filesystem::path tmp = partialPath(path);
  std::string failure;
  try {
    std::vector<Imf::Header> headers;
    for (const ExrPart& p : d.parts) {
      // The display window is shared by all parts (OpenEXR requires it): the frame's.
      Imf::Header h(Imath::Box2i({0, 0}, {d.frameWidth - 1, d.frameHeight - 1}), Imath::Box2i({0, 0}, {p.width - 1, p.height - 1}));
      h.setName(p.name);
      h.setType(Imf::SCANLINEIMAGE);
      h.compression() = Imf::ZIP_COMPRESSION;
      for (const ExrChannel& c : p.channels) h.channels().insert(c.name, Imf::Channel(c.half ? Imf::HALF : Imf::FLOAT));
      h.insert("worldToCamera", Imf::M44fAttribute(toImath(d.view)));
      h.insert("worldToNDC", Imf::M44fAttribute(toImath(d.viewProj)));
      h.insert("cameraProjection", Imf::M44fAttribute(toImath(d.proj)));
      h.insert("lightViewProjection", Imf::M44fAttribute(toImath(d.lightViewProj)));
      h.insert("near", Imf::FloatAttribute(d.nearZ));
      h.insert("far", Imf::FloatAttribute(d.farZ));
      h.insert("lightNear", Imf::FloatAttribute(d.lightNear));
      h.insert("lightFar", Imf::FloatAttribute(d.lightFar));
      h.insert("cameraPosition", Imf::V3fAttribute(Imath::V3f(d.cameraPos.x, d.cameraPos.y, d.cameraPos.z)));
      h.insert("frame", Imf::IntAttribute(d.frame));
      if (!d.tour.stop.empty()) {
        h.insert("tourStop", Imf::StringAttribute(d.tour.stop));
        h.insert("tourPhase", Imf::StringAttribute(d.tour.dwelling ? "dwell" : "flight"));
        h.insert("tourTime", Imf::DoubleAttribute(d.tour.seconds));
      }
      headers.push_back(std::move(h));
    }
    CheckedStream stream(tmp);
    {
      Imf::MultiPartOutputFile file(stream, headers.data(), static_cast<int>(headers.size()));
      for (size_t i = 0; i < d.parts.size(); ++i) {
        const ExrPart& p = d.parts[i];
        std::vector<std::vector<half>> halves;  // alive until the part is written
        Imf::FrameBuffer fb;
        for (const ExrChannel& c : p.channels) {
          if (c.half) {
            halves.emplace_back(c.values.begin(), c.values.end());
            fb.insert(c.name, Imf::Slice(Imf::HALF, reinterpret_cast<char*>(halves.back().data()), sizeof(half),
                                         sizeof(half) * static_cast<size_t>(p.width)));
          } else {
            fb.insert(c.name, Imf::Slice(Imf::FLOAT, const_cast<char*>(reinterpret_cast<const char*>(c.values.data())),
                                         sizeof(float), sizeof(float) * static_cast<size_t>(p.width)));
          }
        }
        Imf::OutputPart part(file, static_cast<int>(i));
        part.setFrameBuffer(fb);
        part.writePixels(p.height);
      }
    }  // the offset tables are written here
    failure = stream.close();
  } catch (const std::exception& e) {
    failure = e.what();
  }
  std::error_code ec;
  if (failure.empty()) std::filesystem::rename(tmp, path, ec);
  if (!failure.empty() || ec) {
    error = path.string() + ": " + (failure.empty() ? ec.message() : failure);
    std::filesystem::remove(tmp, ec);
    return false;
  }
  return true;
}

}  // namespace ew
