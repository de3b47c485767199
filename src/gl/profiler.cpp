#include "gl/profiler.hpp"

#include <algorithm>

namespace ew::gl {

Query Profiler::takeQuery() {
  if (freeQueries_.empty()) return createQuery(GL_TIMESTAMP, "Profiler.Timestamp");
  Query q = std::move(freeQueries_.back());
  freeQueries_.pop_back();
  return q;
}

void Profiler::begin(const std::string& pass) {
  current_ = pass;
  if (mode_ == Mode::CpuSync) {
    glFinish();
    cpuStart_ = std::chrono::steady_clock::now();
    return;
  }
  queryStart_ = takeQuery();
  glQueryCounter(queryStart_.id(), GL_TIMESTAMP);
}

void Profiler::end() {
  if (mode_ == Mode::CpuSync) {
    glFinish();
    const std::chrono::duration<double, std::milli> ms = std::chrono::steady_clock::now() - cpuStart_;
    record(current_, ms.count());
    return;
  }
  Query stop = takeQuery();
  glQueryCounter(stop.id(), GL_TIMESTAMP);
  pending_.push_back({current_, std::move(queryStart_), std::move(stop)});
}

void Profiler::collect(bool wait) {
  size_t done = 0;
  for (; done < pending_.size(); ++done) {
    auto& p = pending_[done];
    GLint available = 0;
    if (!wait) {
      glGetQueryObjectiv(p.stop.id(), GL_QUERY_RESULT_AVAILABLE, &available);
      if (!available) break;
    }
    GLuint64 t0 = 0, t1 = 0;
    glGetQueryObjectui64v(p.start.id(), GL_QUERY_RESULT, &t0);
    glGetQueryObjectui64v(p.stop.id(), GL_QUERY_RESULT, &t1);
    record(p.pass, static_cast<double>(t1 - t0) * 1e-6);
    freeQueries_.push_back(std::move(p.start));
    freeQueries_.push_back(std::move(p.stop));
  }
  pending_.erase(pending_.begin(), pending_.begin() + static_cast<std::ptrdiff_t>(done));
}

void Profiler::record(const std::string& pass, double ms) {
  auto [it, fresh] = figures_.try_emplace(pass);
  if (fresh) order_.push_back(pass);
  Figure& f = it->second;
  f.lastMs = ms;
  ++f.samples;
  // A running mean over the last ~30 frames: steady enough to read in the overlay.
  const double k = 1.0 / std::min(f.samples, 30);
  f.meanMs += (ms - f.meanMs) * k;
}

void Profiler::reset() {
  figures_.clear();
  order_.clear();
}

}  // namespace ew::gl
