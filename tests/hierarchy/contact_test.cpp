// Hidden contact footprints as mesh boundaries (hierarchy/contact.h): the pieces tile the receiver, the
// footprint is a piece of its own, and only parallel polygons lying on or hanging just in front of a
// receiver cut it.
#include <gtest/gtest.h>

#include <cmath>

#include "geometry/polygon.h"
#include "hierarchy/contact.h"
#include "support/build_scene.h"

using namespace penumbra;
using namespace penumbra::testing;

namespace {

/// Pieces of input polygon `poly` in the split scene.
std::vector<int> piecesOf(const std::vector<int>& origin, int poly) {
  std::vector<int> out;
  for (size_t i = 0; i < origin.size(); ++i)
    if (origin[i] == poly) out.push_back(static_cast<int>(i));
  return out;
}

/// Checks that the pieces of `poly` tile it: same plane and normal, convex, areas summing to its area
/// (1e-12 relative: the cuts only interpolate points on its edges), and returns the pieces' areas.
std::vector<double> checkTiling(const Scene& in, const Scene& out, const std::vector<int>& origin, int poly) {
  std::vector<double> areas;
  double sum = 0;
  for (int p : piecesOf(origin, poly)) {
    const Polygon& piece = out.polygons[p];
    EXPECT_TRUE(isConvex(piece.vertices));
    EXPECT_GT(dot(normalize(newellNormal(piece.vertices)), in.polygons[poly].normal), 1 - 1e-12);
    for (const Vec3& v : piece.vertices)
      EXPECT_NEAR(dot(in.polygons[poly].normal, v - in.polygons[poly].vertices[0]), 0, 1e-12);
    EXPECT_NEAR(piece.area, polygonArea(piece.vertices), 1e-15);
    EXPECT_EQ(piece.material, in.polygons[poly].material);
    areas.push_back(piece.area);
    sum += piece.area;
  }
  EXPECT_NEAR(sum, in.polygons[poly].area, 1e-12 * in.polygons[poly].area);
  return areas;
}

bool hasArea(const std::vector<double>& areas, double a) {
  for (double x : areas)
    if (std::fabs(x - a) < 1e-12) return true;
  return false;
}

}  // namespace

TEST(ContactSplit, BoxOnTheFloorCutsItsFootprint) {
  Scene s;
  const int m = addMaterial(s, Rgb(0.5));
  const int floor = addRectZ(s, 0, 4, 0, 3, 0, true, m);
  addRectZ(s, 1, 1.5, 1, 1.8, 0, false, m);    // the box's bottom face, on the floor, facing down
  addRectZ(s, 1, 1.5, 1, 1.8, 0.4, true, m);   // its top, far above: cuts nothing
  std::vector<int> origin;
  ContactSplitStats st;
  const Scene out = splitContactFootprints(s, {}, &st, &origin);
  EXPECT_EQ(st.receiversSplit, 1);
  const std::vector<double> areas = checkTiling(s, out, origin, floor);
  EXPECT_EQ(areas.size(), 5u);  // four around the footprint, the footprint itself
  EXPECT_TRUE(hasArea(areas, 0.5 * 0.8));
  // The bottom face is wholly covered by the floor: nothing to cut on it
  EXPECT_EQ(piecesOf(origin, 1).size(), 1u);
  EXPECT_EQ(piecesOf(origin, 2).size(), 1u);
}

TEST(ContactSplit, LightHangingBelowTheCeilingCutsIt) {
  // A one-sided light 5 mm below the ceiling, facing down like the ceiling: the ceiling sees its back
  Scene s;
  const int m = addMaterial(s, Rgb(0.8));
  const int lamp = addMaterial(s, Rgb(0.0), Rgb(10.0));
  const int ceiling = addRectZ(s, 0, 4, 0, 4, 2.7, false, m);
  const int light = addRectZ(s, 1.5, 2.5, 2, 2.6, 2.695, false, lamp);
  std::vector<int> origin;
  const Scene out = splitContactFootprints(s, {}, nullptr, &origin);
  const std::vector<double> areas = checkTiling(s, out, origin, ceiling);
  EXPECT_EQ(areas.size(), 5u);
  EXPECT_TRUE(hasArea(areas, 1.0 * 0.6));
  ASSERT_EQ(out.lights.size(), 1u);
  EXPECT_EQ(out.lights[0], light);  // input polygons keep their index
}

