#include "render_graph.hpp"

#include <algorithm>
#include <stdexcept>

namespace ew {

bool isDepthFormat(GLenum f) {
  return f == GL_DEPTH_COMPONENT32F || f == GL_DEPTH_COMPONENT24 || f == GL_DEPTH_COMPONENT16 ||
         f == GL_DEPTH32F_STENCIL8 || f == GL_DEPTH24_STENCIL8;
}

void RenderGraph::setFrameSize(int w, int h) {
  width_ = std::max(w, 0);
  height_ = std::max(h, 0);
  ++frame_;
}

glm::ivec2 RenderGraph::resolve(const TexDesc& d) const {
  switch (d.rule) {
    case SizeRule::Full: return {width_, height_};
    case SizeRule::Quarter: return {(width_ + 3) / 4, (height_ + 3) / 4};  // rounded up: every pixel has a texel
    case SizeRule::Fixed: return {d.width, d.height};
  }
  return {0, 0};
}

void RenderGraph::allocate(Entry& e) {
  const glm::ivec2 s = resolve(e.desc);
  if (s.x <= 0 || s.y <= 0) throw std::logic_error("render graph: '" + e.name + "' has no size");
  e.texture = gl::createTexture(GL_TEXTURE_2D, e.name);
  glTextureStorage2D(e.texture.id(), 1, e.desc.format, s.x, s.y);
  const GLint filter = isDepthFormat(e.desc.format) ? GL_NEAREST : GL_LINEAR;
  glTextureParameteri(e.texture.id(), GL_TEXTURE_MIN_FILTER, filter);
  glTextureParameteri(e.texture.id(), GL_TEXTURE_MAG_FILTER, filter);
  glTextureParameteri(e.texture.id(), GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTextureParameteri(e.texture.id(), GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  e.width = s.x;
  e.height = s.y;
  framebuffers_.clear();  // any of them may have held the old texture
}

TexId RenderGraph::texture(std::string_view name, const TexDesc& desc) {
  for (uint32_t i = 0; i < entries_.size(); ++i) {
    Entry& e = entries_[i];
    if (e.name != name) continue;
    const glm::ivec2 s = resolve(desc);
    if (e.desc != desc || e.width != s.x || e.height != s.y) {
      e.desc = desc;
      allocate(e);
    }
    e.frame = frame_;
    return {i};
  }
  entries_.push_back({std::string(name), desc, {}, 0, 0, frame_});
  allocate(entries_.back());
  return {static_cast<uint32_t>(entries_.size() - 1)};
}

TexId RenderGraph::find(std::string_view name) const {
  for (uint32_t i = 0; i < entries_.size(); ++i)
    if (entries_[i].name == name) return {i};
  return {};
}

GLuint RenderGraph::framebuffer(std::string_view label, std::span<const TexId> colors, TexId depth) {
  std::string key(label);
  for (TexId c : colors) key += "|" + entries_.at(c.index).name;
  if (depth.valid()) key += "|" + entries_.at(depth.index).name;
  if (auto it = framebuffers_.find(key); it != framebuffers_.end()) return it->second.id();

  gl::Framebuffer fb = gl::createFramebuffer(label);
  std::vector<GLenum> drawBuffers;
  for (TexId c : colors) {
    const GLenum attachment = GL_COLOR_ATTACHMENT0 + static_cast<GLenum>(drawBuffers.size());
    glNamedFramebufferTexture(fb.id(), attachment, glName(c), 0);
    drawBuffers.push_back(attachment);
  }
  if (depth.valid()) glNamedFramebufferTexture(fb.id(), GL_DEPTH_ATTACHMENT, glName(depth), 0);
  if (drawBuffers.empty())
    glNamedFramebufferDrawBuffer(fb.id(), GL_NONE);
  else
    glNamedFramebufferDrawBuffers(fb.id(), static_cast<GLsizei>(drawBuffers.size()), drawBuffers.data());
  const GLenum status = glCheckNamedFramebufferStatus(fb.id(), GL_FRAMEBUFFER);
  if (status != GL_FRAMEBUFFER_COMPLETE)
    throw std::runtime_error("render graph: framebuffer '" + key + "' is incomplete (" + gl::hex(status) + ")");
  const GLuint id = fb.id();
  framebuffers_.emplace(std::move(key), std::move(fb));
  return id;
}

std::vector<float> RenderGraph::readRGBA(TexId id) const {
  const Entry& e = entries_.at(id.index);
  const bool depth = isDepthFormat(e.desc.format);
  const size_t n = static_cast<size_t>(e.width) * e.height * (depth ? 1 : 4);
  std::vector<float> out(n);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glGetTextureImage(e.texture.id(), 0, depth ? GL_DEPTH_COMPONENT : GL_RGBA, GL_FLOAT,
                    static_cast<GLsizei>(n * sizeof(float)), out.data());
  return out;
}

void RenderGraph::upload(TexId id, const std::vector<float>& data) const {
  const Entry& e = entries_.at(id.index);
  const bool depth = isDepthFormat(e.desc.format);
  const size_t n = static_cast<size_t>(e.width) * e.height * (depth ? 1 : 4);
  if (data.size() != n) throw std::logic_error("render graph: upload size mismatch for '" + e.name + "'");
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTextureSubImage2D(e.texture.id(), 0, 0, 0, e.width, e.height, depth ? GL_DEPTH_COMPONENT : GL_RGBA,
                      GL_FLOAT, data.data());
}

}  // namespace ew
