// The frame-resources table: it owns every render target by name (GBuffer.Albedo, Lighting.HDR,
// ...), sizes them from the frame (full, quarter or fixed), reallocates them when the frame size
// changes, and caches the framebuffer objects that bind them. Passes own programs and settings
// only; they ask the graph for their targets and hand TexIds to the next pass.
#pragma once
#include <glm/vec2.hpp>

#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "gl/gl.hpp"
#include "gl/profiler.hpp"

namespace ew {

struct TexId {
  uint32_t index = UINT32_MAX;
  bool valid() const { return index != UINT32_MAX; }
  friend bool operator==(TexId, TexId) = default;
};

// Quarter rounds up, so the last rows and columns of a frame whose size 4 does not divide have a
// texel of their own.
enum class SizeRule { Full, Quarter, Fixed };

struct TexDesc {
  GLenum format = GL_RGBA8;
  SizeRule rule = SizeRule::Full;
  int width = 0, height = 0;  // SizeRule::Fixed only
  friend bool operator==(const TexDesc&, const TexDesc&) = default;
};

class RenderGraph {
public:
  explicit RenderGraph(gl::Profiler::Mode timing) : profiler_(timing) {}

  // Begins a frame (Renderer::render calls it first): declaredThisFrame counts from here.
  void setFrameSize(int width, int height);
  int width() const { return width_; }
  int height() const { return height_; }
  bool empty() const { return width_ <= 0 || height_ <= 0; }

  // The texture called `name`, created or reallocated so it matches `desc` at the current size.
  TexId texture(std::string_view name, const TexDesc& desc);
  TexId find(std::string_view name) const;  // invalid when there is none
  GLuint glName(TexId id) const { return entries_.at(id.index).texture.id(); }
  glm::ivec2 size(TexId id) const { return {entries_.at(id.index).width, entries_.at(id.index).height}; }
  const std::string& name(TexId id) const { return entries_.at(id.index).name; }
  GLenum format(TexId id) const { return entries_.at(id.index).desc.format; }
  // Every texture, in creation order: TexId{0} .. TexId{count() - 1} (debug views, EXR dumps).
  uint32_t count() const { return static_cast<uint32_t>(entries_.size()); }
  // Whether a pass asked for the texture since the frame began: one this frame did not ask for
  // (its effect switched off) still holds an earlier frame's contents, or another size's.
  bool declaredThisFrame(TexId id) const { return entries_.at(id.index).frame == frame_; }

  // A complete framebuffer with these attachments (colour in MRT order); cached until one of
  // them is reallocated.
  GLuint framebuffer(std::string_view label, std::span<const TexId> colors, TexId depth = {});
  GLuint framebuffer(std::string_view label, std::initializer_list<TexId> colors, TexId depth = {}) {
    return framebuffer(label, std::span<const TexId>(colors.begin(), colors.size()), depth);
  }

  // Brackets one pass: its debug group and its timer share the pass's name.
  class Pass {
  public:
    Pass(RenderGraph& g, const std::string& name) : group_(name), profiler_(g.profiler_) { profiler_.begin(name); }
    ~Pass() { profiler_.end(); }
    Pass(const Pass&) = delete;
    Pass& operator=(const Pass&) = delete;

  private:
    gl::DebugGroup group_;
    gl::Profiler& profiler_;
  };
  Pass pass(const std::string& name) { return Pass(*this, name); }

  gl::Profiler& profiler() { return profiler_; }

  // Reads a texture back as float RGBA (rows bottom-up, as GL stores them), as stored: an sRGB
  // format would come back encoded.
  std::vector<float> readRGBA(TexId id) const;
  // Uploads float RGBA (or depth, one float a texel) into a whole texture: for tests and tools.
  void upload(TexId id, const std::vector<float>& data) const;

private:
  struct Entry {
    std::string name;
    TexDesc desc;
    gl::Texture texture;
    int width = 0, height = 0;
    uint64_t frame = 0;  // the frame that last asked for it
  };
  void allocate(Entry& e);
  glm::ivec2 resolve(const TexDesc& d) const;

  int width_ = 0, height_ = 0;
  uint64_t frame_ = 0;
  std::vector<Entry> entries_;
  std::map<std::string, gl::Framebuffer, std::less<>> framebuffers_;
  gl::Profiler profiler_;
};

bool isDepthFormat(GLenum format);

}  // namespace ew
