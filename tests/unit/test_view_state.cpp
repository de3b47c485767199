// The debug views' state as the window's keys and its panel change it (ViewState in
// debug_views/inspector.hpp): both go through the same five functions, so a key and the panel's
// matching choice leave the same state. Checked here against the behaviour the keys had before
// the panel (V through the views and then none, G grid, C split with the first view when none),
// and the panel's list, grid and split boxes; no window needed.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "debug_views/inspector.hpp"

namespace ew {
namespace {

using Layout = ViewState::Layout;
const std::vector<std::string> kNames = {"GBuffer.Albedo", "GBuffer.Normal", "GBuffer.Depth:linear", "Tonemap.LDR"};

TEST(ViewState, VStepsThroughTheViewsThenNoneAndRoundAgain) {
  ViewState s;
  EXPECT_EQ(s.index(kNames), -1);
  std::vector<std::string> seen;
  for (int i = 0; i < 6; ++i) {
    s.step(kNames, 1);
    seen.push_back(s.view);
  }
  EXPECT_EQ(seen, (std::vector<std::string>{"GBuffer.Albedo", "GBuffer.Normal", "GBuffer.Depth:linear", "Tonemap.LDR", "", "GBuffer.Albedo"}));
  s.step(kNames, -1);  // Shift+V: back to none, then the last
  EXPECT_EQ(s.view, "");
  s.step(kNames, -1);
  EXPECT_EQ(s.view, "Tonemap.LDR");
  EXPECT_EQ(s.index(kNames), 3);
  s.step({}, 1);  // no views yet (before the first frame): none
  EXPECT_EQ(s.view, "");
  s.view = "GBuffer.Normal:g*2";  // --view of a TEXTURE:MODE the list lacks: V goes to the first
  EXPECT_EQ(s.index(kNames), -1);
  s.step(kNames, 1);
  EXPECT_EQ(s.view, "GBuffer.Albedo");
}

TEST(ViewState, ThePanelsChoiceIsTheViewShown) {
  ViewState s;
  s.choose(kNames, 2);
  EXPECT_EQ(s.view, "GBuffer.Depth:linear");
  EXPECT_EQ(s.index(kNames), 2);
  EXPECT_EQ(s.layout, Layout::Single);
  s.choose(kNames, -1);  // "final image"
  EXPECT_EQ(s.view, "");
  EXPECT_EQ(s.index(kNames), -1);
  s.setGrid(true);  // a choice in the grid leaves it, so the choice shows
  s.choose(kNames, 1);
  EXPECT_EQ(s.layout, Layout::Single);
  EXPECT_EQ(s.view, "GBuffer.Normal");
  s.choose(kNames, 99);  // out of the list: none
  EXPECT_EQ(s.view, "");
}

TEST(ViewState, GridAndSplitAsTheKeysAndTheBoxesSetThem) {
  ViewState s;
  s.setSplit(true, kNames);  // C with no view: the first beside the final image
  EXPECT_EQ(s.layout, Layout::Split);
  EXPECT_EQ(s.view, "GBuffer.Albedo");
  s.step(kNames, 1);  // V keeps the split
  EXPECT_EQ(s.layout, Layout::Split);
  EXPECT_EQ(s.view, "GBuffer.Normal");
  s.setGrid(true);  // G: the grid replaces the split; the view is kept for later
  EXPECT_EQ(s.layout, Layout::Grid);
  s.setSplit(false, kNames);  // unticking split while the grid shows changes nothing
  EXPECT_EQ(s.layout, Layout::Grid);
  s.setGrid(false);
  EXPECT_EQ(s.layout, Layout::Single);
  EXPECT_EQ(s.view, "GBuffer.Normal");
  s.setSplit(true, kNames);
  s.choose(kNames, -1);  // the final image beside itself is no split
  EXPECT_EQ(s.layout, Layout::Single);
  s.setSplit(true, {});  // nothing to show beside the frame: no split
  EXPECT_EQ(s.layout, Layout::Single);
  s.choose(kNames, 3);
  s.setSplit(true, kNames);
  s.step(kNames, 1);  // V past the last view: none, and so no split
  EXPECT_EQ(s.view, "");
  EXPECT_EQ(s.layout, Layout::Single);
}

// V and choosing the list's next entry in the panel give the same state, split or not, at
// every step of two rounds through the list (the split comes and goes with C).
TEST(ViewState, VAndThePanelsNextEntryAgree) {
  ViewState keys, panel;
  for (int round = 0; round < 12; ++round) {
    keys.step(kNames, 1);
    panel.choose(kNames, (panel.index(kNames) + 2) % static_cast<int>(kNames.size() + 1) - 1);  // "final image" is entry -1
    ASSERT_EQ(keys.view, panel.view) << round;
    ASSERT_EQ(keys.layout, panel.layout) << round;
    if (round % 3 == 1)
      for (ViewState* s : {&keys, &panel}) s->setSplit(s->layout != Layout::Split, kNames);
  }
}

}  // namespace
}  // namespace ew
