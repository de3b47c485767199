// The museum tour: a small text file of stops (assets/tour.txt), the camera path through them and
// the clock that turns a time in the tour into a camera, a label and the effect switches.
//
// The path is a closed centripetal Catmull-Rom spline through every stop's eye (and the `via`
// points before it): centripetal, because it neither loops nor overshoots at unevenly spaced
// points, so a flight between two statues stays between them. The tour is a loop of
// [dwell 0][flight to 1][dwell 1] ... [dwell n-1][flight to 0]. A flight runs along the spline at
// a speed eased by smoothstep over its arc length, so the camera starts and stops at rest and its
// position and view direction are continuous everywhere; during a dwell it stands still and turns,
// if the stop says so, from `look` to `turn`.
//
// The file, one statement per line ('#' starts a comment):
//   stop NAME              a new stop (NAME: letters, digits, '-' and '_')
//   label TEXT             the effect's name, faded in during the dwell (the rest of the line)
//   eye X Y Z              where the camera stands (metres)
//   look X Y Z             what it looks at
//   turn X Y Z             optional: what it looks at when the dwell ends
//   via X Y Z              optional, repeatable: a control point on the flight into this stop
//   dwell SECONDS          how long the camera stays (default 5)
//   travel SECONDS         how long the flight into this stop takes (default 4; the first stop's is the
//                          flight back from the last stop)
//   set EFFECT on|off      a switch during this stop's dwell (the others as the user set them)
//   compare EFFECT         the dwell's first half with EFFECT off, the second with it on
//   counts                 the overlay shows the drawn and culled instances, the draw calls and the
//                          texture memory during the dwell (the window shows them everywhere; the
//                          headless tour and the contact sheet only here, where they are the effect)
#pragma once
#include <glm/glm.hpp>

#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace ew {

struct TourStop {
  std::string name, label;
  glm::vec3 eye{0.0f}, look{0.0f};
  std::optional<glm::vec3> turn;
  std::vector<glm::vec3> via;
  double dwell = 5.0, travel = 4.0;
  std::vector<std::pair<std::string, bool>> switches;  // in file order
  std::string compare;                                 // empty: none
  bool counts = false;
};

struct Tour {
  std::vector<TourStop> stops;
  const TourStop* find(std::string_view name) const;
};

// Parses a tour; `file` names it in messages ("FILE:LINE:COLUMN: what is wrong"). `effects` lists
// the switch names that `set` and `compare` accept.
bool parseTour(std::string_view text, const std::string& file, std::span<const char* const> effects, Tour& tour,
               std::string& error);
bool loadTour(const std::filesystem::path& path, std::span<const char* const> effects, Tour& tour, std::string& error);

// Where the tour is at one moment.
struct TourPose {
  glm::vec3 eye{0.0f}, look{0.0f};
  int stop = 0;           // the stop dwelt at, or flown to
  bool dwelling = false;
  std::string label;      // with ": off" / ": on" during a comparison
  float labelAlpha = 0.0f;
  bool counts = false;    // dwelling at a stop that shows the counts
  std::vector<std::pair<std::string, bool>> switches;  // to apply on top of the user's
};

class TourPath;

// The window's tour clock after a frame that took `elapsed` seconds, looping at `duration`: it
// moves at most kMaxTourStep a frame, so a stall (shader compiles on a loaded llvmpipe took
// seconds) does not skip part of the tour.
constexpr double kMaxTourStep = 0.5;
double advanceTourClock(double t, double elapsed, double duration);

// Where the camera leaves the box [lo, hi] shrunk by `margin`, or comes within `margin` of a
// sphere (xyz its centre, w its radius): one line for the first such moment of each dwell and
// flight that does, naming the stop, the time and the eye; none when the path keeps to the room.
// Sampled at 240 Hz.
std::vector<std::string> strayingPoses(const Tour& tour, const TourPath& path, glm::vec3 lo, glm::vec3 hi,
                                       std::span<const glm::vec4> spheres, float margin);

class TourPath {
public:
  explicit TourPath(const Tour& tour);  // the tour must have at least one stop
  double duration() const { return duration_; }
  double dwellStart(size_t stop) const { return dwellStart_[stop]; }
  size_t stops() const { return tour_.stops.size(); }
  // `seconds` wraps around the loop.
  TourPose at(double seconds) const;
  // The moment a stop shows its effect best, switched on and labelled: the middle of the dwell,
  // or of its second half in a comparison. The contact sheet and the goldens use it.
  double showcase(size_t stop) const;
  // The spline through the control points, u in [0, controlPoints) (segment k + fraction).
  glm::vec3 spline(double u) const;

private:
  struct Flight {
    size_t firstPoint;    // the control point it leaves from (the previous stop's eye)
    size_t segments;      // spline segments it spans (1 + the stop's via points)
    std::vector<double> arc;  // cumulative arc length at kArcSamples steps per segment
  };
  glm::vec3 flightPosition(const Flight& f, double fraction) const;

  Tour tour_;
  std::vector<glm::vec3> points_;  // closed: the last joins the first
  std::vector<size_t> stopPoint_;  // each stop's eye among points_
  std::vector<Flight> flights_;    // flights_[i]: into stop i
  std::vector<double> dwellStart_;
  double duration_ = 0.0;
};

}  // namespace ew
