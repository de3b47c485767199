#include "tour.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cctype>
#include <cstdio>
#include <map>
#include <set>

#include "file_io.hpp"

namespace ew {

const TourStop* Tour::find(std::string_view name) const {
  for (const TourStop& s : stops)
    if (s.name == name) return &s;
  return nullptr;
}

namespace {

constexpr size_t kMaxTourBytes = 1 << 20;
constexpr size_t kMaxStops = 1000;
constexpr double kMaxSeconds = 600.0;

struct Token {
  std::string_view text;
  size_t column;  // 1-based
};

std::vector<Token> tokenize(std::string_view line) {
  std::vector<Token> tokens;
  size_t i = 0;
  while (i < line.size()) {
    if (line[i] == ' ' || line[i] == '\t') {
      ++i;
      continue;
    }
    const size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
    tokens.push_back({line.substr(start, i - start), start + 1});
  }
  return tokens;
}

std::string joined(std::span<const char* const> names) {
  std::string s;
  for (const char* n : names) s += (s.empty() ? "" : ", ") + std::string(n);
  return s;
}

// Thrown with the line and column of what is wrong; parseTour turns it into the message.
struct Bad {
  size_t line, column;
  std::string what;
};

class Parser {
public:
  Parser(std::span<const char* const> effects) : effects_(effects) {}

  void statement(size_t lineNo, std::string_view line, Tour& tour) {
    line_ = lineNo;
    if (const size_t hash = line.find('#'); hash != std::string_view::npos) line = line.substr(0, hash);
    for (size_t i = 0; i < line.size(); ++i)
      if (static_cast<unsigned char>(line[i]) < 0x20 && line[i] != '\t') fail(i + 1, "a control character (byte " + std::to_string(static_cast<int>(line[i])) + ")");
    const std::vector<Token> t = tokenize(line);
    if (t.empty()) return;
    const std::string_view key = t[0].text;
    if (key == "stop") {
      expectCount(t, 1, "a name");
      const std::string_view name = t[1].text;
      for (size_t i = 0; i < name.size(); ++i)
        if (!std::isalnum(static_cast<unsigned char>(name[i])) && name[i] != '-' && name[i] != '_')
          fail(t[1].column + i, "a stop's name has letters, digits, '-' and '_' only");
      if (const auto it = stopLines_.find(std::string(name)); it != stopLines_.end())
        fail(t[1].column, "stop '" + std::string(name) + "' repeated (first at line " + std::to_string(it->second) + ")");
      finish(tour);
      if (tour.stops.size() == kMaxStops) fail(t[0].column, "more than " + std::to_string(kMaxStops) + " stops");
      tour.stops.push_back({});
      tour.stops.back().name = name;
      stopLines_[std::string(name)] = line_;
      reading_ = true;
      seen_.clear();
      return;
    }
    if (!reading_) fail(t[0].column, "'" + std::string(key) + "' before the first 'stop'");
    TourStop& s = tour.stops.back();
    const auto once = [&] {
      if (!seen_.insert(std::string(key)).second) fail(t[0].column, "'" + std::string(key) + "' given twice in stop '" + s.name + "'");
    };
    if (key == "label") {
      once();
      if (t.size() < 2) fail(t[0].column + key.size(), "'label' needs a text");
      const std::string_view rest = line.substr(t[1].column - 1);
      s.label = rest.substr(0, rest.find_last_not_of(" \t") + 1);
    } else if (key == "eye" || key == "look" || key == "turn" || key == "via") {
      if (key != "via") once();
      expectCount(t, 3, "3 numbers");
      const glm::vec3 v(number(t[1]), number(t[2]), number(t[3]));
      if (key == "eye") s.eye = v;
      else if (key == "look") s.look = v;
      else if (key == "turn") s.turn = v;
      else s.via.push_back(v);
    } else if (key == "dwell" || key == "travel") {
      once();
      expectCount(t, 1, "a number of seconds");
      const double v = number(t[1]);
      if (!(v > 0.0 && v <= kMaxSeconds)) fail(t[1].column, "'" + std::string(key) + "' must be more than 0 and at most 600 seconds");
      (key == "dwell" ? s.dwell : s.travel) = v;
    } else if (key == "set") {
      expectCount(t, 2, "an effect and on or off");
      const std::string effect = effectName(t[1]);
      if (t[2].text != "on" && t[2].text != "off") fail(t[2].column, "'" + std::string(t[2].text) + "' is neither on nor off");
      s.switches.emplace_back(effect, t[2].text == "on");
    } else if (key == "compare") {
      once();
      expectCount(t, 1, "an effect");
      s.compare = effectName(t[1]);
    } else if (key == "counts") {
      once();
      expectCount(t, 0, "nothing");
      s.counts = true;
    } else {
      fail(t[0].column, "unknown statement '" + std::string(key) + "' (stop, label, eye, look, turn, via, dwell, travel, set, compare, counts)");
    }
  }

