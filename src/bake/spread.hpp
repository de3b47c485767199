// The summary the bake figures give of a sample (hit distances, normal angles): count, mean,
// median, 95th percentile and maximum. Percentiles are nearest-rank (the smallest value with at
// least that share of the sample at or below it), so every figure is a value that occurred and
// the same sample always gives the same figures.
#pragma once
#include <algorithm>
#include <cmath>
#include <vector>

namespace ew::bake {

struct Spread {
  size_t count = 0;
  double mean = 0, median = 0, p95 = 0, max = 0;  // all 0 for an empty sample
};

// Nearest-rank percentile of a sorted, non-empty sample; share in (0, 1].
inline double nearestRank(const std::vector<float>& sorted, double share) {
  const size_t rank = static_cast<size_t>(std::ceil(share * static_cast<double>(sorted.size())));
  return sorted[std::clamp<size_t>(rank, 1, sorted.size()) - 1];
}

inline Spread spreadOf(std::vector<float> sample) {
  Spread s;
  s.count = sample.size();
  if (sample.empty()) return s;
  std::sort(sample.begin(), sample.end());
  double sum = 0;
  for (float v : sample) sum += v;  // in sorted order: the same sample gives the same mean bits
  s.mean = sum / static_cast<double>(sample.size());
  s.median = nearestRank(sample, 0.5);
  s.p95 = nearestRank(sample, 0.95);
  s.max = sample.back();
  return s;
}

}  // namespace ew::bake
