// Per-pass times. On a real GPU: GL timestamp queries, read a few frames later so the CPU never
// waits. On a software rasteriser (llvmpipe) timer queries under-report, because the work runs
// on CPU threads the query does not see; there each pass is bracketed by glFinish and timed with
// a CPU clock, which is honest but serialises the frame.
#pragma once
#include <chrono>
#include <map>
#include <string>
#include <vector>

#include "gl/gl.hpp"

namespace ew::gl {

class Profiler {
public:
  enum class Mode { CpuSync, GpuQuery };
  explicit Profiler(Mode mode) : mode_(mode) {}
  Mode mode() const { return mode_; }
  const char* modeName() const { return mode_ == Mode::CpuSync ? "glFinish + CPU clock" : "GL timestamp queries"; }

  void begin(const std::string& pass);
  void end();
  // Reads finished queries into the per-pass figures; with wait, blocks until all are in.
  void collect(bool wait);

  struct Figure {
    double lastMs = 0, meanMs = 0;
    int samples = 0;
  };
  // Pass names in the order they ran first.
  const std::vector<std::string>& passes() const { return order_; }
  const Figure& figure(const std::string& pass) const { return figures_.at(pass); }
  void reset();

private:
  struct Pending {
    std::string pass;
    Query start, stop;
  };
  void record(const std::string& pass, double ms);
  Query takeQuery();  // from the pool of finished ones, or a new one

  Mode mode_;
  std::string current_;
  std::chrono::steady_clock::time_point cpuStart_;
  Query queryStart_;
  std::vector<Pending> pending_;
  std::vector<Query> freeQueries_;
  std::vector<std::string> order_;
  std::map<std::string, Figure> figures_;
};

}  // namespace ew::gl