  // Checks the stop just read is complete.
  void finish(const Tour& tour) {
    if (!reading_) return;
    const TourStop& s = tour.stops.back();
    const size_t at = stopLines_[s.name];
    for (const char* field : {"label", "eye", "look"})
      if (!seen_.count(field)) throw Bad{at, 1, "stop '" + s.name + "' has no '" + field + "'"};
    if (glm::length(s.look - s.eye) < 1e-3f) throw Bad{at, 1, "stop '" + s.name + "' looks at its own eye"};
    if (s.turn && glm::length(*s.turn - s.eye) < 1e-3f) throw Bad{at, 1, "stop '" + s.name + "' turns to its own eye"};
    reading_ = false;
  }

private:
  [[noreturn]] void fail(size_t column, std::string what) const { throw Bad{line_, column, std::move(what)}; }

  void expectCount(const std::vector<Token>& t, size_t n, const char* what) const {
    const std::string key(t[0].text);
    if (t.size() < n + 1)
      fail(t.back().column + t.back().text.size(), "'" + key + "' needs " + what + ", found " + std::to_string(t.size() - 1) + " value" +
                                                      (t.size() == 2 ? "" : "s"));
    if (t.size() > n + 1) fail(t[n + 1].column, "unexpected '" + std::string(t[n + 1].text) + "' after '" + key + "'");
  }

  double number(const Token& t) const {
    double v = 0.0;
    const char* end = t.text.data() + t.text.size();
    const auto [p, ec] = std::from_chars(t.text.data(), end, v);
    if (ec != std::errc() || p != end || !std::isfinite(v)) fail(t.column, "'" + std::string(t.text) + "' is not a number");
    return v;
  }

  std::string effectName(const Token& t) const {
    for (const char* n : effects_)
      if (t.text == n) return n;
    fail(t.column, "unknown effect '" + std::string(t.text) + "' (" + joined(effects_) + ")");
  }

  std::span<const char* const> effects_;
  size_t line_ = 0;
  bool reading_ = false;  // a stop has begun: statements fill tour.stops.back()
  std::map<std::string, size_t> stopLines_;
  std::set<std::string> seen_;
};

}  // namespace

bool parseTour(std::string_view text, const std::string& file, std::span<const char* const> effects, Tour& tour,
               std::string& error) {
  tour = {};
  if (text.size() > kMaxTourBytes) {
    error = file + ": larger than 1 MiB, not a tour file";
    return false;
  }
  if (text.starts_with("\xEF\xBB\xBF")) text.remove_prefix(3);  // a UTF-8 byte-order mark: editors add one
  Parser parser(effects);
  size_t lineNo = 0;
  try {
    for (size_t start = 0; start <= text.size();) {
      size_t end = text.find('\n', start);
      if (end == std::string_view::npos) end = text.size();
      std::string_view line = text.substr(start, end - start);
      if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
      parser.statement(++lineNo, line, tour);
      start = end + 1;
    }
    parser.finish(tour);
    if (tour.stops.empty()) throw Bad{1, 1, "the tour has no stops"};
  } catch (const Bad& b) {
    error = file + ":" + std::to_string(b.line) + ":" + std::to_string(b.column) + ": " + b.what;
    tour = {};
    return false;
  }
  return true;
}

bool loadTour(const std::filesystem::path& path, std::span<const char* const> effects, Tour& tour, std::string& error) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (!ec && size > kMaxTourBytes) {
    error = path.string() + ": larger than 1 MiB, not a tour file";
    return false;
  }
  std::vector<uint8_t> bytes;
  if (!readFile(path, bytes, error)) return false;
  return parseTour({reinterpret_cast<const char*>(bytes.data()), bytes.size()}, path.string(), effects, tour, error);
}

