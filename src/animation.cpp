#include "animation.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

#if defined(__x86_64__) || defined(_M_X64)
#define EW_ANIMATION_SSE 1
#include <immintrin.h>
#endif

namespace ew {

namespace {
constexpr size_t kFloats = sizeof(KeyVertex) / sizeof(float);  // 9 per vertex
constexpr size_t kBlockFloats = 4 * kFloats;                   // 36 per block of four

void checkCounts(size_t a, size_t b, size_t out) {
  if (out > a || out > b)
    throw std::invalid_argument("keyframe blend of " + std::to_string(out) + " vertices from keys of " + std::to_string(a) +
                                " and " + std::to_string(b));
}

// The operations below are mirrored exactly, in order, by the SSE code.
float lerp(float a, float b, float f) { return a + f * (b - a); }

glm::vec3 lerp(const glm::vec3& a, const glm::vec3& b, float f) { return {lerp(a.x, b.x, f), lerp(a.y, b.y, f), lerp(a.z, b.z, f)}; }

glm::vec3 renormalise(const glm::vec3& v, const glm::vec3& fallback) {
  const float length2 = v.x * v.x + v.y * v.y + v.z * v.z;
  if (!(length2 > kMinLength2)) return fallback;
  const float inverse = 1.0f / std::sqrt(length2);
  return {v.x * inverse, v.y * inverse, v.z * inverse};
}
}  // namespace

bool sseAvailable() {
#ifdef EW_ANIMATION_SSE
  return true;
#else
  return false;
#endif
}

KeyBlend findKeys(std::span<const float> times, double t) {
  if (times.size() < 2 || !std::isfinite(t)) return {};
  const double first = times.front(), period = static_cast<double>(times.back()) - first;
  if (!(period > 0.0)) return {};
  double local = std::fmod(t - first, period);
  if (local < 0.0) local += period;
  if (local >= period) local = 0.0;  // a tiny negative remainder rounds up to the period: that is the first key
  const double at = first + local;
  size_t i = static_cast<size_t>(std::upper_bound(times.begin(), times.end(), at) - times.begin());
  i = std::min(i == 0 ? 0 : i - 1, times.size() - 2);
  const double f = (at - times[i]) / (static_cast<double>(times[i + 1]) - times[i]);
  return {i, i + 1, static_cast<float>(std::clamp(f, 0.0, 1.0))};
}

void interpolateScalar(const Keyframe& a, const Keyframe& b, float f, std::span<KeyVertex> out) {
  checkCounts(a.vertices.size(), b.vertices.size(), out.size());
  for (size_t i = 0; i < out.size(); ++i) {
    const KeyVertex &va = a.vertices[i], &vb = b.vertices[i];
    out[i].position = lerp(va.position, vb.position, f);
    out[i].normal = renormalise(lerp(va.normal, vb.normal, f), va.normal);
    out[i].tangent = renormalise(lerp(va.tangent, vb.tangent, f), va.tangent);
  }
}

#ifdef EW_ANIMATION_SSE
namespace {
// renormalise() on four vectors: x, y, z in, and key a's components as the fallback.
void renormalise4(__m128& x, __m128& y, __m128& z, const float* fallback) {
  const __m128 length2 = _mm_add_ps(_mm_add_ps(_mm_mul_ps(x, x), _mm_mul_ps(y, y)), _mm_mul_ps(z, z));
  const __m128 ok = _mm_cmpgt_ps(length2, _mm_set1_ps(kMinLength2));
  // Where !ok this is 1/0 and a NaN below; the select drops those lanes.
  const __m128 inverse = _mm_div_ps(_mm_set1_ps(1.0f), _mm_sqrt_ps(length2));
  x = _mm_mul_ps(x, inverse);
  y = _mm_mul_ps(y, inverse);
  z = _mm_mul_ps(z, inverse);
  if (_mm_movemask_ps(ok) == 0xf) return;  // the usual case: all four had a direction
  const auto select = [&](__m128 v, const float* other) {
    return _mm_or_ps(_mm_and_ps(ok, v), _mm_andnot_ps(ok, _mm_loadu_ps(other)));
  };
  x = select(x, fallback);
  y = select(y, fallback + 4);
  z = select(z, fallback + 8);
}
}  // namespace

void interpolateSse(SoaKeyView a, SoaKeyView b, float f, std::span<KeyVertex> out) {
  checkCounts(a.vertexCount, b.vertexCount, out.size());
  const __m128 vf = _mm_set1_ps(f);
  float* dst = reinterpret_cast<float*>(out.data());
  for (size_t first = 0; first < out.size(); first += 4) {
    const float* pa = a.data.data() + first * kFloats;
    const float* pb = b.data.data() + first * kFloats;
    __m128 r[kFloats];
    for (size_t c = 0; c < kFloats; ++c) {
      const __m128 va = _mm_loadu_ps(pa + 4 * c), vb = _mm_loadu_ps(pb + 4 * c);
      r[c] = _mm_add_ps(va, _mm_mul_ps(vf, _mm_sub_ps(vb, va)));
    }
    renormalise4(r[3], r[4], r[5], pa + 12);
    renormalise4(r[6], r[7], r[8], pa + 24);
    // Back to KeyVertex[]: after the two transposes r[i] is vertex i's px py pz nx and r[4 + i]
    // its ny nz tx ty; tz comes out of r[8] lane by lane.
    _MM_TRANSPOSE4_PS(r[0], r[1], r[2], r[3]);
    _MM_TRANSPOSE4_PS(r[4], r[5], r[6], r[7]);
    const __m128 tz[4] = {r[8], _mm_shuffle_ps(r[8], r[8], 1), _mm_shuffle_ps(r[8], r[8], 2), _mm_shuffle_ps(r[8], r[8], 3)};
    const size_t count = std::min<size_t>(4, out.size() - first);
    if (count == 4) {
      for (size_t i = 0; i < 4; ++i) {
        float* v = dst + (first + i) * kFloats;
        _mm_storeu_ps(v, r[i]);
        _mm_storeu_ps(v + 4, r[4 + i]);
        _mm_store_ss(v + 8, tz[i]);
      }
    } else {  // the last, partial block: through a buffer so nothing past out is written
      float buffer[kBlockFloats];
      for (size_t i = 0; i < 4; ++i) {
        _mm_storeu_ps(buffer + i * kFloats, r[i]);
        _mm_storeu_ps(buffer + i * kFloats + 4, r[4 + i]);
        _mm_store_ss(buffer + i * kFloats + 8, tz[i]);
      }
      std::memcpy(dst + first * kFloats, buffer, count * sizeof(KeyVertex));
    }
  }
}
#else
void interpolateSse(SoaKeyView a, SoaKeyView b, float f, std::span<KeyVertex> out) {
  // No SSE here: the reference, on the keys taken back out of their blocks.
  checkCounts(a.vertexCount, b.vertexCount, out.size());
  interpolateScalar(toAos(a, 0.0f), toAos(b, 0.0f), f, out);
}
#endif

KeyframeTrack::KeyframeTrack(const std::vector<Keyframe>& keys) {
  struct Owned {
    std::vector<SoaKeyframe> keys;
    std::vector<float> times;
  };
  auto owned = std::make_shared<Owned>();
  for (size_t i = 0; i < keys.size(); ++i) {
    if (keys[i].vertices.size() != keys[0].vertices.size())
      throw std::invalid_argument("keyframe " + std::to_string(i) + " has " + std::to_string(keys[i].vertices.size()) +
                                  " vertices, keyframe 0 has " + std::to_string(keys[0].vertices.size()));
    if (i > 0 && !(keys[i].time > keys[i - 1].time))
      throw std::invalid_argument("keyframe " + std::to_string(i) + " time is not after the one before");
    owned->times.push_back(keys[i].time);
    owned->keys.push_back(toSoa(keys[i]));
  }
  keys_.assign(owned->keys.begin(), owned->keys.end());
  times_ = owned->times;
  storage_ = std::move(owned);
}

KeyframeTrack::KeyframeTrack(const MappedMesh& mesh) : storage_(mesh.file), times_(mesh.keyTimes) {
  for (size_t k = 0; k < mesh.keyCount(); ++k) keys_.push_back(mesh.key(k));
}

void KeyframeTrack::evaluate(double t, std::span<KeyVertex> out) const {
  if (keys_.empty()) throw std::invalid_argument("no keyframes to evaluate");
  const KeyBlend k = at(t);
  interpolateSse(keys_[k.a], keys_[k.b], k.f, out);
}

void KeyframeTrack::evaluateScalar(double t, std::span<KeyVertex> out) const {
  if (keys_.empty()) throw std::invalid_argument("no keyframes to evaluate");
  const KeyBlend k = at(t);
  interpolateScalar(toAos(keys_[k.a], times_[k.a]), toAos(keys_[k.b], times_[k.b]), k.f, out);
}

}  // namespace ew
