// The receiver arrangement's joins of gaps between trace ends (dm/arrangement.cpp, closeGaps;
// tol::kTraceGap): faces are counted on a unit square with traces that miss each other by less than the
// join distance, by more, or overshoot each other.
#include <gtest/gtest.h>

#include <algorithm>

#include "dm/arrangement.h"

namespace penumbra {
namespace {

const std::vector<Vec2> kSquare{{0, 0}, {1, 0}, {1, 1}, {0, 1}};
constexpr double kWeld = 1e-9;
constexpr double kClose = 1e-6;

double totalArea(const ReceiverArrangement& ra) {
  double a = 0;
  for (const DmFace2& f : ra.faces) a += f.area;
  return a;
}

// Two traces across the square that should meet at (0.5, 0.5) and miss each other by 3e-7 (an EEE
// polyline's end and the next curve's start, each to its own tolerance): without the join the square is
// one face (the face leaks round the gap); with it, two.
TEST(DmArrangement, TwoDanglingEndsCloserThanTheGapAreJoined) {
  const std::vector<DmSegment2> segs{{{0, 0.5}, {0.5, 0.5}, 1}, {{0.5 + 3e-7, 0.5}, {1, 0.5}, 2}};
  const ReceiverArrangement open = buildReceiverArrangement(kSquare, segs, kWeld, 0);
  const ReceiverArrangement closed = buildReceiverArrangement(kSquare, segs, kWeld, kClose);
  EXPECT_EQ(open.faces.size(), 1u);
  EXPECT_EQ(open.closedGaps, 0);
  ASSERT_EQ(closed.faces.size(), 2u);
  EXPECT_EQ(closed.closedGaps, 1);
  // The join carries both traces' generators; the faces are the two halves
  EXPECT_NEAR(closed.faces[0].area, 0.5, 1e-12);
  EXPECT_NEAR(closed.faces[1].area, 0.5, 1e-12);
  bool joinFound = false;
  for (const DmEdge2& e : closed.edges)
    if (e.a[0] > 0.5 - 1e-9 && e.b[0] > 0.5 - 1e-9 && e.a[0] < 0.5 + 4e-7 && e.b[0] < 0.5 + 4e-7)
      joinFound = joinFound || (e.generators.size() == 2);
  EXPECT_TRUE(joinFound);
}

// Farther apart than the join distance: a real opening, left open.
TEST(DmArrangement, EndsFartherApartThanTheGapStayOpen) {
  const std::vector<DmSegment2> segs{{{0, 0.5}, {0.5, 0.5}, 1}, {{0.5 + 3e-6, 0.5}, {1, 0.5}, 2}};
  const ReceiverArrangement ra = buildReceiverArrangement(kSquare, segs, kWeld, kClose);
  EXPECT_EQ(ra.faces.size(), 1u);
  EXPECT_EQ(ra.closedGaps, 0);
}

// A dangling end 2e-7 short of a trace that spans the square (an EEE curve running into an EV line it
// nearly follows, stress seed 584) is continued through it: three faces instead of two, areas summing.
TEST(DmArrangement, DanglingEndNearATraceIsContinuedThroughIt) {
  const std::vector<DmSegment2> segs{{{0.5, 0}, {0.5, 1}, 1}, {{0, 0.25}, {0.5 - 2e-7, 0.25}, 2}};
  const ReceiverArrangement open = buildReceiverArrangement(kSquare, segs, kWeld, 0);
  const ReceiverArrangement closed = buildReceiverArrangement(kSquare, segs, kWeld, kClose);
  EXPECT_EQ(open.faces.size(), 2u);
  ASSERT_EQ(closed.faces.size(), 3u);
  EXPECT_EQ(closed.closedGaps, 1);
  EXPECT_NEAR(totalArea(closed), 1, 1e-12);
  std::vector<double> areas;
  for (const DmFace2& f : closed.faces) areas.push_back(f.area);
  std::sort(areas.begin(), areas.end());
  EXPECT_NEAR(areas[0], 0.125, 1e-6);  // the quarter below the short trace, to the join's 2e-7 × 0.25
  EXPECT_NEAR(areas[1], 0.375, 1e-6);
  EXPECT_NEAR(areas[2], 0.5, 1e-12);
}

// Overshooting ends (trace ends are extended past the events they end on) are not gaps: two traces that
// cross near their ends, and an end just past a trace it crosses, add no join and no sliver face.
TEST(DmArrangement, EndsOvershootingACrossedTraceAreNotJoined) {
  const std::vector<DmSegment2> crossing{{{0, 0.5}, {0.5 + 2e-7, 0.5}, 1}, {{0.5, 0}, {0.5, 0.5 + 2e-7}, 2}};
  const ReceiverArrangement a = buildReceiverArrangement(kSquare, crossing, kWeld, kClose);
  EXPECT_EQ(a.closedGaps, 0);
  EXPECT_EQ(a.faces.size(), 2u);  // the quarter (0,0.5)×... cut off by both traces, and the rest
  const std::vector<DmSegment2> past{{{0.5, 0}, {0.5, 1}, 1}, {{0, 0.25}, {0.5 + 2e-7, 0.25}, 2}};
  const ReceiverArrangement b = buildReceiverArrangement(kSquare, past, kWeld, kClose);
  EXPECT_EQ(b.closedGaps, 0);
  EXPECT_EQ(b.faces.size(), 3u);
}

}  // namespace
}  // namespace penumbra