namespace {

constexpr int kArcSamples = 64;  // per spline segment, for the arc-length table

double smoothstep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3.0 - 2.0 * x);
}

glm::vec3 mix(const glm::vec3& a, const glm::vec3& b, double t) { return a + (b - a) * static_cast<float>(t); }

// One centripetal Catmull-Rom segment from p1 to p2 (Barry and Goldman's pyramid), f in [0, 1].
glm::vec3 catmullRom(const glm::vec3& p0, const glm::vec3& p1, const glm::vec3& p2, const glm::vec3& p3, double f) {
  const auto knot = [](const glm::vec3& a, const glm::vec3& b) { return std::max(std::sqrt(static_cast<double>(glm::length(b - a))), 1e-4); };
  if (glm::length(p2 - p1) < 1e-6f) return p1;
  const double t0 = 0.0, t1 = knot(p0, p1), t2 = t1 + knot(p1, p2), t3 = t2 + knot(p2, p3);
  const double t = t1 + f * (t2 - t1);
  const glm::vec3 a1 = mix(p0, p1, (t - t0) / (t1 - t0));
  const glm::vec3 a2 = mix(p1, p2, (t - t1) / (t2 - t1));
  const glm::vec3 a3 = mix(p2, p3, (t - t2) / (t3 - t2));
  const glm::vec3 b1 = mix(a1, a2, (t - t0) / (t2 - t0));
  const glm::vec3 b2 = mix(a2, a3, (t - t1) / (t3 - t1));
  return mix(b1, b2, (t - t1) / (t2 - t1));
}

}  // namespace

TourPath::TourPath(const Tour& tour) : tour_(tour) {
  const size_t n = tour_.stops.size();
  for (const TourStop& s : tour_.stops) {
    points_.insert(points_.end(), s.via.begin(), s.via.end());
    points_.push_back(s.eye);
    stopPoint_.push_back(points_.size() - 1);
  }
  double t = 0.0;
  for (size_t i = 0; i < n; ++i) {
    const TourStop& s = tour_.stops[i];
    Flight f{stopPoint_[(i + n - 1) % n], s.via.size() + 1, {0.0}};
    glm::vec3 last = spline(static_cast<double>(f.firstPoint));
    for (size_t k = 1; k <= f.segments * kArcSamples; ++k) {
      const glm::vec3 p = spline(static_cast<double>(f.firstPoint) + static_cast<double>(k) / kArcSamples);
      f.arc.push_back(f.arc.back() + glm::length(p - last));
      last = p;
    }
    flights_.push_back(std::move(f));
    dwellStart_.push_back(t);
    t += s.dwell + (i + 1 < n ? tour_.stops[i + 1].travel : 0.0);
  }
  duration_ = t + tour_.stops[0].travel;
}

glm::vec3 TourPath::spline(double u) const {
  const size_t m = points_.size();
  const double wrapped = std::fmod(std::fmod(u, static_cast<double>(m)) + static_cast<double>(m), static_cast<double>(m));
  const size_t k = std::min(static_cast<size_t>(wrapped), m - 1);
  const auto p = [&](size_t i) { return points_[i % m]; };
  return catmullRom(p(k + m - 1), p(k), p(k + 1), p(k + 2), wrapped - static_cast<double>(k));
}