TEST(ContactSplit, RotatedFootprintAndTwoFootprintsTile) {
  Scene s;
  const int m = addMaterial(s, Rgb(0.5));
  const int desk = addRectZ(s, 0, 2, 0, 1, 0.75, true, m);
  // A book rotated by 30° and a keyboard, both lying on the desk (bottom faces facing down)
  const double c = std::cos(0.5236), sn = std::sin(0.5236);
  std::vector<Vec3> book;
  for (auto [u, v] : {std::pair{0.0, 0.0}, {0.0, 0.2}, {0.3, 0.2}, {0.3, 0.0}})
    book.push_back({1.4 + c * u - sn * v, 0.4 + sn * u + c * v, 0.75});
  addPolygon(s, book, m);
  addRectZ(s, 0.2, 0.7, 0.1, 0.3, 0.75, false, m);
  std::vector<int> origin;
  ContactSplitStats st;
  const Scene out = splitContactFootprints(s, {}, &st, &origin);
  EXPECT_EQ(st.footprints, 2);
  checkTiling(s, out, origin, desk);
  // Every piece lies inside or outside each footprint (none straddles an outline), and the pieces
  // inside add up to the footprint (the book's edge lines may cut the keyboard's into several)
  auto inside = [](const std::vector<Vec3>& quad, const Vec3& x, double slack) {
    for (size_t k = 0; k < 4; ++k)
      if (dot(cross(quad[(k + 1) % 4] - quad[k], x - quad[k]), Vec3{0, 0, 1}) < -slack) return false;
    return true;
  };
  const std::vector<Vec3> keyboard = {{0.2, 0.1, 0.75}, {0.7, 0.1, 0.75}, {0.7, 0.3, 0.75}, {0.2, 0.3, 0.75}};
  const std::vector<Vec3> bookUp(book.rbegin(), book.rend());  // counter-clockwise seen from above
  for (const auto& [fp, area] : {std::pair{bookUp, 0.3 * 0.2}, {keyboard, 0.5 * 0.2}}) {
    double in = 0;
    for (int p : piecesOf(origin, desk)) {
      const Polygon& piece = out.polygons[p];
      if (!inside(fp, polygonCentroid(piece.vertices), 0)) continue;
      for (const Vec3& v : piece.vertices) EXPECT_TRUE(inside(fp, v, 1e-12));
      in += piece.area;
    }
    EXPECT_NEAR(in, area, 1e-12);
  }
}

TEST(ContactSplit, OnlyParallelPolygonsWithinTheGapCut) {
  Scene s;
  const int m = addMaterial(s, Rgb(0.5));
  addRectZ(s, 0, 4, 0, 4, 0, true, m);
  addRectZ(s, 1, 2, 1, 2, 0, true, m);      // a decal: coplanar, facing the same way: hides nothing
  addRectZ(s, 2.5, 3, 2.5, 3, 0.2, false, m);  // 0.2 above a 0.7 m square: beyond the 2 % gap
  addPolygon(s, {{1, 3, 0.001}, {2, 3, 0.001}, {2, 3.5, 0.3}}, m);  // tilted, touching: not parallel
  ContactSplitStats st;
  const Scene out = splitContactFootprints(s, {}, &st);
  EXPECT_EQ(st.receiversSplit, 0);
  EXPECT_EQ(out.polygons.size(), s.polygons.size());
}

TEST(ContactSplit, FootprintOverhangingTheReceiverIsClipped) {
  // A slab wider than the post it rests on covers all of the post's top (no cut there); the slab's
  // underside is cut along the post's top.
  Scene s;
  const int m = addMaterial(s, Rgb(0.5));
  const int post = addRectZ(s, 0.4, 0.6, 0.4, 0.6, 0.7, true, m);
  const int slab = addRectZ(s, 0, 1, 0, 1, 0.7, false, m);
  std::vector<int> origin;
  const Scene out = splitContactFootprints(s, {}, nullptr, &origin);
  EXPECT_EQ(piecesOf(origin, post).size(), 1u);
  const std::vector<double> areas = checkTiling(s, out, origin, slab);
  EXPECT_EQ(areas.size(), 5u);
  EXPECT_TRUE(hasArea(areas, 0.2 * 0.2));
}
