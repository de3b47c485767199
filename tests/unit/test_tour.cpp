// The tour: its parser against bad input (each message names the line and column), the time
// mapping, and the path: continuous in position and view direction, through every stop, and, for
// the museum's own tour, inside the room and outside every object's bounding sphere.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "renderer.hpp"
#include "tour.hpp"

#ifdef EDELWEISS_ASSET_DIR
#include "gltf_scene.hpp"
#endif

namespace ew {
namespace {

const char* kTwoStops = R"(# a comment
stop first
  label The first stop
  eye 0 1.5 4
  look 0 1 0
  dwell 2
  travel 3
stop second   # trailing comment
  label Second
  eye 4 1.5 0
  look 0 1 0
  turn 0 1 -4
  via 3 1.5 3
  set bloom off
  compare shadows
  counts
  dwell 4
  travel 2.5
)";

Tour parse(const std::string& text) {
  Tour tour;
  std::string error;
  EXPECT_TRUE(parseTour(text, "t.txt", kEffectNames, tour, error)) << error;
  return tour;
}

TEST(TourParser, ReadsEveryField) {
  const Tour t = parse(kTwoStops);
  ASSERT_EQ(t.stops.size(), 2u);
  const TourStop& a = t.stops[0];
  EXPECT_EQ(a.name, "first");
  EXPECT_EQ(a.label, "The first stop");
  EXPECT_EQ(a.eye, glm::vec3(0, 1.5f, 4));
  EXPECT_EQ(a.dwell, 2.0);
  EXPECT_EQ(a.travel, 3.0);
  EXPECT_FALSE(a.turn);
  const TourStop& b = t.stops[1];
  ASSERT_TRUE(b.turn);
  EXPECT_EQ(*b.turn, glm::vec3(0, 1, -4));
  ASSERT_EQ(b.via.size(), 1u);
  EXPECT_EQ(b.via[0], glm::vec3(3, 1.5f, 3));
  ASSERT_EQ(b.switches.size(), 1u);
  EXPECT_EQ(b.switches[0], std::make_pair(std::string("bloom"), false));
  EXPECT_EQ(b.compare, "shadows");
  EXPECT_FALSE(a.counts);
  EXPECT_TRUE(b.counts);
  EXPECT_EQ(t.find("second"), &t.stops[1]);
  EXPECT_EQ(t.find("third"), nullptr);
}

TEST(TourParser, TakesWindowsLineEndsAByteOrderMarkAndDefaults) {
  const Tour t = parse("\xEF\xBB\xBFstop a\r\nlabel A\r\neye 1 2 3\r\nlook 0 0 0\r\n");
  ASSERT_EQ(t.stops.size(), 1u);
  EXPECT_EQ(t.stops[0].label, "A");
  EXPECT_EQ(t.stops[0].dwell, 5.0);
  EXPECT_EQ(t.stops[0].travel, 4.0);
}

struct BadTour {
  const char* text;
  const char* message;  // the whole message after "t.txt:"
};

class TourParserRejects : public testing::TestWithParam<BadTour> {};

TEST_P(TourParserRejects, WithLineAndColumn) {
  Tour tour;
  std::string error;
  EXPECT_FALSE(parseTour(GetParam().text, "t.txt", kEffectNames, tour, error));
  EXPECT_EQ(error, std::string("t.txt:") + GetParam().message);
  EXPECT_TRUE(tour.stops.empty());
}

const char* kStop = "stop a\nlabel A\neye 0 1 2\nlook 0 1 0\n";

INSTANTIATE_TEST_SUITE_P(
    Inputs, TourParserRejects,
    testing::Values(
        BadTour{"", "1:1: the tour has no stops"},
        BadTour{"# only a comment\n\n", "1:1: the tour has no stops"},
        BadTour{"eye 0 0 0\n", "1:1: 'eye' before the first 'stop'"},
        BadTour{"stop a\n  eyes 1 2 3\n", "2:3: unknown statement 'eyes' (stop, label, eye, look, turn, via, dwell, travel, set, compare, counts)"},
        BadTour{"stop a\ncounts yes\n", "2:8: unexpected 'yes' after 'counts'"},
        BadTour{"stop a\ncounts\ncounts\n", "3:1: 'counts' given twice in stop 'a'"},
        BadTour{"stop a\neye 1 2\n", "2:8: 'eye' needs 3 numbers, found 2 values"},
        BadTour{"stop a\neye 1 2 3 4\n", "2:11: unexpected '4' after 'eye'"},
        BadTour{"stop a\nlook 1 x 3\n", "2:8: 'x' is not a number"},
        BadTour{"stop a\nlook 1 2 3e999\n", "2:10: '3e999' is not a number"},
        BadTour{"stop a\nlook 1 nan 3\n", "2:8: 'nan' is not a number"},
        BadTour{"stop a\ndwell 0\n", "2:7: 'dwell' must be more than 0 and at most 600 seconds"},
        BadTour{"stop a\ntravel -1\n", "2:8: 'travel' must be more than 0 and at most 600 seconds"},
        BadTour{"stop a\ndwell 601\n", "2:7: 'dwell' must be more than 0 and at most 600 seconds"},
        BadTour{"stop a\ndwell\n", "2:6: 'dwell' needs a number of seconds, found 0 values"},
        BadTour{"stop a\nset blom on\n", "2:5: unknown effect 'blom' (normal-map, specular-map, parallax, pom, aniso, culling, animation, bloom, shadows)"},
        BadTour{"stop a\nset bloom yes\n", "2:11: 'yes' is neither on nor off"},
        BadTour{"stop a\ncompare\n", "2:8: 'compare' needs an effect, found 0 values"},
        BadTour{"stop a\nlabel\n", "2:6: 'label' needs a text"},
        BadTour{"stop a\nlabel A\nlabel B\n", "3:1: 'label' given twice in stop 'a'"},
        BadTour{"stop\n", "1:5: 'stop' needs a name, found 0 values"},
        BadTour{"stop a.b\n", "1:7: a stop's name has letters, digits, '-' and '_' only"},
        BadTour{"stop a\nlabel A\neye 0 1 2\n", "1:1: stop 'a' has no 'look'"},
        BadTour{"stop a\nlabel A\nlook 0 1 2\n", "1:1: stop 'a' has no 'eye'"},
        BadTour{"stop a\neye 0 1 2\nlook 0 1 0\n", "1:1: stop 'a' has no 'label'"},
        BadTour{"stop a\nlabel A\neye 0 1 2\nlook 0 1 2\n", "1:1: stop 'a' looks at its own eye"},
        BadTour{"stop a\nlabel A\neye 0 1 2\nlook 0 1 0\nturn 0 1 2\n", "1:1: stop 'a' turns to its own eye"},
        BadTour{"stop a\nlabel A\neye 0 1 2\nlook 0 1 0\nstop a\n", "5:6: stop 'a' repeated (first at line 1)"},
        BadTour{"stop a\nlabel A\neye 0 1 2\nlook 0 1 0\nstop b\nlabel B\n", "5:1: stop 'b' has no 'eye'"},
        BadTour{"stop a\nlabel A\x01\n", "2:8: a control character (byte 1)"}));

TEST(TourParser, RejectsAFileOverOneMebibyte) {
  std::string big(kStop);
  big.append((1 << 20), '#');
  Tour tour;
  std::string error;
  EXPECT_FALSE(parseTour(big, "t.txt", kEffectNames, tour, error));
  EXPECT_EQ(error, "t.txt: larger than 1 MiB, not a tour file");
}

TEST(TourParser, NamesAMissingFile) {
  Tour tour;
  std::string error;
  EXPECT_FALSE(loadTour("/nonexistent-edelweiss/tour.txt", kEffectNames, tour, error));
  EXPECT_NE(error.find("/nonexistent-edelweiss/tour.txt"), std::string::npos) << error;
}

// Every prefix of a valid tour either parses or is rejected with a message; none crashes.
TEST(TourParser, EveryTruncationIsParsedOrNamed) {
  const std::string text = kTwoStops;
  for (size_t n = 0; n < text.size(); ++n) {
    Tour tour;
    std::string error;
    if (!parseTour(text.substr(0, n), "t.txt", kEffectNames, tour, error)) EXPECT_EQ(error.rfind("t.txt:", 0), 0u) << n;
  }
}

TEST(TourPath, MapsTimeToDwellsAndFlights) {
  const Tour t = parse(kTwoStops);
  const TourPath path(t);
  // [dwell first 2][flight to second 2.5][dwell second 4][flight back 3]
  EXPECT_DOUBLE_EQ(path.duration(), 11.5);
  EXPECT_DOUBLE_EQ(path.dwellStart(0), 0.0);
  EXPECT_DOUBLE_EQ(path.dwellStart(1), 4.5);

  TourPose p = path.at(1.0);
  EXPECT_TRUE(p.dwelling);
  EXPECT_EQ(p.stop, 0);
  EXPECT_EQ(p.eye, t.stops[0].eye);
  EXPECT_EQ(p.look, t.stops[0].look);
  EXPECT_EQ(p.label, "The first stop");
  EXPECT_FLOAT_EQ(p.labelAlpha, 1.0f);
  EXPECT_TRUE(p.switches.empty());
  EXPECT_FLOAT_EQ(path.at(0.0).labelAlpha, 0.0f);  // fades in
  EXPECT_NEAR(path.at(0.25).labelAlpha, 0.5f, 1e-5f);  // over min(0.6, dwell / 4) = 0.5 s

  p = path.at(3.0);  // flying to the second stop: no label, no switches
  EXPECT_FALSE(p.dwelling);
  EXPECT_EQ(p.stop, 1);
  EXPECT_TRUE(p.label.empty());
  EXPECT_TRUE(p.switches.empty());

  // The second stop compares shadows: off in the first half, on in the second; bloom is off throughout.
  p = path.at(5.5);
  EXPECT_EQ(p.label, "Second: off");
  ASSERT_EQ(p.switches.size(), 2u);
  EXPECT_EQ(p.switches[0], std::make_pair(std::string("bloom"), false));
  EXPECT_EQ(p.switches[1], std::make_pair(std::string("shadows"), false));
  p = path.at(7.5);
  EXPECT_EQ(p.label, "Second: on");
  EXPECT_EQ(p.switches[1], std::make_pair(std::string("shadows"), true));
  EXPECT_TRUE(p.counts);
  EXPECT_FALSE(path.at(1.0).counts) << "the first stop does not show the counts";
  EXPECT_FALSE(path.at(4.2).counts) << "nor a flight";
  EXPECT_FLOAT_EQ(path.at(6.5).labelAlpha, 0.0f);  // each half fades on its own
  EXPECT_EQ(path.at(6.45).label, "Second: off");   // the switch at exactly half the dwell
  EXPECT_EQ(path.at(6.55).label, "Second: on");
  // The flight back (8.5 s to 11.5 s, the first stop's travel) eases the view from the second
  // stop's turn to the first stop's look with smoothstep of the time fraction: 0.15625 at 1/4.
  const glm::vec3 eased = glm::mix(*t.stops[1].turn, t.stops[0].look, 0.15625f);
  EXPECT_NEAR(glm::length(path.at(8.5 + 0.25 * 3.0).look - eased), 0.0f, 1e-5f);
  // The turn: from look at the dwell's start to turn at its end.
  EXPECT_EQ(path.at(4.5).look, t.stops[1].look);
  EXPECT_NEAR(glm::length(path.at(8.5 - 1e-9).look - *t.stops[1].turn), 0.0f, 1e-4f);
  // The showcase: on, fully labelled.
  EXPECT_DOUBLE_EQ(path.showcase(1), 7.5);
  EXPECT_FLOAT_EQ(path.at(path.showcase(0)).labelAlpha, 1.0f);
  EXPECT_FLOAT_EQ(path.at(path.showcase(1)).labelAlpha, 1.0f) << "the 'on' half of a comparison is labelled too";
  EXPECT_NEAR(path.at(6.75).labelAlpha, 0.5f, 1e-5f);  // and fades in from the half, over min(0.6, 2 / 4) s
  // It loops.
  EXPECT_EQ(path.at(1.0 + 3 * path.duration()).eye, path.at(1.0).eye);
  EXPECT_EQ(path.at(-path.duration() + 1.0).eye, path.at(1.0).eye);
}

TEST(TourPath, PassesThroughItsViaPoints) {
  const Tour t = parse(kTwoStops);
  const TourPath path(t);
  // Control points: first's eye, second's via, second's eye.
  EXPECT_NEAR(glm::length(path.spline(0.0) - t.stops[0].eye), 0.0f, 1e-5f);
  EXPECT_NEAR(glm::length(path.spline(1.0) - t.stops[1].via[0]), 0.0f, 1e-5f);
  EXPECT_NEAR(glm::length(path.spline(2.0) - t.stops[1].eye), 0.0f, 1e-5f);
  EXPECT_NEAR(glm::length(path.spline(3.0) - t.stops[0].eye), 0.0f, 1e-5f);  // closed
  // The flight passes the via point on its way.
  float nearest = 1e9f;
  for (double s = 2.0; s < 4.5; s += 1e-3) nearest = std::min(nearest, glm::length(path.at(s).eye - t.stops[1].via[0]));
  EXPECT_LT(nearest, 0.01f);
}

// The spline is the centripetal Catmull-Rom: against its Hermite form (knot intervals
// |P(i+1) - P(i)|^0.5, the tangents from three chords), written independently of the pyramid.
TEST(TourPath, SplineIsCentripetalCatmullRom) {
  Tour t;
  const glm::vec3 eyes[] = {{0, 1, 0}, {0.3f, 1, 0.2f}, {5, 2, 1}, {6, 1.5f, -3}};  // unevenly spaced
  for (int i = 0; i < 4; ++i) t.stops.push_back({"s" + std::to_string(i), "S", eyes[i], {0, 0, 9}, {}, {}, 1, 1, {}, {}});
  const TourPath path(t);
  const auto hermite = [&](int k, double u) {
    const auto p = [&](int i) { return glm::dvec3(eyes[(i + 4) % 4]); };
    const glm::dvec3 p0 = p(k - 1), p1 = p(k), p2 = p(k + 1), p3 = p(k + 2);
    const double d0 = std::sqrt(glm::length(p1 - p0)), d1 = std::sqrt(glm::length(p2 - p1)), d2 = std::sqrt(glm::length(p3 - p2));
    const glm::dvec3 m1 = ((p1 - p0) / d0 - (p2 - p0) / (d0 + d1) + (p2 - p1) / d1) * d1;
    const glm::dvec3 m2 = ((p2 - p1) / d1 - (p3 - p1) / (d1 + d2) + (p3 - p2) / d2) * d1;
    const double u2 = u * u, u3 = u2 * u;
    return (2 * u3 - 3 * u2 + 1) * p1 + (u3 - 2 * u2 + u) * m1 + (-2 * u3 + 3 * u2) * p2 + (u3 - u2) * m2;
  };
  for (int k = 0; k < 4; ++k)
    for (double u : {0.1, 0.37, 0.5, 0.9}) {
      const glm::dvec3 expected = hermite(k, u);
      EXPECT_NEAR(glm::length(glm::dvec3(path.spline(k + u)) - expected), 0.0, 1e-5) << "segment " << k << " at " << u;
    }
}

// Position and view direction step by little over a small time step everywhere: no jump, no flip.
void expectContinuous(const TourPath& path, double dt, float maxStep, float maxTurnDegrees) {
  TourPose last = path.at(0.0);
  for (double t = dt; t <= path.duration() + 1e-9; t += dt) {
    const TourPose p = path.at(t);
    EXPECT_LT(glm::length(p.eye - last.eye), maxStep) << "at " << t << " s";
    const glm::vec3 a = glm::normalize(last.look - last.eye), b = glm::normalize(p.look - p.eye);
    EXPECT_LT(glm::degrees(std::acos(std::clamp(glm::dot(a, b), -1.0f, 1.0f))), maxTurnDegrees) << "at " << t << " s";
    last = p;
    if (testing::Test::HasFailure()) return;
  }
}

TEST(TourPath, IsContinuousInPositionAndDirection) {
  const TourPath path(parse(kTwoStops));
  expectContinuous(path, 1e-3, 0.02f, 1.0f);
  // And comes to rest at each stop: the flight's speed eases to zero at both ends.
  const double arrive = path.dwellStart(1);
  EXPECT_LT(glm::length(path.at(arrive - 1e-3).eye - path.at(arrive).eye), 1e-4f);
  EXPECT_LT(glm::length(path.at(2.0 + 1e-3).eye - path.at(2.0).eye), 1e-4f);
}

// The museum's own tour.
Tour museumTour() {
  Tour tour;
  std::string error;
  EXPECT_TRUE(loadTour(EDELWEISS_TOUR_FILE, kEffectNames, tour, error)) << error;
  return tour;
}

TEST(MuseumTour, HasAStopPerEffectAndLastsOneToTwoMinutes) {
  const Tour tour = museumTour();
  const TourPath path(tour);
  EXPECT_GE(path.duration(), 60.0);
  EXPECT_LE(path.duration(), 120.0);
  std::set<std::string> names;
  for (const TourStop& s : tour.stops) names.insert(s.name);
  for (const char* stop : {"bloom", "shadows", "normal-mapping", "specular", "parallax", "pom", "animation", "instancing",
                           "culling", "aniso"})
    EXPECT_TRUE(names.count(stop)) << stop;
  // Each switchable effect is compared at its stop (culling and instancing show counts instead).
  std::set<std::string> compared;
  for (const TourStop& s : tour.stops) compared.insert(s.compare);
  for (const char* effect : {"bloom", "shadows", "normal-map", "specular-map", "parallax", "pom", "animation", "aniso"})
    EXPECT_TRUE(compared.count(effect)) << effect;
  for (const char* stop : {"instancing", "culling"}) EXPECT_TRUE(tour.find(stop)->counts) << stop << " shows the counts headless";
  expectContinuous(path, 1.0 / 240.0, 0.1f, 2.0f);
}

#ifdef EDELWEISS_ASSET_DIR
// The camera never leaves the hall or enters an object: every moment of the tour, sampled at
// 240 Hz, is inside the room's box (by more than the near plane) and outside every object's
// bounding sphere.
TEST(MuseumTour, KeepsToTheRoomAndOutOfTheStatues) {
  SceneData data;
  std::string error;
  ASSERT_TRUE(loadGltfScene(std::filesystem::path(EDELWEISS_ASSET_DIR) / "museum.gltf", {}, data, error)) << error;
  Aabb room{glm::vec3(1e9f), glm::vec3(-1e9f)};  // the union of the shell's floor, walls and ceiling
  std::vector<BoundingSphere> objects;
  for (const InstanceData& inst : data.instances)
    for (const PrimitiveData& prim : data.meshes[static_cast<size_t>(inst.mesh)].primitives) {
      if (data.meshes[static_cast<size_t>(inst.mesh)].roomShell) {
        room.min = glm::min(room.min, glm::vec3(inst.world * glm::vec4(prim.box.min, 1.0f)));
        room.max = glm::max(room.max, glm::vec3(inst.world * glm::vec4(prim.box.max, 1.0f)));
        continue;
      }
      objects.push_back(placeBounds(prim.bounds, prim.box, inst.world));
    }
  ASSERT_GT(room.max.x - room.min.x, 10.0f) << "no room shell in the museum";
  ASSERT_GE(objects.size(), 13u);
  const Tour tour = museumTour();
  const TourPath path(tour);
  std::vector<glm::vec4> spheres;
  for (const BoundingSphere& o : objects) spheres.emplace_back(o.center, o.radius);
  const float margin = 0.1f;  // the camera's near plane is 0.05 m
  for (const std::string& line : strayingPoses(tour, path, room.min, room.max, spheres, margin)) ADD_FAILURE() << line;
  // The check itself: a stop moved out through the wall, and one into the raptor's sphere.
  Tour stray = tour;
  stray.stops[2].eye.z = room.max.z + 1.0f;
  stray.stops[4].eye = objects[0].center;
  const std::vector<std::string> lines = strayingPoses(stray, TourPath(stray), room.min, room.max, spheres, margin);
  ASSERT_GE(lines.size(), 2u);
  const auto said = [&](const std::string& s) {
    return std::any_of(lines.begin(), lines.end(), [&](const std::string& l) { return l.find(s) != std::string::npos; });
  };
  EXPECT_TRUE(said("stop '" + stray.stops[2].name + "' puts the eye outside the room"));
  EXPECT_TRUE(said("stop '" + stray.stops[4].name + "' puts the eye inside object 0's bounding sphere"));
}
#endif

// The window's clock: real time a frame, but a stall moves it half a second at most; it loops.
TEST(TourClock, AStallDoesNotSkipTheTour) {
  EXPECT_DOUBLE_EQ(advanceTourClock(2.0, 0.1, 60.0), 2.1);
  EXPECT_DOUBLE_EQ(advanceTourClock(2.0, 8.0, 60.0), 2.0 + kMaxTourStep) << "the first frame's compiles took 8 s";
  EXPECT_NEAR(advanceTourClock(59.9, 0.2, 60.0), 0.1, 1e-9) << "it loops";
  EXPECT_DOUBLE_EQ(advanceTourClock(2.0, -1.0, 60.0), 2.0) << "a clock that went back moves nothing";
}

}  // namespace
}  // namespace ew