glm::vec3 TourPath::flightPosition(const Flight& f, double fraction) const {
  const double total = f.arc.back();
  if (total <= 0.0) return spline(static_cast<double>(f.firstPoint));
  const double s = smoothstep(fraction) * total;
  const size_t j = std::min(static_cast<size_t>(std::upper_bound(f.arc.begin(), f.arc.end(), s) - f.arc.begin()), f.arc.size() - 1);
  const size_t i = j == 0 ? 0 : j - 1;
  const double span = f.arc[j] - f.arc[i];
  const double local = span > 0.0 ? (s - f.arc[i]) / span : 0.0;
  return spline(static_cast<double>(f.firstPoint) + (static_cast<double>(i) + local) / kArcSamples);
}

double TourPath::showcase(size_t stop) const {
  const TourStop& s = tour_.stops[stop];
  return dwellStart_[stop] + (s.compare.empty() ? 0.5 : 0.75) * s.dwell;
}

TourPose TourPath::at(double seconds) const {
  double t = std::fmod(seconds, duration_);
  if (t < 0.0) t += duration_;
  const size_t n = tour_.stops.size();
  size_t i = n - 1;
  while (i > 0 && t < dwellStart_[i]) --i;
  const TourStop& s = tour_.stops[i];
  const double local = t - dwellStart_[i];
  TourPose pose;
  if (local < s.dwell) {  // at stop i
    pose.stop = static_cast<int>(i);
    pose.dwelling = true;
    pose.eye = s.eye;
    pose.look = s.turn ? mix(s.look, *s.turn, smoothstep(local / s.dwell)) : s.look;
    pose.switches = s.switches;
    pose.counts = s.counts;
    double phase = local, length = s.dwell;
    pose.label = s.label;
    if (!s.compare.empty()) {  // two halves, each with its own fade
      const bool on = local >= 0.5 * s.dwell;
      length = 0.5 * s.dwell;
      phase = on ? local - length : local;
      pose.label += on ? ": on" : ": off";
      pose.switches.emplace_back(s.compare, on);
    }
    const double fade = std::min(0.6, length / 4.0);
    pose.labelAlpha = static_cast<float>(std::clamp(std::min(phase, length - phase) / fade, 0.0, 1.0));
    return pose;
  }
  const size_t next = (i + 1) % n;  // flying from stop i to the next
  const TourStop& to = tour_.stops[next];
  const double fraction = (local - s.dwell) / to.travel;
  pose.stop = static_cast<int>(next);
  pose.eye = flightPosition(flights_[next], fraction);
  pose.look = mix(s.turn ? *s.turn : s.look, to.look, smoothstep(fraction));
  return pose;
}

double advanceTourClock(double t, double elapsed, double duration) {
  return std::fmod(t + std::clamp(elapsed, 0.0, kMaxTourStep), duration);
}

std::vector<std::string> strayingPoses(const Tour& tour, const TourPath& path, glm::vec3 lo, glm::vec3 hi,
                                       std::span<const glm::vec4> spheres, float margin) {
  std::vector<std::string> lines;
  std::set<std::pair<int, bool>> told;  // (stop, dwelling): one line each
  const auto fmt = [](double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.2f", v);
    return std::string(b);
  };
  const int samples = static_cast<int>(std::ceil(path.duration() * 240.0));
  for (int k = 0; k < samples; ++k) {
    const double t = k / 240.0;
    const TourPose pose = path.at(t);
    const glm::vec3 e = pose.eye;
    std::string what;
    if (!glm::all(glm::greaterThan(e, lo + margin)) || !glm::all(glm::lessThan(e, hi - margin))) what = "outside the room";
    for (size_t i = 0; i < spheres.size() && what.empty(); ++i)
      if (glm::length(e - glm::vec3(spheres[i])) <= spheres[i].w + margin) what = "inside object " + std::to_string(i) + "'s bounding sphere";
    if (what.empty() || !told.insert({pose.stop, pose.dwelling}).second) continue;
    const std::string& name = tour.stops[static_cast<size_t>(pose.stop)].name;
    lines.push_back((pose.dwelling ? "stop '" + name + "'" : "the flight to stop '" + name + "'") + " puts the eye " + what + " at " +
                    fmt(t) + " s (" + fmt(e.x) + " " + fmt(e.y) + " " + fmt(e.z) + ")");
  }
  return lines;
}

}  // namespace ew
