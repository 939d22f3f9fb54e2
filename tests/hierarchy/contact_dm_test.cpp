// The discontinuity mesh of contact-split scenes (hierarchy/contact.h then dm/): every study meshes the
// scene with its receivers split along hidden footprints for its exact direct image, and the pieces of a
// split receiver share the input polygon's edges, cut at points computed in doubles. Literal scenes from
// the stress corpus run with `--contact-split true` (scripts/stress/run.py --commands dm_split).
#include <gtest/gtest.h>

#include "hierarchy/contact.h"
#include "support/build_scene.h"
#include "support/built_dm.h"

namespace penumbra {
namespace {

using testing::addMaterial;
using testing::addPolygon;

// Stress seed 35 (rotated grid), reduced to seven polygons: a table top's side and underside, the tops of
// two legs lying against the underside (so the underside is split along their footprints) and a third
// leg's side, a wall. The underside's pieces have edges on the input polygon's edges, so the visible part
// of the light is bounded along one line by two collinear segments: the mesh named the boundary by one
// segment and the oracle by the other, and the meeting point of the two was a vertex for one of them
// only. The check counted such points as label-only mismatches (same form factor to 1e-15); it now names
// occluder edges by their line (DmCheckResult::collinearEquivalentPoints).
TEST(ContactSplitDm, CollinearPiecesOfASplitReceiverNameOneBoundary) {
  Built b;
  Scene& s = b.scene;
  const int lamp = addMaterial(s, Rgb(0), Rgb(100));
  const int wall = addMaterial(s, Rgb(0.7));
  const int box = addMaterial(s, Rgb(0.5, 0.4, 0.3));
  addPolygon(s, {{6.546685750274774, 2.6722473102520317, 23.75}, {2.6722473102520317, -6.546685750274774, 23.75},
                 {-6.546685750274774, -2.6722473102520317, 23.75}, {-2.6722473102520317, 6.546685750274774, 23.75}}, lamp);
  addPolygon(s, {{15.514895525563762, 11.106327783333317, 6.25}, {20.124362055827163, 9.1691085633219451, 6.25},
                 {20.124362055827163, 9.1691085633219451, 7.5}, {15.514895525563762, 11.106327783333317, 7.5}}, box);
  addPolygon(s, {{20.124362055827163, 9.1691085633219451, 6.25}, {15.514895525563762, 11.106327783333317, 6.25},
                 {17.452114745575134, 15.715794313596721, 6.25}, {22.061581275838535, 13.778575093585349, 6.25}}, box);
  addPolygon(s, {{20.424909838269841, 13.110513266022341, 0}, {21.577276470835692, 12.626208461019498, 0},
                 {21.577276470835692, 12.626208461019498, 6.25}, {20.424909838269841, 13.110513266022341, 6.25}}, box);
  addPolygon(s, {{20.608666860830009, 10.321475195887796, 6.25}, {19.456300228264158, 10.805780000890639, 6.25},
                 {18.971995423261315, 9.653413368324788, 6.25}, {20.124362055827163, 9.1691085633219451, 6.25}}, box);
  addPolygon(s, {{17.151566963132456, 11.774389610896325, 6.25}, {15.999200330566605, 12.258694415899168, 6.25},
                 {15.514895525563762, 11.106327783333317, 6.25}, {16.667262158129613, 10.622022978330474, 6.25}}, box);
  addPolygon(s, {{5.2603865923536173, 22.19551380119384, 27.5}, {-12.174586387748722, -19.289684971176786, 27.5},
                 {-12.174586387748722, -19.289684971176786, 0}, {5.2603865923536173, 22.19551380119384, 0}}, wall);
  ContactSplitStats stats;
  s = splitContactFootprints(s, {}, &stats);
  ASSERT_GE(stats.receiversSplit, 1);  // the underside, along the legs' tops
  b.build();
  const DmCheckResult r = checkPrintingMismatches(b, 16);
  EXPECT_EQ(r.mismatchedPoints, 0u);
  // The case this test is about occurs: points where only the naming of collinear segments differs
  EXPECT_GT(r.collinearEquivalentPoints, 0u);
  EXPECT_GT(r.points, 100u);
}

// Stress seed 184 (rotated grid, scale 1000), reduced to four polygons: a box whose top lies in a flush
// light's plane and overlaps the light's edge. The contact split cuts the light along the box top's
// outline (the part over the box emits into it), so a light piece's edge and the box side's top edge are
// one line, and the piece's corner lies on that edge: the mesh named the corner as the crossing of the box
// edge with one light edge, the oracle as the light vertex (9.9 % of the floor's area in label-only
// points, the form factors equal to 3e-15).
TEST(ContactSplitDm, LightPieceSharingABoxTopEdgeNamesOneCorner) {
  Built b;
  Scene& s = b.scene;
  const int lamp = addMaterial(s, Rgb(0), Rgb(100));
  const int floor = addMaterial(s, Rgb(0.6));
  const int box = addMaterial(s, Rgb(0.5, 0.4, 0.3));
  addPolygon(s, {{2508.3479062721822, 456.27927971798158, 1875}, {2646.5136073739732, 107.66023399751245, 1875},
                 {1833.0691673595452, -214.72640190666669, 1875}, {1694.903466257754, 133.89264381380244, 1875}}, lamp);
  addPolygon(s, {{1543.3245272036388, 3569.7548100299077, 0}, {-3569.7548100299077, 1543.3245272036388, 0},
                 {-1543.3245272036388, -3569.7548100299077, 0}, {3569.7548100299077, -1543.3245272036388, 0}}, floor);
  addPolygon(s, {{1811.109814831244, 179.94787751439949, 1875}, {1578.6971176842644, 87.837410113205394, 1875},
                 {1624.7523513848614, -28.368938460284319, 1875}, {1857.165048531841, 63.741528940909788, 1875}}, box);
  addPolygon(s, {{1857.165048531841, 63.741528940909788, 1500}, {1811.109814831244, 179.94787751439949, 1500},
                 {1811.109814831244, 179.94787751439949, 1875}, {1857.165048531841, 63.741528940909788, 1875}}, box);
  s = splitContactFootprints(s);
  ASSERT_GT(s.lights.size(), 1u);  // the light cut along the box top
  b.build();
  const DmCheckResult r = checkPrintingMismatches(b, 16);
  EXPECT_EQ(r.mismatchedPoints, 0u);
  EXPECT_GT(r.collinearEquivalentPoints, 0u);
  EXPECT_GT(r.points, 50u);
}

}  // namespace
}  // namespace penumbra
