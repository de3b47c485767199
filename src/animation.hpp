// Keyframe animation at run time: which two keys frame a time (the animation loops), and the
// blend of those two keys into a vertex stream laid out as KeyVertex[] (position, normal,
// tangent; 36 bytes a vertex), ready to stream into a dynamic vertex buffer. Positions are
// lerped; normals and tangents are lerped and renormalised.
//
// Two implementations of the blend compute the same thing with the same float operations in
// the same order: interpolateScalar, the plain reference over the keys as loaded, and
// interpolateSse, four vertices at a time (SSE2, the x86-64 baseline) over keys laid out in
// blocks of four vertices, one register per component (SoaKeyView, the .ewmesh file's own layout
// of its poses: a mapped file's keys are blended where they lie), so that all the arithmetic is
// vertical and only the output needs shuffling back into KeyVertex[]. Both
// renormalise with a correctly rounded sqrt and division (no rsqrt estimate), so their results
// are the same bit for bit. Off x86 the SSE entry points run the scalar code.
#pragma once
#include <memory>
#include <span>
#include <vector>

#include "mesh_format.hpp"

namespace ew {

// True where interpolateSse really uses SSE (x86-64), false where it falls back to the scalar code.
bool sseAvailable();

// A lerped normal or tangent with a squared length below this has no direction to normalise:
// both paths output key a's vector instead (so opposite keys blend to a defined vector, not NaN).
inline constexpr float kMinLength2 = 1e-12f;

// The two keys around a time and how far between them: out = lerp(key a, key b, f).
struct KeyBlend {
  size_t a = 0, b = 0;
  float f = 0.0f;
};

// `times` increasing. The animation loops with period times.back() - times.front(), so times[0]
// + n * period lands on the first key; the last key is reached only as the limit from below, so
// it should repeat the first pose. A single key, a non-finite t or a zero period give key 0.
KeyBlend findKeys(std::span<const float> times, double t);

// The reference: out[i] = blend of a.vertices[i] and b.vertices[i]; out.size() vertices, which
// must not exceed either key's count.
void interpolateScalar(const Keyframe& a, const Keyframe& b, float f, std::span<KeyVertex> out);

// The same blend as interpolateScalar, four vertices at a time (toSoa's blocks, src/mesh_format.hpp);
// out.size() <= the keys' counts.
void interpolateSse(SoaKeyView a, SoaKeyView b, float f, std::span<KeyVertex> out);

// A mesh's keyframes in blocks: a mapped file's where they lie, or keys given as arrays put into
// blocks once. The reference takes the two keys it blends back out of their blocks (toAos) each
// time: it is for tests and comparisons, not for every frame.
class KeyframeTrack {
public:
  // Times increasing, all keys with the same vertex count.
  explicit KeyframeTrack(const std::vector<Keyframe>& keys);
  // The keys of a mapped .ewmesh, as mapMeshFile checked them; the track keeps the mapping.
  explicit KeyframeTrack(const MappedMesh& mesh);
  size_t vertexCount() const { return keys_.empty() ? 0 : keys_[0].vertexCount; }
  size_t keyCount() const { return keys_.size(); }
  std::span<const float> times() const { return times_; }
  float period() const { return times_.empty() ? 0.0f : times_.back() - times_.front(); }
  KeyBlend at(double t) const { return findKeys(times_, t); }
  SoaKeyView key(size_t i) const { return keys_[i]; }
  // The pose at time t into out (vertexCount() vertices).
  void evaluate(double t, std::span<KeyVertex> out) const;        // SSE
  void evaluateScalar(double t, std::span<KeyVertex> out) const;  // the reference

private:
  std::shared_ptr<const void> storage_;  // what keys_ and times_ point into
  std::vector<SoaKeyView> keys_;
  std::span<const float> times_;
};

}  // namespace ew
