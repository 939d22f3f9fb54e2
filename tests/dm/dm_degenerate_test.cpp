// Regression tests of the discontinuity mesh on degenerate configurations found by the stress corpus
// (scripts/stress, `make stress`) and by issue 11: each is a literal scene, named after the bug.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "dm/check.h"
#include "geometry/tolerances.h"
#include "scene/snap.h"
#include "support/build_scene.h"
#include "support/built_dm.h"

namespace penumbra {
namespace {

using testing::addMaterial;
using testing::addPolygon;

/// Runs the check with K points per face (drawn with `seed`) and expects no mismatch; prints the first
/// ones otherwise.
void expectComplete(Built& b, int k, uint64_t seed = 11) {
  b.build();
  const DmCheckResult r = checkPrintingMismatches(b, k, seed);
  EXPECT_EQ(r.mismatchedPoints, 0u) << r.formFactorWrongPoints << " with a wrong form factor";
  EXPECT_GT(r.points, 0u);
}

// Issue 11, reproduction 1: a small horizontal quad with an edge lying in a wall's plane, beside a
// light that the wall's plane cuts. A face counted the quad as blocking where the oracle sees it hidden
// behind the wall (form factor 9 % low).
TEST(DmDegenerate, QuadEdgeInWallPlaneHiddenBehindWall) {
  Built b;
  Scene& s = b.scene;
  const int lamp = addMaterial(s, Rgb(0), Rgb(100));
  const int grey = addMaterial(s, Rgb(0.5));
  addPolygon(s, {{-1, 0.5, 1.5}, {0, 0.5, 1.5}, {0, 0, 1.5}, {-1, 0, 1.5}}, lamp);
  addPolygon(s, {{-3, -3, 0}, {3, -3, 0}, {3, 3, 0}, {-3, 3, 0}}, grey);
  addPolygon(s, {{-0.5, -3, 2}, {-0.5, 3, 2}, {-0.5, 3, 0}, {-0.5, -3, 0}}, grey);
  addPolygon(s, {{-0.5, 0, 0.5}, {-0.375, 0, 0.5}, {-0.375, 0.125, 0.5}, {-0.5, 0.125, 0.5}}, grey);
  expectComplete(b, 8);
}

// A partition wall through the light (its plane cuts the light, its top above it) on a rotated grid:
// crossing the wall's plane beyond its end exchanges the two parts of the light that a point sees (the
// loops bounded by the wall's trace on the light swap sides). The plane was no event (stress seed 11,
// form factor 2.4× the oracle's over 6 % of the floor).
TEST(DmDegenerate, WallThroughLightPlaneExchangesLightParts) {
  Built b;
  Scene& s = b.scene;
  const int lamp = addMaterial(s, Rgb(0), Rgb(100));
  const int grey = addMaterial(s, Rgb(0.6));
  addPolygon(s, {{-2.1813043669932402, -1.0037610564951305, 1}, {-2.2933609134808117, -1.2272411012178723, 1},
                 {-2.7403210029262954, -1.0031280082427283, 1}, {-2.628264456438723, -0.77964796351998644, 1}}, lamp);
  addPolygon(s, {{3.1875976164979796, 1.0585232332341117, 0}, {-1.0585232332341117, 3.1875976164979796, 0},
                 {-3.1875976164979796, -1.0585232332341117, 0}, {1.0585232332341117, -3.1875976164979796, 0}}, grey);
  addPolygon(s, {{-1.8445016792781217, 0.22569571360614971, 0}, {-2.5728692314473394, -1.226924577091671, 0},
                 {-2.5728692314473394, -1.226924577091671, 1.5}, {-1.8445016792781217, 0.22569571360614971, 1.5}}, grey);
  expectComplete(b, 16);
}

// A partition whose top edge lies in the light's plane and crosses the light: where that edge crosses
// the light's edges are vertices of the visible part of the light, and pencils of lines from them are
// critical (a tilted plate's shadow edge passing them); they were no event (stress seed 49, a face with
// a negative form factor, −0.00036 against the oracle's 0).
TEST(DmDegenerate, EdgeInLightPlaneCrossingLightEdges) {
  Built b;
  Scene& s = b.scene;
  const int lamp = addMaterial(s, Rgb(0), Rgb(100));
  const int grey = addMaterial(s, Rgb(0.6));
  addPolygon(s, {{-112.5, -212.5, 137.5}, {-112.5, -175, 137.5}, {-12.5, -175, 137.5}, {-12.5, -212.5, 137.5}}, lamp);
  addPolygon(s, {{-250, 250, 0}, {250, 250, 0}, {250, 250, 150}, {-250, 250, 150}}, grey);
  addPolygon(s, {{-100, -250, 0}, {-100, 25, 0}, {-100, 25, 137.5}, {-100, -250, 137.5}}, grey);
  addPolygon(s, {{10.792526080555504, 3.0664014513944182, 6.4365385781117999},
                 {24.425501186084279, 24.022116418248508, 6.4365385781117999},
                 {-10.792526080555504, 46.93359854860558, 68.563461421888206},
                 {-24.425501186084279, 25.977883581751488, 68.563461421888206}}, grey);
  expectComplete(b, 16);
}

// A screen standing on the floor with its top edge in the light's plane beside the light, a wall whose
// plane cuts the light (stress seed 214 at millimetre scale: 19 % of a wall's area mismatched).
TEST(DmDegenerate, ScreenTopInLightPlaneMillimetres) {
  Built b;
  Scene& s = b.scene;
  const int lamp = addMaterial(s, Rgb(0), Rgb(100));
  const int grey = addMaterial(s, Rgb(0.7));
  const double h = 0.021250000000000002, w = 0.021250000000000002;
  addPolygon(s, {{0.0074999999999999997, 0, h}, {0.0074999999999999997, 0.0062500000000000003, h},
                 {0.014999999999999999, 0.0062500000000000003, h}, {0.014999999999999999, 0, h}}, lamp);
  addPolygon(s, {{w, -w, 0}, {-w, -w, 0}, {-w, -w, h}, {w, -w, h}}, grey);
  addPolygon(s, {{0.01125, -w, h}, {0.01125, w, h}, {0.01125, w, 0}, {0.01125, -w, 0}}, grey);
  addPolygon(s, {{0.005, 0.0037499999999999999, 0}, {0.005, 0, 0}, {0.005, 0, h}, {0.005, 0.0037499999999999999, h}}, grey);
  expectComplete(b, 16);
}

// Stress seed 84, reduced (snapped): a panel standing in the plane of a lower panel and overlapping it,
// beside a third panel meeting both at their common vertical edge. The top edge of the lower panel
// crosses the side edge of the higher one inside both: a vertex of the panels' union that is a vertex
// of neither, whose pencil with the third panel's top edge was missing (form factor 6.8 % of the
// unoccluded value wrong over a strip of floor).
TEST(DmDegenerate, CrossingOfTwoOccluderEdgesIsAVertex) {
  Built b;
  Scene& s = b.scene;
  const int lamp = addMaterial(s, Rgb(0), Rgb(100));
  const int grey = addMaterial(s, Rgb(0.5));
  addPolygon(s, {{-1.375, -0.875, 1.875}, {-1.375, -0.375, 1.875}, {-1.125, -0.375, 1.875}, {-1.125, -0.875, 1.875}}, lamp);
  addPolygon(s, {{-1.75, -1.75, 0}, {1.75, -1.75, 0}, {1.75, 1.75, 0}, {-1.75, 1.75, 0}}, grey);
  addPolygon(s, {{-1, -1.5, 0}, {-1, -0.625, 0}, {-1, -0.625, 0.375}, {-1, -1.5, 0.375}}, grey);
  addPolygon(s, {{-1.375, -0.625, 0}, {-1, -0.625, 0}, {-1, -0.625, 1}, {-1.375, -0.625, 1}}, grey);
  addPolygon(s, {{-1, -0.625, 0}, {-1, -0.75, 0}, {-1, -0.75, 0.75}, {-1, -0.625, 0.75}}, grey);
  expectComplete(b, 16);
}

// Stress seed 79, reduced (rotated grid, scale 100): a table's top panel standing in the plane of its
// side panel and overlapping it. The rounded planes of the two coincident panels cross, so the exact
// oracle let each one shadow the other wholly on one side of that line (F = 0 against the unoccluded
// value). Polygons in the receiver's plane block nothing (kInPlane in the oracle, as in the DM).
TEST(DmDegenerate, CoincidentPanelsDoNotShadowEachOther) {
  Built b;
  Scene& s = b.scene;
  const int lamp = addMaterial(s, Rgb(0), Rgb(100));
  const int grey = addMaterial(s, Rgb(0.5));
  addPolygon(s, {{133.95914397567827, -13.414460306083742, 137.5}, {61.89452599389633, -34.191631315146275, 137.5},
                 {41.117354984833796, 37.872986666635676, 137.5}, {113.18197296661575, 58.65015767569821, 137.5}}, lamp);
  addPolygon(s, {{-18.717999816672197, -70.442433822682887, 50}, {-66.7610784711935, -84.293881162057914, 50},
                 {-66.7610784711935, -84.293881162057914, 62.5}, {-18.717999816672197, -70.442433822682887, 62.5}}, grey);
  addPolygon(s, {{-30.728769480302521, -73.905295657526651, 0}, {-66.7610784711935, -84.293881162057914, 0},
                 {-66.7610784711935, -84.293881162057914, 75}, {-30.728769480302521, -73.905295657526651, 75}}, grey);
  expectComplete(b, 16);
}

// Stress seed 31, reduced (rotated grid, scale 100): a box side whose plane contains a light edge (up to
// the rounding of the rotation: its ends 0 and 3.6e-15 off the plane), under a box stacked on it whose
// edges pass through the side's top corners. The light clipped to the side's plane at each point of it
// crossed that edge anywhere along it as the point moved by an ulp, so the oracle's horizon vertices
// disagreed with the mesh's (label-only, over 6 % of the side). The horizon is now the receiver's plane
// for every point of it, in the oracle and in the mesh, with exact signs (geometry/predicates.h).
TEST(DmDegenerate, LightEdgeInReceiverPlaneHasOneHorizon) {
  Built b;
  Scene& s = b.scene;
  const int lamp = addMaterial(s, Rgb(0), Rgb(100));
  const int grey = addMaterial(s, Rgb(0.5));
  addPolygon(s, {{128.04625713263519, -55.994696483890927, 300}, {103.7182855898069, -50.23711013097045, 300},
                 {115.23345829564784, -1.5811670453138444, 300}, {139.56142983847616, -7.338753398234318, 300}}, lamp);
  addPolygon(s, {{42.249543667162939, 15.69159201344759, 0}, {90.905486752819542, 4.1764193076066354, 0},
                 {90.905486752819542, 4.1764193076066354, 50}, {42.249543667162939, 15.69159201344759, 50}}, grey);
  addPolygon(s, {{51.534736262116851, 0.64881306557319773, 50}, {63.049908967957805, 49.304756151229803, 50},
                 {99.54186628220026, 40.668376621849092, 50}, {88.026693576359307, -7.9875664638075179, 50}}, grey);
  expectComplete(b, 16);
}

/// Stress seed 72 (millimetres, rotated grid): a light, a tilted plate, a panel whose plane contains one
/// light vertex exactly and another 5e-20 in front of it, and, with `topPlate`, a plate on the panel
/// sharing its top edge.
void addSeed72Panel(Built& b, bool topPlate) {
  Scene& s = b.scene;
  const int lamp = addMaterial(s, Rgb(0), Rgb(100));
  const int grey = addMaterial(s, Rgb(0.5));
  addPolygon(s, {{-0.00048794625006941928, 0.0014456948007941343, 0.00125}, {-0.00024804595800999275, 0.0013753538463664196, 0.00125},
                 {-0.00049423929850699424, 0.00053570282415842671, 0.00125}, {-0.00073413959056642083, 0.00060604377858614143, 0.00125}}, lamp);
  addPolygon(s, {{-0.00045516047636760896, -0.00026793398699746128, -0.00021958178274666723},
                 {-0.00011154345732670937, 0.00067117588102940913, -0.00021958178274666723},
                 {-0.00043409973744238268, 0.00078919809676774688, 0.00071958178274666735},
                 {-0.00077771675648328218, -0.00014991177125912373, 0.00071958178274666735}}, grey);
  if (topPlate)
    addPolygon(s, {{-0.00085408973659613417, 0.00064121425579999878, 0.001}, {-0.00088926021380999153, 0.00052126410977028554, 0.001},
                   {-0.00040945962969113835, 0.00038058220091485606, 0.001}, {-0.000374289152477281, 0.00050053234694456925, 0.001}}, grey);
  addPolygon(s, {{-0.000374289152477281, 0.00050053234694456925, 0.00050000000000000001},
                 {-0.00085408973659613417, 0.00064121425579999878, 0.00050000000000000001},
                 {-0.00085408973659613417, 0.00064121425579999878, 0.001},
                 {-0.000374289152477281, 0.00050053234694456925, 0.001}}, grey);
}

// Stress seed 72, reduced (rotated grid, millimetres): a panel whose plane contains a light vertex
// exactly and another 5e-20 in front of it, under a tilted plate whose edge crosses the panel's plane.
// Before the horizon was the receiver's plane, the oracle saw the light crossing the panel's plane
// between the two vertices at some points (label-only); with the exact clip, the vertex an ulp in front
// is on the horizon for the in-plane events (their pencils see the receiver edge-on).
TEST(DmDegenerate, LightVertexAnUlpInFrontOfReceiverPlane) {
  Built b;
  addSeed72Panel(b, false);
  expectComplete(b, 16);
}

// Stress seed 72, reduced again (millimetres): the panel of LightVertexAnUlpInFrontOfReceiverPlane under
// a top plate sharing its top edge. The light edge between the two vertices on the panel's plane and the
// shared top edge both project onto the horizon; the oracle named the corner where the plate's edge
// meets it by either line (label only, |dF| 2e-16 of F_unoccluded). The check's horizon normalisation
// counts light edges in the receiver's plane as horizon lines, as it did occluder edges.
TEST(DmDegenerate, LightEdgeOnTheHorizonNamesOneCorner) {
  Built b;
  addSeed72Panel(b, true);
  expectComplete(b, 16);
}

// Stress seed 56, reduced (noise 2e-12): a ceiling panel 1.6e-12 in front of a flush light, overlapping
// its edge by 1e-11, and a panel standing on the floor. The lines meeting the light edge, the ceiling's
// edge and the panel's vertical edge sweep the wall's whole height within 1e-11 of the light edge: the
// EEE run was missed (samples round the seed at 1e-9 and more) and, once found, ended 2.8e-4 short of
// the floor (u bisected to its ulp); faces with F off by up to 16 % of the unoccluded value. Such runs
// are now traced along the edge where their lines sweep farthest.
TEST(DmDegenerate, EeeRunNarrowOnTheLightEdge) {
  Built b;
  Scene& s = b.scene;
  const int lamp = addMaterial(s, Rgb(0), Rgb(100));
  const int grey = addMaterial(s, Rgb(0.5));
  addPolygon(s, {{-0.375, 0.5, 1.75}, {-0.375, 1.25, 1.75}, {0.125, 1.25, 1.75}, {0.125, 0.5, 1.75}}, lamp);
  addPolygon(s, {{2.4999999999956657, 2.4999999999881162, 7.4968222650761511e-12}, {2.4999999999956657, -2.5000000000118838, 7.4968222650761511e-12},
                 {2.4999999999956657, -2.5000000000118838, 1.7500000000074969}, {2.4999999999956657, 2.4999999999881162, 1.7500000000074969}}, grey);
  addPolygon(s, {{-0.37499999999866801, 1.2499999999896982, 1.7499999999984082}, {-0.37499999999866801, 2.499999999989698, 1.7499999999984082},
                 {0.12500000000133196, 2.499999999989698, 1.7499999999984082}, {0.12500000000133196, 1.2499999999896982, 1.7499999999984082}}, grey);
  addPolygon(s, {{2.2500000000091998, -0.62499999998867495, -1.1013015541144545e-11}, {2.2500000000091998, -1.1249999999886751, -1.1013015541144545e-11},
                 {2.2500000000091998, -1.1249999999886751, 0.74999999998898703}, {2.2500000000091998, -0.62499999998867495, 0.74999999998898703}}, grey);
  expectComplete(b, 16);
}

// Stress seed 0, reduced (scale 250, noise 4e-5): a screen standing 0.057 beside the light's edge and a
// table whose legs stand under the tabletop's edge. The EEE surface of the light edge, the screen's
// vertical edge and the tabletop's edge reaches the floor between two legs over 2e-5 of its parameter,
// between its runs on each leg: sampled at neither, that run was missing (F 3 % of the unoccluded
// value wrong on a strip of floor). Transitions between samples are now bisected and a third state
// just past them is sampled.
TEST(DmDegenerate, EeeRunBetweenTwoRunsOnOtherReceivers) {
  Built b;
  Scene& s = b.scene;
  const int lamp = addMaterial(s, Rgb(0), Rgb(100));
  const int grey = addMaterial(s, Rgb(0.5));
  addPolygon(s, {{-87.659049433874628, -0.042159068735991602, 224.85211143134921}, {-87.659049433874628, 49.957840931264009, 224.85211143134921}, {12.340950566125379, 49.957840931264009, 224.85211143134921}, {12.340950566125379, -0.042159068735991602, 224.85211143134921}}, lamp);  // light
  addPolygon(s, {{-112.40949340046184, -249.87867950247602, -0.086112310363000377}, {250.09050659953814, -249.87867950247602, -0.086112310363000377}, {250.09050659953814, 250.12132049752398, -0.086112310363000377}, {-112.40949340046184, 250.12132049752398, -0.086112310363000377}}, grey);  // floor_1_0
  addPolygon(s, {{175.02117230285251, -87.438645718790511, 37.468007330386612}, {225.02117230285253, -87.438645718790511, 37.468007330386612}, {225.02117230285253, -162.4386457187905, 37.468007330386612}, {175.02117230285251, -162.4386457187905, 37.468007330386612}}, grey);  // tabletop_5
  addPolygon(s, {{187.44004535712997, -87.602654073673946, -0.044831207133150544}, {174.94004535712997, -87.602654073673946, -0.044831207133150544}, {174.94004535712997, -87.602654073673946, 37.45516879286685}, {187.44004535712997, -87.602654073673946, 37.45516879286685}}, grey);  // leg2_3
  addPolygon(s, {{212.5301855781664, -87.493852546945888, 0.0076879460178044248}, {212.5301855781664, -99.993852546945888, 0.0076879460178044248}, {212.5301855781664, -99.993852546945888, 37.507687946017803}, {212.5301855781664, -87.493852546945888, 37.507687946017803}}, grey);  // leg3_4
  addPolygon(s, {{12.398431131136672, 25.024971680870888, 0.06727491541780807}, {12.398431131136672, -87.475028319129109, 0.06727491541780807}, {12.398431131136672, -87.475028319129109, 225.06727491541781}, {12.398431131136672, 25.024971680870888, 225.06727491541781}}, grey);  // screen
  addPolygon(s, {{-37.498595603145063, -49.988041353311338, 149.99172908277319}, {-12.498595603145066, -49.988041353311338, 149.99172908277319}, {-12.498595603145066, -24.988041353311345, 149.99172908277319}, {-37.498595603145063, -24.988041353311345, 149.99172908277319}}, grey);  // tab
  expectComplete(b, 16);
}

// Stress seed 74, reduced (scale 10, noise 1.6e-5): a box top piercing the panel below it by 2e-3, and a
// light box hanging 6e-4 under the light. The EEE surface of a light edge, the box top's edge and the
// light box's vertical edge reaches the panel only between its bottom and the point where the box
// top's edge pierces it; no pencil passes there unobstructed, so it was never tagged (F 0.26 % of the
// unoccluded value wrong over 0.6 % of the panel). Piercing points now seed such triples.
TEST(DmDegenerate, EeeSurfaceEndingWhereAnEdgePiercesTheReceiver) {
  Built b;
  Scene& s = b.scene;
  const int lamp = addMaterial(s, Rgb(0), Rgb(100));
  const int grey = addMaterial(s, Rgb(0.5));
  addPolygon(s, {{10, -10, 25}, {10, -1.25, 25}, {13.75, -1.25, 25}, {13.75, -10, 25}}, lamp);  // light
  addPolygon(s, {{-2.5002103030247822, -19.999794852394082, 0.0011682029423465056}, {-2.5002103030247822, -13.749794852394082, 0.0011682029423465056}, {-2.5002103030247822, -13.749794852394082, 1.2511682029423465}, {-2.5002103030247822, -19.999794852394082, 1.2511682029423465}}, grey);  // st0_2
  addPolygon(s, {{-7.4994976767367785, -13.749810913284792, 1.2489203047940078}, {-1.2494976767367785, -13.749810913284792, 1.2489203047940078}, {-1.2494976767367785, -19.999810913284794, 1.2489203047940078}, {-7.4994976767367785, -19.999810913284794, 1.2489203047940078}}, grey);  // st1_5
  addPolygon(s, {{12.498933698292195, -7.4989621576291254, 17.499399856076639}, {12.498933698292195, -11.248962157629126, 17.499399856076639}, {12.498933698292195, -11.248962157629126, 24.999399856076639}, {12.498933698292195, -7.4989621576291254, 24.999399856076639}}, grey);  // lightbox_4
  expectComplete(b, 16);
}

// Stress seed 270, reduced (scale 1000, noise 1.2e-3): a shelf (st1_5) piercing a box side (st0_1) 0.7
// below its top, a ceiling edge 0.84 below a flush light and 0.67 beside its edge. The EEE surface of a
// light edge, the ceiling edge and the upper box's vertical edge reaches the box side twice: below the
// shelf, and on the strip between the shelf and the top, 3e-7 of the light edge wide, where on both sides
// the lines reach the shelf's back (the same outcome). The samples never fell in the strip (F wrong by
// 3e-3 of the unoccluded value there). The tracer now samples both sides of every parameter where a line
// of the surface meets a fourth edge.
TEST(DmDegenerate, EeeRunOnAStripBetweenAShelfAndTheTop) {
  Built b;
  Scene& s = b.scene;
  const int lamp = addMaterial(s, Rgb(0), Rgb(100));
  const int grey = addMaterial(s, Rgb(0.5));
  addPolygon(s, {{-1125.288728881744, -2250.1492200932539, 3000.7307756009491}, {-1125.288728881744, -1875.1492200932537, 3000.7307756009491}, {-500.28872888174391, -1875.1492200932537, 3000.7307756009491}, {-500.28872888174391, -2250.1492200932539, 3000.7307756009491}}, lamp);  // light
  addPolygon(s, {{-499.61971095701682, -2874.8108104867706, 2999.8931391069427}, {-499.61971095701682, 2875.1891895132294, 2999.8931391069427}, {2875.3802890429833, 2875.1891895132294, 2999.8931391069427}, {2875.3802890429833, -2874.8108104867706, 2999.8931391069427}}, grey);  // ceiling_c_e
  addPolygon(s, {{1500.7162944796878, -1749.3870214397655, 0.25596847123648309}, {1750.7162944796878, -1749.3870214397655, 0.25596847123648309}, {1750.7162944796878, -1749.3870214397655, 375.25596847123649}, {1500.7162944796878, -1749.3870214397655, 375.25596847123649}}, grey);  // st0_1
  addPolygon(s, {{1624.9668330452723, -1750.5914741595341, 375.58815099210858}, {1874.9668330452723, -1750.5914741595341, 375.58815099210858}, {1874.9668330452723, -1750.5914741595341, 875.58815099210847}, {1624.9668330452723, -1750.5914741595341, 875.58815099210847}}, grey);  // st1_1
  addPolygon(s, {{1625.3977866367463, -1124.8664280588337, 374.55817432939904}, {1875.3977866367463, -1124.8664280588337, 374.55817432939904}, {1875.3977866367463, -1749.8664280588337, 374.55817432939904}, {1625.3977866367463, -1749.8664280588337, 374.55817432939904}}, grey);  // st1_5
  expectComplete(b, 16);
}

// Stress seed 187, reduced (rotated about the vertical): a ceiling panel sharing a flush light's edge and
// its z exactly. Every point of the panel sees the light edge-on (F = 0, the oracle: nothing); the mesh
// made it a receiver with one face seeing the whole light (F 1.8e-17 from rounding, over 2.7 % of the
// scene's receiving area). Such a receiver is no receiver of that light.
TEST(DmDegenerate, ReceiverInTheLightsPlaneReceivesNothing) {
  Built b;
  Scene& s = b.scene;
  const int lamp = addMaterial(s, Rgb(0), Rgb(100));
  const int grey = addMaterial(s, Rgb(0.5));
  addPolygon(s, {{0.27951722873149298, -0.4841178770116491, 1.875}, {-0.45068940540075153, -0.0020149093073854318, 1.875}, {-0.10633014275484892, 0.51956125792993202, 1.875}, {0.62387649137739554, 0.037458290225668378, 1.875}}, lamp);  // light
  addPolygon(s, {{-0.45068940540075153, -0.0020149093073854318, 1.875}, {-1.4938417398753865, 0.68670361598441987, 1.875}, {-1.1494824772294838, 1.2082797832217373, 1.875}, {-0.10633014275484892, 0.51956125792993202, 1.875}}, grey);  // ceiling panel
  b.build();
  EXPECT_LT(b.dm->lights()[0].receiverOf[1], 0);
  // and the oracle agrees that nothing reaches it
  const VisibleSource v = b.oracle->visibleSource({-0.8, 0.6, 1.875}, s.polygons[1].normal, 1, 0, VisibleSourceDetail::kNumbers);
  EXPECT_EQ(v.formFactor, 0.0);
}

// Stress seed 270, reduced again (scale 1000, noise 1.2e-3): a wall, a ceiling edge 0.84 below a flush
// light and 0.67 beside its edge, a light box hanging from the ceiling. The EEE surface of a light edge,
// the ceiling edge and the light box's vertical edge lights a quarter of the wall (the region's F off by
// 6 % of the unoccluded value without it), but its only lines through an edge's end, the box's bottom
// corner, pass below the wall: no pencil line through them reaches a receiver, so nothing tagged it.
// Crossings where the line is unobstructed from the light to the crossing now tag their triples
// whatever the line reaches.
TEST(DmDegenerate, EeeSurfaceWhoseEdgeEndLinesMissEveryReceiver) {
  Built b;
  Scene& s = b.scene;
  const int lamp = addMaterial(s, Rgb(0), Rgb(100));
  const int grey = addMaterial(s, Rgb(0.5));
  addPolygon(s, {{-1125.288728881744, -2250.1492200932539, 3000.7307756009491}, {-1125.288728881744, -1875.1492200932537, 3000.7307756009491}, {-500.28872888174391, -1875.1492200932537, 3000.7307756009491}, {-500.28872888174391, -2250.1492200932539, 3000.7307756009491}}, lamp);  // light
  addPolygon(s, {{2875.487112575177, -2874.6252706130781, 0.44630438444168702}, {-2874.512887424823, -2874.6252706130781, 0.44630438444168702}, {-2874.512887424823, -2874.6252706130781, 3000.4463043844416}, {2875.487112575177, -2874.6252706130781, 3000.4463043844416}}, grey);  // wall-y
  addPolygon(s, {{-499.61971095701682, -2874.8108104867706, 2999.8931391069427}, {-499.61971095701682, 2875.1891895132294, 2999.8931391069427}, {2875.3802890429833, 2875.1891895132294, 2999.8931391069427}, {2875.3802890429833, -2874.8108104867706, 2999.8931391069427}}, grey);  // ceiling_c_e
  addPolygon(s, {{0.33660754953492433, -2500.2286137883921, 2374.3766339608487}, {0.33660754953492433, -2375.2286137883921, 2374.3766339608487}, {0.33660754953492433, -2375.2286137883921, 2999.3766339608487}, {0.33660754953492433, -2500.2286137883921, 2999.3766339608487}}, grey);  // lightbox_2
  expectComplete(b, 16);
}

// Stress seed 122, reduced (8 snapped polygons, scale 10): a partition whose plane cuts a flush light
// and whose top corner lies on a light edge; a light box whose face touches the light; a box on the floor
// and one stacked. The EEE surface of that light edge, the light box's vertical edge and the box's top edge
// lights the floor from between the partition and the stacked box: its runs end where the line passes the
// partition's corner on the light edge and where it grazes the stacked box, and nothing tagged it (the
// pencil centred at the corner tagged the partition's edges, not the light edge the corner lies on; F of
// the face 1e-4 of F_unoccluded off). A pencil centred on the light tags the light edges through its centre.
TEST(DmDegenerate, EeeSurfaceFromAWallCornerOnALightEdge) {
  Built b;
  Scene& s = b.scene;
  const int lamp = addMaterial(s, Rgb(0), Rgb(100));
  const int grey = addMaterial(s, Rgb(0.5));
  addPolygon(s, {{-18.75, 16.25, 21.25}, {-18.75, 18.75, 21.25}, {-8.75, 18.75, 21.25}, {-8.75, 16.25, 21.25}}, lamp);  // light
  addPolygon(s, {{-28.75, -28.75, 0}, {28.75, -28.75, 0}, {28.75, 28.75, 0}, {-28.75, 28.75, 0}}, grey);  // floor
  addPolygon(s, {{17.5, 2.5, 0}, {17.5, 10, 0}, {17.5, 10, 5}, {17.5, 2.5, 5}}, grey);       // box side
  addPolygon(s, {{8.75, 10, 5}, {8.75, 2.5, 5}, {8.75, 2.5, 10}, {8.75, 10, 10}}, grey);     // stacked box side
  addPolygon(s, {{-13.75, 6.25, 0}, {-13.75, 18.75, 0}, {-13.75, 18.75, 21.25}, {-13.75, 6.25, 21.25}}, grey);  // partition
  addPolygon(s, {{-8.75, 20, 15}, {-10, 20, 15}, {-10, 20, 21.25}, {-8.75, 20, 21.25}}, grey);  // light box
  addPolygon(s, {{-10, 20, 15}, {-10, 17.5, 15}, {-10, 17.5, 21.25}, {-10, 20, 21.25}}, grey);
  addPolygon(s, {{-10, 20, 15}, {-8.75, 20, 15}, {-8.75, 17.5, 15}, {-10, 17.5, 15}}, grey);
  expectComplete(b, 16);
}

// Stress seed 122, reduced from the whole scene (6 snapped polygons): the partition's top edge lies on the
// light, parallel to the top edge of a box on the floor. Every line meeting both lies in their plane, a
// critical plane like that of a light edge and an occluder edge parallel to it; the edge on the light was
// never paired, and the floor's faces across that plane's trace had the structure of one side (a stacked
// box's edge piercing the plane bounds the piece of it that is lit). Edges on the light now pair with the
// occluder edges parallel to them.
TEST(DmDegenerate, EdgeOnTheLightParallelToAnOccluderEdge) {
  Built b;
  Scene& s = b.scene;
  const int lamp = addMaterial(s, Rgb(0), Rgb(100));
  const int grey = addMaterial(s, Rgb(0.5));
  addPolygon(s, {{-18.75, 16.25, 21.25}, {-18.75, 18.75, 21.25}, {-8.75, 18.75, 21.25}, {-8.75, 16.25, 21.25}}, lamp);  // light
  addPolygon(s, {{-28.75, -28.75, 0}, {28.75, -28.75, 0}, {28.75, 28.75, 0}, {-28.75, 28.75, 0}}, grey);  // floor
  addPolygon(s, {{17.5, 2.5, 0}, {17.5, 10, 0}, {17.5, 10, 5}, {17.5, 2.5, 5}}, grey);       // box side
  addPolygon(s, {{16.25, 10, 5}, {8.75, 10, 5}, {8.75, 10, 10}, {16.25, 10, 10}}, grey);     // stacked box side
  addPolygon(s, {{-13.75, 6.25, 0}, {-13.75, 18.75, 0}, {-13.75, 18.75, 21.25}, {-13.75, 6.25, 21.25}}, grey);  // partition
  addPolygon(s, {{-10, 20, 15}, {-10, 17.5, 15}, {-10, 17.5, 21.25}, {-10, 20, 21.25}}, grey);  // light box side
  expectComplete(b, 16);
}

// Stress seed 247, reduced (8 polygons, noise 2e-4 at scale 1): two parallel bars' edges a hair apart under
// a flush light and a stack of boxes on the floor. Two EEE curves (a light edge, each bar edge, a box's
// vertical edge) end where their lines start crossing the other bar, on the bars' coplanar plane; they
// and the plane's trace meet within 1e-6 of one point, each placed to its own tolerance, and a face leaked
// round the coplanar trace's end (F 5e-8 off). Coplanar traces are extended by the EEE chord tolerance.
TEST(DmDegenerate, CoplanarTraceReachesTheEeeCurvesEndingOnIt) {
  Built b;
  Scene& s = b.scene;
  const int lamp = addMaterial(s, Rgb(0), Rgb(100));
  const int grey = addMaterial(s, Rgb(0.5));
  addPolygon(s, {{0.12523864683578825, -2.6246266501321673, 2.4996673295064453}, {0.12523864683578825, -1.8746266501321673, 2.4996673295064453}, {1.0002386468357882, -1.8746266501321673, 2.4996673295064453}, {1.0002386468357882, -2.6246266501321673, 2.4996673295064453}}, lamp);  // light
  addPolygon(s, {{-2.999760984072896, -2.999915331816709, 0.0002228137332452388}, {3.000239015927104, -2.999915331816709, 0.0002228137332452388}, {3.000239015927104, 3.000084668183291, 0.0002228137332452388}, {-2.999760984072896, 3.000084668183291, 0.0002228137332452388}}, grey);  // floor
  addPolygon(s, {{-0.5005206143103468, -2.1245703616241003, 2.3750311896461653}, {2.624479385689653, -2.1245703616241003, 2.3750311896461653}, {2.624479385689653, -2.1245703616241003, 2.5000311896461653}, {-0.5005206143103468, -2.1245703616241003, 2.5000311896461653}}, grey);  // bar_1
  addPolygon(s, {{-0.4996063483064734, -2.00024136412465, 2.3754722637901775}, {2.6253936516935266, -2.00024136412465, 2.3754722637901775}, {2.6253936516935266, -2.12524136412465, 2.3754722637901775}, {-0.4996063483064734, -2.12524136412465, 2.3754722637901775}}, grey);  // bar_5
  addPolygon(s, {{-0.8752841331807718, 1.2505320107963838, 0.37448854050100916}, {-0.12528413318077186, 1.2505320107963838, 0.37448854050100916}, {-0.12528413318077186, 2.000532010796384, 0.37448854050100916}, {-0.8752841331807718, 2.000532010796384, 0.37448854050100916}}, grey);  // st0_0
  addPolygon(s, {{-0.8745003551390482, 2.0001390988953562, 0.00021141988536447012}, {-0.8745003551390482, 1.2501390988953565, 0.00021141988536447012}, {-0.8745003551390482, 1.2501390988953565, 0.3752114198853645}, {-0.8745003551390482, 2.0001390988953562, 0.3752114198853645}}, grey);  // st0_4
  addPolygon(s, {{-0.8753800109459711, 1.250284152016351, 0.499971509939016}, {-0.12538001094597112, 1.250284152016351, 0.499971509939016}, {-0.12538001094597112, 1.875284152016351, 0.499971509939016}, {-0.8753800109459711, 1.875284152016351, 0.499971509939016}}, grey);  // st1_0
  addPolygon(s, {{-0.8752912612513232, 1.8747703385522436, 0.37520072709659164}, {-0.12529126125132323, 1.8747703385522436, 0.37520072709659164}, {-0.12529126125132323, 1.2497703385522436, 0.37520072709659164}, {-0.8752912612513232, 1.2497703385522436, 0.37520072709659164}}, grey);  // st1_5
  expectComplete(b, 16);
}

// Stress seed 587 (45 polygons, snapped, scale 100): a trace piece nearly parallel to the floor reached
// y = −3.4e18; the mixed hierarchy made a mesh vertex there and Embree aborted on the ray to it
// (`ray.valid()`). Every DM edge must lie on its receiver.
TEST(DmDegenerate, TracesStayOnTheirReceiver) {
  Built b;
  b.scene = loadScene(std::string(PENUMBRA_SOURCE_DIR) + "/tests/data/stress_seed_587/scene.obj");
  b.build();
  for (const DmLight& l : b.dm->lights())
    for (const DmReceiver& r : l.receivers) {
      double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
      for (const auto& p : r.boundary)
        for (int k = 0; k < 2; ++k) lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
      const double slack = 1e-9 * std::max(hi[0] - lo[0], hi[1] - lo[1]);  // rounding of the clip
      for (const DmEdge2& e : r.edges)
        for (const auto& p : {e.a, e.b})
          for (int k = 0; k < 2; ++k) {
            ASSERT_GE(p[k], lo[k] - slack) << "receiver " << r.polygon;
            ASSERT_LE(p[k], hi[k] + slack) << "receiver " << r.polygon;
          }
    }
}

// Stress seed 50 snapped (issue 11, session 8; reduced to 8 polygons, here on its grid): a table leg's top
// lies in the plane of the table's underside, inside it and facing the other way. An EEE line (a light
// edge, the screen's vertical edge, the table top's edge) reaching the leg's top hits both polygons at the
// same point; the first in the list, the underside, facing away, was taken as the receiving polygon and
// the line as invalid, so the curve was never traced on the leg. The polygon facing the light receives.
TEST(DmDegenerate, EeeLineHittingTwoCoplanarPolygonsReachesTheOneFacingTheLight) {
  Built b;
  Scene& s = b.scene;
  const int lamp = addMaterial(s, Rgb(0), Rgb(100));
  const int grey = addMaterial(s, Rgb(0.5));
  addPolygon(s, {{14, -15, 16}, {14, -8, 16}, {17, -8, 16}, {17, -15, 16}}, lamp);  // light
  addPolygon(s, {{21, -21, 0}, {-21, -21, 0}, {-21, -21, 19}, {21, -21, 19}}, grey);  // wall
  addPolygon(s, {{13, 15, 0}, {13, -8, 0}, {13, -8, 16}, {13, 15, 16}}, grey);  // screen
  addPolygon(s, {{-13, 2, 1}, {-13, -2, 1}, {-13, -2, 5}, {-13, 2, 5}}, grey);  // stacked box side
  addPolygon(s, {{-13, 2, 1}, {-10, 2, 1}, {-10, -2, 1}, {-13, -2, 1}}, grey);  // stacked box bottom
  addPolygon(s, {{-18, -6, 4}, {-11, -6, 4}, {-11, -1, 4}, {-18, -1, 4}}, grey);  // table top
  addPolygon(s, {{-18, -1, 3}, {-11, -1, 3}, {-11, -6, 3}, {-18, -6, 3}}, grey);  // table underside (faces down)
  addPolygon(s, {{-18, -6, 3}, {-17, -6, 3}, {-17, -5, 3}, {-18, -5, 3}}, grey);  // leg top, flush with the underside (faces up)
  expectComplete(b, 16);
}

// Stress seed 453 (snapped), reduced to 4 polygons: a wall whose top edge lies in the light's plane and
// crosses the light, and two faces of a table leg. The farthest interior candidate of the leg's face was
// its centre, where the leg's top corner, seen from there, falls exactly on the wall's top edge: a line
// where the visible part of the light degenerates without changing on either side. The oracle labelled
// the face there, with the corner in its structure (form factor 23 % low elsewhere in the face). The
// label point is now moved off the candidate in a generic direction.
TEST(DmDegenerate, FaceLabelledAtAGenericPointNotOnADegenerateLine) {
  Built b;
  Scene& s = b.scene;
  const int lamp = addMaterial(s, Rgb(0), Rgb(100));
  const int grey = addMaterial(s, Rgb(0.5));
  addPolygon(s, {{-0.625, 0.5, 3}, {-0.625, 0.875, 3}, {-0.125, 0.875, 3}, {-0.125, 0.5, 3}}, lamp);  // light
  addPolygon(s, {{-0.5, -2.625, 3}, {-0.5, 2.625, 3}, {-0.5, 2.625, 0}, {-0.5, -2.625, 0}}, grey);     // wall
  addPolygon(s, {{0, 0.75, 0}, {-0.125, 0.75, 0}, {-0.125, 0.75, 0.75}, {0, 0.75, 0.75}}, grey);      // leg faces
  addPolygon(s, {{-0.125, 0.75, 0}, {-0.125, 0.625, 0}, {-0.125, 0.625, 0.75}, {-0.125, 0.75, 0.75}}, grey);
  expectComplete(b, 16);
}

// Stress seed 50 (issue 11, session 10): a wall and a box side snapped into one plane, overlapping. An
// EEE line reaching the overlap hits both at the same point; the hit test gives it to one receiver only,
// so the curve was traced on the wall and never on the box side (F 3 % of the unoccluded value wrong over
// 0.018 % of the receiving area). Here the shipped EEE scene with two of its three skew bars and a rug
// lying on its floor, coplanar and facing the light: before, 19 of the check's points (4 per face) on
// 3.9 % of the area mismatched, all on the rug. The chords now go to every coplanar receiver they cross.
TEST(DmDegenerate, EeeCurveReachesEveryCoplanarReceiver) {
  Built b;
  b.scene = shippedScene("eee_test");
  std::erase_if(b.scene.polygons, [](const Polygon& p) { return p.object == "bar_low"; });  // the last object
  for (const Polygon& p : b.scene.polygons) ASSERT_LT(p.twin, static_cast<int>(b.scene.polygons.size()));
  addPolygon(b.scene, {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}}, b.scene.polygons[1].material);  // rug on the floor
  expectComplete(b, 4, 1);  // (the points of `penumbra dm --check 4`)
}

// Stress seed 376 (snapped), reduced to 5 polygons: a table leg's top corner lies on the table top's edge
// (inside it, not at its vertex). Every line of the EEE surface of a light edge, the leg's vertical edge
// and the table top's edge passes through that corner, where it meets the leg's edge at its end: the
// rounding of the line's parameter on that edge (0 ± 1e-16) made lines valid or not at random along the
// curve, which came out in 20 pieces with faces unsplit beyond the gaps (F wrong over 0.14 % of the
// area). An edge ending on another generator is now judged within eeeTouch at that end.
TEST(DmDegenerate, EeeCurveThroughAnEdgeEndingOnAnotherEdge) {
  Built b;
  Scene& s = b.scene;
  const int lamp = addMaterial(s, Rgb(0), Rgb(100));
  const int grey = addMaterial(s, Rgb(0.5));
  addPolygon(s, {{-625, 1875, 1750}, {-625, 2250, 1750}, {125, 2250, 1750}, {125, 1875, 1750}}, lamp);  // light
  addPolygon(s, {{-2625, 375, 0}, {1625, 375, 0}, {1625, 2625, 0}, {-2625, 2625, 0}}, grey);        // floor
  addPolygon(s, {{500, 625, 500}, {1125, 625, 500}, {1125, 0, 500}, {500, 0, 500}}, grey);           // table top
  addPolygon(s, {{1125, 125, 0}, {1000, 125, 0}, {1000, 125, 500}, {1125, 125, 500}}, grey);         // leg 1
  addPolygon(s, {{625, 625, 0}, {500, 625, 0}, {500, 625, 500}, {625, 625, 500}}, grey);             // leg 2, its top on the top's edge
  expectComplete(b, 16);
}

// Stress seed 205 (noise 5e-5), reduced to 4 polygons: a box's top and side with noisy corners. An EEE
// curve (a light edge, the top's edge, the side's vertical edge) crosses the floor as a conic that a
// 5-unit chord approximates to 2.5e-5; where the conic crosses its chord the faces on both sides got one
// structure, the merge of equal-structure faces dropped that part of the chord, and the check's points
// between the conic and the chord (within the chord tolerance of the curve) were no longer excused (seed 1
// of the check, as `penumbra dm --check 4`, drew two such points). The check now excuses by the traces as
// computed.
TEST(DmDegenerate, ChordToleranceExcusedWhereTheMergeDroppedTheChord) {
  Built b;
  Scene& s = b.scene;
  const int lamp = addMaterial(s, Rgb(0), Rgb(100));
  const int grey = addMaterial(s, Rgb(0.5));
  addPolygon(s, {{-8.75, 11.25, 18.75}, {-8.75, 15, 18.75}, {0, 15, 18.75}, {0, 11.25, 18.75}}, lamp);  // light
  addPolygon(s, {{-18.749276070206488, -18.75074999291963, -0.00070057362421632849}, {11.250723929793512, -18.75074999291963, -0.00070057362421632849},
                 {11.250723929793512, 6.2492500070803718, -0.00070057362421632849}, {-18.749276070206488, 6.2492500070803718, -0.00070057362421632849}}, grey);  // floor
  addPolygon(s, {{-6.2499969178584394, -2.4997329673645678, 11.250070317056265}, {-1.2499969178584394, -2.4997329673645678, 11.250070317056265},
                 {-1.2499969178584394, 7.500267032635433, 11.250070317056265}, {-6.2499969178584394, 7.500267032635433, 11.250070317056265}}, grey);  // box top
  addPolygon(s, {{-6.249504411174839, -2.5006638405176931, -3.5644428918039459e-05}, {-1.2495044111748392, -2.5006638405176931, -3.5644428918039459e-05},
                 {-1.2495044111748392, -2.5006638405176931, 11.249964355571082}, {-6.249504411174839, -2.5006638405176931, 11.249964355571082}}, grey);  // box side
  expectComplete(b, 4, 1);
}

// Stress seed 984 (rotated about the vertical), reduced to 4 polygons: a light box hanging from the light,
// one of its faces' top edge in the light's plane along a light edge, at a sine of 2.5e-16 to it after the
// rotation. In exact arithmetic the two cross inside both (t = 0.18 along the light edge): a vertex of the
// part of the light a point sees, where the box's top edge takes over from the light edge as its boundary.
// The crossing was skipped as parallel, so no pencil was centred there (label-only mismatches over 0.76 %
// of the area). Near-parallel crossings in the light's plane are now decided exactly.
TEST(DmDegenerate, NearlyParallelEdgeInTheLightsPlaneCrossesALightEdge) {
  Built b;
  Scene& s = b.scene;
  const int lamp = addMaterial(s, Rgb(0), Rgb(100));
  const int grey = addMaterial(s, Rgb(0.5));
  addPolygon(s, {{0.033521731162349244, -0.83785517456173708, 2.5}, {-0.30832468489481546, -0.68369283211432941, 2.5},
                 {-0.20554978992987699, -0.45579522140955298, 2.5}, {0.13629662612728771, -0.60995756385696076, 2.5}}, lamp);  // light
  addPolygon(s, {{1.9661693176981698, -0.20106768547509746, 0}, {2.4800437925228622, 0.93842036804878493, 0},
                 {0.54291410153226227, 1.8120069752507622, 0}, {0.029039626707569766, 0.67251892172687977, 0}}, grey);  // floor
  addPolygon(s, {{1.1685276802314521, 0.15864444690218726, 0}, {1.2824764855838404, 0.107256999419718, 0},
                 {1.2824764855838404, 0.107256999419718, 0.75}, {1.1685276802314521, 0.15864444690218726, 0.75}}, grey);  // box side
  addPolygon(s, {{0.08490917864481845, -0.72390636920934903, 2}, {0.18768407360975697, -0.49600875850457243, 2},
                 {0.18768407360975697, -0.49600875850457243, 2.5}, {0.08490917864481845, -0.72390636920934903, 2.5}}, grey);  // light box face
  expectComplete(b, 16);
}

// Stress seed 584, reduced: a ceiling panel 1.6e-7 below a flush light and 7.6e-8 beside its edge (noise),
// so that from much of the floor the panel's projection covers a sliver of the light along that edge; a
// box standing 1.5e-7 through the floor and two bars. The EEE surface of the panel's edge, the box's
// vertical edge and a bar's edge replaces the light edge's own (hidden by the panel), and ends where the
// box's edge pierces the floor; it was never tagged (the light edge's surface is obstructed everywhere,
// and the piercing point's seeds were taken for light edges only). Before: 25 points on 1.1 % of the area.
TEST(DmDegenerate, EeeSurfaceOfAPanelEdgeBesideAFlushLightFromAPiercingPoint) {
  Built b;
  Scene& s = b.scene;
  const int lamp = addMaterial(s, Rgb(0), Rgb(100));
  const int grey = addMaterial(s, Rgb(0.5));
  addPolygon(s, {{0.00375, 0.00625, 0.01625}, {0.00375, 0.01125, 0.01625}, {0.0125, 0.01125, 0.01625}, {0.0125, 0.00625, 0.01625}},
             lamp);  // light
  addPolygon(s, {{-0.017499937284070618, -0.01750015328200843, 1.6752505941188985e-07},
                 {0.017500062715929382, -0.01750015328200843, 1.6752505941188985e-07},
                 {0.017500062715929382, 0.01749984671799157, 1.6752505941188985e-07},
                 {-0.017499937284070618, 0.01749984671799157, 1.6752505941188985e-07}},
             grey);  // floor
  addPolygon(s, {{-0.017500075690147655, -0.017499999585120853, 0.016249835662904666},
                 {-0.017500075690147655, 0.017500000414879147, 0.016249835662904666},
                 {0.003749924309852346, 0.017500000414879147, 0.016249835662904666},
                 {0.003749924309852346, -0.017499999585120853, 0.016249835662904666}},
             grey);  // ceiling panel beside the light
  addPolygon(s, {{-0.009999877023905826, -0.002500088779266964, -1.534208522354e-07},
                 {-0.009999877023905826, 0.002499911220733036, -1.534208522354e-07},
                 {-0.009999877023905826, 0.002499911220733036, 0.011249846579147764},
                 {-0.009999877023905826, -0.002500088779266964, 0.011249846579147764}},
             grey);  // box side through the floor
  addPolygon(s, {{-0.006249920260837539, 0.0025000469958030742, 0.00874990075902324},
                 {0.01750007973916246, 0.0025000469958030742, 0.00874990075902324},
                 {0.01750007973916246, 0.0025000469958030742, 0.009999900759023241},
                 {-0.006249920260837539, 0.0025000469958030742, 0.009999900759023241}},
             grey);  // bar
  addPolygon(s, {{0.0174999032993495, 0.0037499514708151556, 0.0087499430014317},
                 {-0.006250096700650499, 0.0037499514708151556, 0.0087499430014317},
                 {-0.006250096700650499, 0.0037499514708151556, 0.009999943001431701},
                 {0.0174999032993495, 0.0037499514708151556, 0.009999943001431701}},
             grey);  // bar
  expectComplete(b, 16);
}

// A wall whose top edge lies in the light's plane and crosses the light, and a box side whose plane
// cuts the light: the points of the box side see S' (the light in front of their plane) cut by the
// wall's top edge, and where that edge crosses the horizon (S' on the box side's plane) is a corner of
// what they see. A tilted plate's edge passing that corner is an event in the box side's plane; it was
// none (stress seed 914, reduced and scaled ×1000: F 4.7 % of F_unoccluded high next to it).
TEST(DmDegenerate, EdgeInLightPlaneCrossingAReceiversHorizonIsACorner) {
  Built b;
  Scene& s = b.scene;
  const int lamp = addMaterial(s, Rgb(0), Rgb(100));
  const int grey = addMaterial(s, Rgb(0.6));
  addPolygon(s, {{-13.75, -7.5, 27.5}, {-13.75, -2.5, 27.5}, {-10, -2.5, 27.5}, {-10, -7.5, 27.5}}, lamp);
  addPolygon(s, {{0.301063, -13.888191, 14.354764}, {2.600233, -12.906451, 14.354764},
                 {-0.301063, -6.111809, 15.645236}, {-2.600233, -7.093549, 15.645236}}, grey);
  addPolygon(s, {{12.5, -6.25, 1.25}, {20, -6.25, 1.25}, {20, -6.25, 6.25}, {12.5, -6.25, 6.25}}, grey);
  addPolygon(s, {{-11.25, -27.5, 27.5}, {-11.25, 27.5, 27.5}, {-11.25, 27.5, 0}, {-11.25, -27.5, 0}}, grey);
  expectComplete(b, 16);
}

// A bar along a wall under a flush light, its corner split by noise into three vertices 5e-5 apart, a
// light box beside the light: an EEE surface (the light box's vertical edge, the bar side's top edge,
// the bar top's end edge) is found only from the surface of the first two and the bar top's front edge,
// whose lines pass over the bar top's end edge onto the wall behind. A run that ended on another
// receiver tagged nothing, only one that ended obstructed; the surface was never traced and a face of
// the wall took the bar's light as blocked (stress seed 316, reduced: F 0.13e-3 against the oracle's
// 0.87e-3). Sampled with seed 1, the points the bug failed; with other seeds the check still finds
// mismatches where the wall's top edge, 4e-5 below the light, grazes a light edge (docs/dm.md).
TEST(DmDegenerate, EeeRunEndingOnAnotherReceiverTagsTheGrazedEdge) {
  Built b;
  Scene& s = b.scene;
  const int lamp = addMaterial(s, Rgb(0), Rgb(100));
  const int grey = addMaterial(s, Rgb(0.6));
  addPolygon(s, {{-0.18758768005626597, 0.087435063616313979, 0.27495436297392367}, {-0.18758768005626597, 0.18743506361631398, 0.27495436297392367}, {-0.13758768005626595, 0.18743506361631398, 0.27495436297392367}, {-0.13758768005626595, 0.087435063616313979, 0.27495436297392367}}, lamp);  // light
  addPolygon(s, {{-0.2124406003430718, 0.21247615530422254, 0.00015398917416305496}, {0.21255939965692822, 0.21247615530422254, 0.00015398917416305496}, {0.21255939965692822, 0.21247615530422254, 0.27515398917416306}, {-0.2124406003430718, 0.21247615530422254, 0.27515398917416306}}, grey);  // wall+y
  addPolygon(s, {{-0.14988260658160485, -0.21240123042434877, 0.27491567690529845}, {-0.14988260658160485, 0.21259876957565124, 0.27491567690529845}, {-0.14988260658160485, 0.21259876957565124, -8.4323094701577023e-05}, {-0.14988260658160485, -0.21240123042434877, -8.4323094701577023e-05}}, grey);  // wall2
  addPolygon(s, {{-0.21251136408812821, 0.17493451931661416, 0.23737678432765039}, {-0.025011364088128197, 0.17493451931661416, 0.23737678432765039}, {-0.025011364088128197, 0.18743451931661415, 0.23737678432765039}, {-0.21251136408812821, 0.18743451931661415, 0.23737678432765039}}, grey);  // bar_0
  addPolygon(s, {{-0.21236450068720925, 0.17488216001594004, 0.22496142261889596}, {-0.02486450068720927, 0.17488216001594004, 0.22496142261889596}, {-0.02486450068720927, 0.17488216001594004, 0.23746142261889594}, {-0.21236450068720925, 0.17488216001594004, 0.23746142261889594}}, grey);  // bar_1
  addPolygon(s, {{-0.025033610603816193, 0.17501862137178092, 0.22487272492940236}, {-0.025033610603816193, 0.18751862137178094, 0.22487272492940236}, {-0.025033610603816193, 0.18751862137178094, 0.23737272492940234}, {-0.025033610603816193, 0.17501862137178092, 0.23737272492940234}}, grey);  // bar_2
  addPolygon(s, {{-0.13765484592420352, 0.10001253937690319, 0.27494727173189143}, {-0.11265484592420352, 0.10001253937690319, 0.27494727173189143}, {-0.11265484592420352, 0.11251253937690318, 0.27494727173189143}, {-0.13765484592420352, 0.11251253937690318, 0.27494727173189143}}, grey);  // lightbox_0
  addPolygon(s, {{-0.13741760807375822, 0.10009232416485569, 0.22488492329019261}, {-0.11241760807375822, 0.10009232416485569, 0.22488492329019261}, {-0.11241760807375822, 0.10009232416485569, 0.2748849232901926}, {-0.13741760807375822, 0.10009232416485569, 0.2748849232901926}}, grey);  // lightbox_1
  addPolygon(s, {{-0.1374921032532071, 0.11246770087940985, 0.22505361142041955}, {-0.1374921032532071, 0.099967700879409857, 0.22505361142041955}, {-0.1374921032532071, 0.099967700879409857, 0.27505361142041956}, {-0.1374921032532071, 0.11246770087940985, 0.27505361142041956}}, grey);  // lightbox_4
  b.build();
  // The point where the face's form factor was 0.15 of the oracle's: the face's structure is the oracle's
  const Vec3 x{0.018617832777542948, 0.21247615530422254, 0.22425215114413191};
  const Polygon& wall = s.polygons[1];
  const SourceSample bp = b.dm->evaluate(x, wall.normal, 1, 0, 0);
  const SourceSample ex = b.oracle->evaluate(x, wall.normal, 1, 0, 0);
  EXPECT_NEAR(bp.formFactor, ex.formFactor, 1e-9 * ex.unoccludedFormFactor);  // kLabelOnlyTolerance
  const DmFace* f = b.dm->locate(x, 1, 0);
  ASSERT_NE(f, nullptr);
  EXPECT_EQ(structureString(f->backprojection.structure()), structureString(b.oracle->visibleSource(x, wall.normal, 1, 0)));
  const DmCheckResult r = checkPrintingMismatches(b, 4, 1);
  EXPECT_EQ(r.mismatchedPoints, 0u) << r.formFactorWrongPoints << " with a wrong form factor";
}

// A table's top and its side standing through the floor, their corner split by noise (the side's top
// edge 1e-2 above the top's, 4e-5 × diagonal), a partition whose top lies 6e-3 (1.4e-5 × diagonal)
// below the light: the EEE surface of the side's vertical edge, the top's edge and the partition's top
// ends on the floor where the vertical edge pierces it, and only the piercing point's lines seeded it,
// through light edges and edges near the light's plane; the partition's top is neither (stress seed
// 986, reduced: F wrong over a strip of floor, 1e-4 of F_unoccluded).
TEST(DmDegenerate, EeeSurfaceThroughTwoOccluderEdgesFromAPiercingPoint) {
  Built b;
  Scene& s = b.scene;
  const int lamp = addMaterial(s, Rgb(0), Rgb(100));
  const int grey = addMaterial(s, Rgb(0.6));
  addPolygon(s, {{-50, 37.5, 187.5}, {-50, 87.5, 187.5}, {37.5, 87.5, 187.5}, {37.5, 37.5, 187.5}}, lamp);  // light
  addPolygon(s, {{62.49587035294357, -162.50429483839287, 0.014972861685438399}, {162.49587035294357, -162.50429483839287, 0.014972861685438399}, {162.49587035294357, 162.49570516160713, 0.014972861685438399}, {62.49587035294357, 162.49570516160713, 0.014972861685438399}}, grey);  // floor_1_0
  addPolygon(s, {{99.999873209154813, -12.494735617637218, -0.011534756783146805}, {99.999873209154813, 0.0052643823627811451, -0.011534756783146805}, {99.999873209154813, 0.0052643823627811451, 49.988465243216851}, {99.999873209154813, -12.494735617637218, 49.988465243216851}}, grey);  // st0_2
  addPolygon(s, {{99.997434055075402, 62.50337945584026, 49.986333947705461}, {137.49743405507539, 62.50337945584026, 49.986333947705461}, {137.49743405507539, 137.50337945584025, 49.986333947705461}, {99.997434055075402, 137.50337945584025, 49.986333947705461}}, grey);  // ta_0
  addPolygon(s, {{100.00813500850288, 62.494768235738306, -0.0026655281352812293}, {137.50813500850288, 62.494768235738306, -0.0026655281352812293}, {137.50813500850288, 62.494768235738306, 49.997334471864718}, {100.00813500850288, 62.494768235738306, 49.997334471864718}}, grey);  // ta_1
  addPolygon(s, {{0.0033739379821698212, -125.01278564619136, -0.0061325103801229252}, {0.0033739379821698212, 124.98721435380864, -0.0061325103801229252}, {0.0033739379821698212, 124.98721435380864, 187.49386748961987}, {0.0033739379821698212, -125.01278564619136, 187.49386748961987}}, grey);  // partition
  expectComplete(b, 16);
}

// Three event curves that meet at one point in exact arithmetic, where two boxes' vertical edges (noise
// 3e-5 apart) end on the floor: an EEE curve ends where its line leaves one box's edge, the next EEE curve
// starts where it meets the other's, 3.9e-6 further on (below the chord tolerance at this scale). The
// floor's face round the gap spanned both sides of the first curve (0.29 % of the floor wrong at 16
// points per face); the ends are now joined (tol::kTraceGap; stress seed 296 reduced to 18 polygons).
TEST(DmDegenerate, EeeCurvesMeetingAcrossAGapBelowTheChordToleranceAreJoined) {
  Built b;
  Scene& s = b.scene;
  const int lamp = addMaterial(s, Rgb(0), Rgb(100));
  const int grey = addMaterial(s, Rgb(0.6));
  addPolygon(s, {{0.5, -1.25, 2.5}, {0.5, -0.5, 2.5}, {1, -0.5, 2.5}, {1, -1.25, 2.5}}, lamp);  // light
  addPolygon(s, {{-1.8750386161339512, -1.8749767118869773, -5.4218829194421616e-05}, {1.8749613838660488, -1.8749767118869773, -5.4218829194421616e-05}, {1.8749613838660488, 1.8750232881130227, -5.4218829194421616e-05}, {-1.8750386161339512, 1.8750232881130227, -5.4218829194421616e-05}}, grey);  // floor
  addPolygon(s, {{-1.4999064155627646, -0.25013490300860763, 0.00011058625039539561}, {-0.74990641556276472, -0.25013490300860763, 0.00011058625039539561}, {-0.74990641556276472, -0.25013490300860763, 0.75011058625039539}, {-1.4999064155627646, -0.25013490300860763, 0.75011058625039539}}, grey);  // box1_1
  addPolygon(s, {{-0.12493031313889461, 0.12490948936361329, 0.62488897092149354}, {-0.12493031313889461, 0.62490948936361335, 0.62488897092149354}, {-0.12493031313889461, 0.62490948936361335, 0.74988897092149354}, {-0.12493031313889461, 0.12490948936361329, 0.74988897092149354}}, grey);  // tabletop_2
  addPolygon(s, {{-1.1250884610746714, 0.62489016973373168, 0.62491796641964792}, {-0.12508846107467134, 0.62489016973373168, 0.62491796641964792}, {-0.12508846107467134, 0.12489016973373165, 0.62491796641964792}, {-1.1250884610746714, 0.12489016973373165, 0.62491796641964792}}, grey);  // tabletop_5
  addPolygon(s, {{-1.1251413642264454, 0.25005856926422293, 4.8341848459816399e-05}, {-1.1251413642264454, 0.12505856926422293, 4.8341848459816399e-05}, {-1.1251413642264454, 0.12505856926422293, 0.62504834184845981}, {-1.1251413642264454, 0.25005856926422293, 0.62504834184845981}}, grey);  // leg0_4
  addPolygon(s, {{-0.12495602139165704, 0.12488087106404747, 4.7785120419929396e-05}, {-0.12495602139165704, 0.24988087106404747, 4.7785120419929396e-05}, {-0.12495602139165704, 0.24988087106404747, 0.62504778512041992}, {-0.12495602139165704, 0.12488087106404747, 0.62504778512041992}}, grey);  // leg1_2
  addPolygon(s, {{-0.12500231593844069, 0.24996427161023668, 1.8847410722437005e-05}, {-0.25000231593844069, 0.24996427161023668, 1.8847410722437005e-05}, {-0.25000231593844069, 0.24996427161023668, 0.62501884741072244}, {-0.12500231593844069, 0.24996427161023668, 0.62501884741072244}}, grey);  // leg1_3
  addPolygon(s, {{-0.87505404902480943, 1.3750777769708233, -1.8018126887215188e-05}, {-0.12505404902480946, 1.3750777769708233, -1.8018126887215188e-05}, {-0.12505404902480946, 1.3750777769708233, 0.2499819818731128}, {-0.87505404902480943, 1.3750777769708233, 0.2499819818731128}}, grey);  // st0_1
  addPolygon(s, {{-0.87510232116899167, 1.625090611259645, 8.5079716701738065e-07}, {-0.87510232116899167, 1.375090611259645, 8.5079716701738065e-07}, {-0.87510232116899167, 1.375090611259645, 0.250000850797167}, {-0.87510232116899167, 1.625090611259645, 0.250000850797167}}, grey);  // st0_4
  addPolygon(s, {{-0.87500837074345339, 1.3750931419963923, 0.50007304994258561}, {-0.12500837074345336, 1.3750931419963923, 0.50007304994258561}, {-0.12500837074345336, 1.6250931419963923, 0.50007304994258561}, {-0.87500837074345339, 1.6250931419963923, 0.50007304994258561}}, grey);  // st1_0
  addPolygon(s, {{-0.87492022665718372, 1.3750900604950378, 0.24996913967512804}, {-0.12492022665718373, 1.3750900604950378, 0.24996913967512804}, {-0.12492022665718373, 1.3750900604950378, 0.49996913967512807}, {-0.87492022665718372, 1.3750900604950378, 0.49996913967512807}}, grey);  // st1_1
  addPolygon(s, {{-0.12495329642523971, 1.6251241436724089, 0.24990412688078201}, {-0.87495329642523967, 1.6251241436724089, 0.24990412688078201}, {-0.87495329642523967, 1.6251241436724089, 0.49990412688078201}, {-0.12495329642523971, 1.6251241436724089, 0.49990412688078201}}, grey);  // st1_3
  addPolygon(s, {{-0.87497112581378067, 1.6249425776320097, 0.25010212046925739}, {-0.12497112581378071, 1.6249425776320097, 0.25010212046925739}, {-0.12497112581378071, 1.3749425776320097, 0.25010212046925739}, {-0.87497112581378067, 1.3749425776320097, 0.25010212046925739}}, grey);  // st1_5
  addPolygon(s, {{0.37511495799989092, -0.74994702394203583, 1.3750263973716281}, {1.6251149579998909, -0.74994702394203583, 1.3750263973716281}, {1.6251149579998909, -0.62494702394203583, 1.3750263973716281}, {0.37511495799989092, -0.62494702394203583, 1.3750263973716281}}, grey);  // bar_0
  addPolygon(s, {{0.3749040268108958, -0.74990189144274721, 1.2499695951439889}, {1.6249040268108959, -0.74990189144274721, 1.2499695951439889}, {1.6249040268108959, -0.74990189144274721, 1.3749695951439889}, {0.3749040268108958, -0.74990189144274721, 1.3749695951439889}}, grey);  // bar_1
  addPolygon(s, {{1.624880260832773, -0.62509143014213664, 1.2499350463193419}, {0.37488026083277309, -0.62509143014213664, 1.2499350463193419}, {0.37488026083277309, -0.62509143014213664, 1.3749350463193419}, {1.624880260832773, -0.62509143014213664, 1.3749350463193419}}, grey);  // bar_3
  addPolygon(s, {{0.37501906678913499, -0.62485972118015332, 1.2500778924416085}, {0.37501906678913499, -0.74985972118015332, 1.2500778924416085}, {0.37501906678913499, -0.74985972118015332, 1.3750778924416085}, {0.37501906678913499, -0.62485972118015332, 1.3750778924416085}}, grey);  // bar_4
  // As the loader gives it (coordinates snapped to 1e-6 of the diagonal)
  detail::snapCoordinates(s.polygons, tol::kSnap);
  b.build();
  const DmCheckResult r = checkPrintingMismatches(b, 16, 11);
  // Before the join: 7 points in 3 faces, 0.29 % of the area, form factors 1 % off. What is left is the
  // other, unfixed class of this seed (docs/dm.md, session 15): a label-only point in a face of 1e-10 of
  // the floor along a box's edge, which the oracle labels with the edge's EV structure
  EXPECT_EQ(r.formFactorWrongPoints, 0u);
  EXPECT_LE(r.mismatchedPoints, 1u);
  EXPECT_LT(r.mismatchedArea, 1e-8 * r.totalArea);
  EXPECT_GT(r.points, 0u);
}

// Two boxes whose shared corner the noise split into two vertical edges 5e-3 apart (parallel, 1e-5 of the
// diagonal), a bar below the light and a partition through it: the EEE curves (partition's cut, box edge,
// bar edge) through either box edge end where their lines meet the plane of the two edges, all three
// curves (the two EEE and the coplanar trace of the pair) at one floor point in exact arithmetic. There
// the lines sweep past the other box's edge within 1e-6 over 0.3 of the floor, so the hit test's touch
// stopped the EEE curves 0.1 and 0.32 short of it, and a floor face of 17.9 wrapped round the end (form
// factor 2 % of the unoccluded one off). The runs are now continued to where their line meets the grazed
// edge exactly (stress seed 832 reduced to 6 polygons; 5 points wrong at 16 per face before).
TEST(DmDegenerate, EeeCurveGrazingANearParallelEdgeIsContinuedToWhereItMeetsIt) {
  Built b;
  Scene& s = b.scene;
  const int lamp = addMaterial(s, Rgb(0), Rgb(100));
  const int grey = addMaterial(s, Rgb(0.6));
  addPolygon(s, {{74.999578858671839, 25.003611665174517, 174.99372923686741}, {74.999578858671839, 112.5036116651745, 174.99372923686741}, {137.49957885867187, 112.5036116651745, 174.99372923686741}, {137.49957885867187, 25.003611665174517, 174.99372923686741}}, lamp);  // light
  addPolygon(s, {{-187.49533230969823, -187.50726181275982, 4.9121497412164734e-05}, {187.50466769030177, -187.50726181275982, 4.9121497412164734e-05}, {187.50466769030177, 187.49273818724018, 4.9121497412164734e-05}, {-187.49533230969823, 187.49273818724018, 4.9121497412164734e-05}}, grey);  // floor
  addPolygon(s, {{100.00365275757683, 25.006401079873275, -0.0061956505342542576}, {100.00365275757683, 175.00640107987329, -0.0061956505342542576}, {100.00365275757683, 175.00640107987329, 199.99380434946573}, {100.00365275757683, 25.006401079873275, 199.99380434946573}}, grey);  // partition
  addPolygon(s, {{-24.99876652076037, -25.005596921777627, -0.0033166390654037719}, {75.00123347923963, -25.005596921777627, -0.0033166390654037719}, {75.00123347923963, -25.005596921777627, 37.496683360934597}, {-24.99876652076037, -25.005596921777627, 37.496683360934597}}, grey);  // box0_1
  addPolygon(s, {{75.002900523112757, -25.001029435248245, 0.00059261604558442872}, {75.002900523112757, 12.498970564751751, 0.00059261604558442872}, {75.002900523112757, 12.498970564751751, 37.500592616045587}, {75.002900523112757, -25.001029435248245, 37.500592616045587}}, grey);  // box0_2
  addPolygon(s, {{49.99391807512788, 37.495794766747593, 162.49353570625547}, {162.49391807512788, 37.495794766747593, 162.49353570625547}, {162.49391807512788, 24.995794766747593, 162.49353570625547}, {49.99391807512788, 24.995794766747593, 162.49353570625547}}, grey);  // bar_5
  detail::snapCoordinates(s.polygons, tol::kSnap);  // as the loader gives it
  b.build();
  const DmCheckResult r = checkPrintingMismatches(b, 16, 11);
  EXPECT_EQ(r.mismatchedPoints, 0u);
  EXPECT_GT(r.points, 0u);
}

// A flush light above a bar whose faces the noise keeps apart by up to 1e-4 (2e-4 of the diagonal) beside a
// wall: the bar top's edge, the top edge of its side face and the short vertical edge of its end face
// nearly meet at one corner. The EEE surfaces (light edge, top edge, vertical edge) lie close to the EV
// plane of that corner, where every crossing the pencils' tagging tests is within the noise of the corner;
// none tagged them, though their runs light a strip of the wall 0.06 long (11 points wrong at 16 per face,
// form factor 2e-6 of the unoccluded one). Nearly meeting edge pairs now have their surfaces with every
// light edge traced (tol::kNearMeeting; stress seed 316 reduced to 6 polygons).
TEST(DmDegenerate, EeeSurfacesOfEdgesNearlyMeetingAtANoisyCornerAreTraced) {
  Built b;
  Scene& s = b.scene;
  const int lamp = addMaterial(s, Rgb(0), Rgb(100));
  const int grey = addMaterial(s, Rgb(0.6));
  addPolygon(s, {{-0.18758768005626597, 0.087435063616313979, 0.27495436297392367}, {-0.18758768005626597, 0.18743506361631398, 0.27495436297392367}, {-0.13758768005626595, 0.18743506361631398, 0.27495436297392367}, {-0.13758768005626595, 0.087435063616313979, 0.27495436297392367}}, lamp);  // light
  addPolygon(s, {{-0.2124406003430718, 0.21247615530422254, 0.00015398917416305496}, {0.21255939965692822, 0.21247615530422254, 0.00015398917416305496}, {0.21255939965692822, 0.21247615530422254, 0.27515398917416306}, {-0.2124406003430718, 0.21247615530422254, 0.27515398917416306}}, grey);  // wall+y
  addPolygon(s, {{-0.21251136408812821, 0.17493451931661416, 0.23737678432765039}, {-0.025011364088128197, 0.17493451931661416, 0.23737678432765039}, {-0.025011364088128197, 0.18743451931661415, 0.23737678432765039}, {-0.21251136408812821, 0.18743451931661415, 0.23737678432765039}}, grey);  // bar_0
  addPolygon(s, {{-0.21236450068720925, 0.17488216001594004, 0.22496142261889596}, {-0.02486450068720927, 0.17488216001594004, 0.22496142261889596}, {-0.02486450068720927, 0.17488216001594004, 0.23746142261889594}, {-0.21236450068720925, 0.17488216001594004, 0.23746142261889594}}, grey);  // bar_1
  addPolygon(s, {{-0.025033610603816193, 0.17501862137178092, 0.22487272492940236}, {-0.025033610603816193, 0.18751862137178094, 0.22487272492940236}, {-0.025033610603816193, 0.18751862137178094, 0.23737272492940234}, {-0.025033610603816193, 0.17501862137178092, 0.23737272492940234}}, grey);  // bar_2
  addPolygon(s, {{-0.21244535201966272, 0.18741516010375989, 0.22501823726167608}, {-0.02494535201966272, 0.18741516010375989, 0.22501823726167608}, {-0.02494535201966272, 0.17491516010375988, 0.22501823726167608}, {-0.21244535201966272, 0.17491516010375988, 0.22501823726167608}}, grey);  // bar_5
  detail::snapCoordinates(s.polygons, tol::kSnap);  // as the loader gives it
  b.build();
  const DmCheckResult r = checkPrintingMismatches(b, 16, 11);
  EXPECT_EQ(r.mismatchedPoints, 0u);
  EXPECT_GT(r.points, 0u);
}

}  // namespace
}  // namespace penumbra
