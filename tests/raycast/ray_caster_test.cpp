#include "raycast/ray_caster.h"

#include <gtest/gtest.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include "core/rng.h"
#include "geometry/polygon.h"
#include "geometry/tolerances.h"

namespace penumbra {
namespace {

// Hit distances come from Embree's float arithmetic: 1e-6 is a few float ulps at distances of order 1.
constexpr double kDistanceTolerance = 1e-6;

/// Adds a polygon (counter-clockwise seen from its normal side) with material 0.
int addPolygon(Scene& scene, std::vector<Vec3> vertices) {
  if (scene.materials.empty()) scene.materials.push_back({"grey", Rgb(0.5), Rgb(0)});
  Polygon p;
  p.vertices = std::move(vertices);
  p.normal = normalize(newellNormal(p.vertices));
  p.area = polygonArea(p.vertices);
  p.material = 0;
  scene.polygons.push_back(std::move(p));
  return static_cast<int>(scene.polygons.size()) - 1;
}

/// Axis-aligned square [x0,x1]×[y0,y1] at height z, normal +z.
int addSquareZ(Scene& scene, double x0, double y0, double x1, double y1, double z) {
  return addPolygon(scene, {{x0, y0, z}, {x1, y0, z}, {x1, y1, z}, {x0, y1, z}});
}

/// Axis-aligned box [lo, hi] as six outward-facing quads; returns the index of the first (bottom, -y).
int addBox(Scene& scene, const Vec3& lo, const Vec3& hi) {
  const Vec3 p000{lo.x, lo.y, lo.z}, p100{hi.x, lo.y, lo.z}, p010{lo.x, hi.y, lo.z}, p110{hi.x, hi.y, lo.z};
  const Vec3 p001{lo.x, lo.y, hi.z}, p101{hi.x, lo.y, hi.z}, p011{lo.x, hi.y, hi.z}, p111{hi.x, hi.y, hi.z};
  const int first = addPolygon(scene, {p000, p100, p101, p001});  // -y
  addPolygon(scene, {p010, p011, p111, p110});                    // +y
  addPolygon(scene, {p000, p010, p110, p100});                    // -z
  addPolygon(scene, {p001, p101, p111, p011});                    // +z
  addPolygon(scene, {p000, p001, p011, p010});                    // -x
  addPolygon(scene, {p100, p110, p111, p101});                    // +x
  return first;
}

/// A random scene: a floor, a ceiling and 60 random triangles and quads in the unit cube between them.
Scene randomScene(uint64_t seed) {
  Scene s;
  addPolygon(s, {{0, 0, 0}, {0, 0, 1}, {1, 0, 1}, {1, 0, 0}});
  addPolygon(s, {{0, 1, 0}, {1, 1, 0}, {1, 1, 1}, {0, 1, 1}});
  Rng rng(seed);
  for (int i = 0; i < 60; ++i) {
    const Vec3 c{rng.uniform(), 0.1 + 0.8 * rng.uniform(), rng.uniform()};
    const Vec3 n = normalize(Vec3{rng.uniform() - 0.5, rng.uniform() - 0.5, rng.uniform() - 0.5});
    const Vec3 u = anyOrthogonal(n), v = cross(n, u);
    const double r = 0.05 + 0.1 * rng.uniform();
    if (i % 2 == 0) {
      addPolygon(s, {c + u * r, c + v * r, c - u * r - v * r});
    } else {
      addPolygon(s, {c + u * r, c + v * r, c - u * r, c - v * r});
    }
  }
  return s;
}

/// A uniform point on the (convex) polygon p of the scene.
Vec3 pointOn(const Scene& s, int p, Rng& rng) {
  const std::vector<Vec3>& v = s.polygons[p].vertices;
  const size_t tri = 1 + static_cast<size_t>(rng.uniform() * static_cast<double>(v.size() - 2));
  double a = rng.uniform(), b = rng.uniform();
  if (a + b > 1) a = 1 - a, b = 1 - b;
  return v[0] + (v[tri] - v[0]) * a + (v[tri + 1] - v[0]) * b;
}

std::vector<Segment> randomSegments(const Scene& s, int count, uint64_t seed) {
  Rng rng(seed);
  std::vector<Segment> segments;
  const int n = static_cast<int>(s.polygons.size());
  for (int i = 0; i < count; ++i) {
    const int a = std::min(n - 1, static_cast<int>(rng.uniform() * n));
    const int b = std::min(n - 1, static_cast<int>(rng.uniform() * n));
    Segment seg{pointOn(s, a, rng), pointOn(s, b, rng), a, b};
    if (i % 7 == 0) seg.ignoreA = -1;  // some segments ignore nothing at one end
    if (i % 11 == 0) seg.to = seg.from;  // and some are degenerate
    segments.push_back(seg);
  }
  return segments;
}

TEST(RayCaster, HitDistanceOnUnitQuad) {
  Scene s;
  addSquareZ(s, 0, 0, 1, 1, 2);
  RayCaster rc(s);
  EXPECT_EQ(rc.triangleCount(), 2);

  Hit h = rc.closestHit({0.3, 0.4, 0}, {0, 0, 1});
  ASSERT_EQ(h.polygon, 0);
  EXPECT_NEAR(h.t, 2, kDistanceTolerance);
  EXPECT_NEAR(h.point.x, 0.3, kDistanceTolerance);
  EXPECT_NEAR(h.point.y, 0.4, kDistanceTolerance);
  EXPECT_NEAR(h.point.z, 2, kDistanceTolerance);

  // t is in units of |dir|: a direction of length 4 reaches the quad at t = 0.5
  h = rc.closestHit({0.3, 0.4, 0}, {0, 0, 4});
  ASSERT_EQ(h.polygon, 0);
  EXPECT_NEAR(h.t, 0.5, kDistanceTolerance);
  EXPECT_NEAR(h.point.z, 2, kDistanceTolerance);

  // Oblique ray, from above (back side: no culling)
  const Vec3 o{-1, -0.5, 5}, target{0.7, 0.2, 2};
  h = rc.closestHit(o, normalize(target - o));
  ASSERT_EQ(h.polygon, 0);
  EXPECT_NEAR(h.t, distance(o, target), kDistanceTolerance);
  EXPECT_NEAR(distance(h.point, target), 0, kDistanceTolerance);
}

TEST(RayCaster, Miss) {
  Scene s;
  addSquareZ(s, 0, 0, 1, 1, 2);
  RayCaster rc(s);
  EXPECT_EQ(rc.closestHit({0.5, 0.5, 0}, {0, 0, -1}).polygon, -1);  // pointing away
  EXPECT_EQ(rc.closestHit({1.5, 0.5, 0}, {0, 0, 1}).polygon, -1);   // beside
  EXPECT_EQ(rc.closestHit({0.5, 0.5, 0}, {0, 0, 1}, 0, 1.5).polygon, -1);  // tMax short of the quad
  EXPECT_EQ(rc.closestHit({0.5, 0.5, 0}, {0, 0, 1}, 2.5).polygon, -1);     // tMin beyond the quad
  EXPECT_EQ(rc.closestHit({0.5, 0.5, 0}, {0, 0, 1}, 3, 1).polygon, -1);    // empty range
  EXPECT_EQ(rc.closestHit({0.5, 0.5, 0}, {0, 0, 1}, 0, 2.5).polygon, 0);
}

TEST(RayCaster, EmptyScene) {
  Scene s;
  RayCaster rc(s);
  EXPECT_EQ(rc.triangleCount(), 0);
  EXPECT_EQ(rc.closestHit({0, 0, 0}, {0, 0, 1}).polygon, -1);
  EXPECT_FALSE(rc.occluded(Segment{{0, 0, 0}, {1, 1, 1}}));
}

TEST(RayCaster, TriangleVersusQuad) {
  Scene s;
  const int tri = addPolygon(s, {{0, 0, 1}, {1, 0, 1}, {0, 1, 1}});
  const int quad = addSquareZ(s, 2, 0, 3, 1, 1);
  const int hexagon = addPolygon(s, {{5, 0, 1}, {6, 0, 1}, {6.5, 0.5, 1}, {6, 1, 1}, {5, 1, 1}, {4.5, 0.5, 1}});
  RayCaster rc(s);
  EXPECT_EQ(rc.triangleCount(), 1 + 2 + 4);
  // (0.7, 0.7) is outside the triangle's hypotenuse, (2.7, 0.7) inside the quad
  EXPECT_EQ(rc.closestHit({0.2, 0.2, 0}, {0, 0, 1}).polygon, tri);
  EXPECT_EQ(rc.closestHit({0.7, 0.7, 0}, {0, 0, 1}).polygon, -1);
  EXPECT_EQ(rc.closestHit({2.2, 0.2, 0}, {0, 0, 1}).polygon, quad);
  EXPECT_EQ(rc.closestHit({2.7, 0.7, 0}, {0, 0, 1}).polygon, quad);
  // Every fan triangle of the hexagon maps back to it
  for (const Vec3 p : {Vec3{4.6, 0.5, 0}, Vec3{5.5, 0.1, 0}, Vec3{5.5, 0.9, 0}, Vec3{6.4, 0.5, 0}})
    EXPECT_EQ(rc.closestHit(p, {0, 0, 1}).polygon, hexagon);
  EXPECT_EQ(rc.closestHit({4.6, 0.05, 0}, {0, 0, 1}).polygon, -1);  // cut-off corner
}

TEST(RayCaster, IgnoredPolygonIsSkipped) {
  Scene s;
  const int front = addSquareZ(s, 0, 0, 1, 1, 1);
  const int back = addSquareZ(s, 0, 0, 1, 1, 2);
  RayCaster rc(s);
  EXPECT_EQ(rc.closestHit({0.5, 0.5, 0}, {0, 0, 1}).polygon, front);
  const Hit h = rc.closestHit({0.5, 0.5, 0}, {0, 0, 1}, 0, INFINITY, front);
  ASSERT_EQ(h.polygon, back);
  EXPECT_NEAR(h.t, 2, kDistanceTolerance);
  EXPECT_EQ(rc.closestHit({0.5, 0.5, 0}, {0, 0, 1}, 0, INFINITY, back).polygon, front);
  // A ray leaving the front quad from its surface, ignoring it, reaches the back quad
  EXPECT_EQ(rc.closestHit({0.5, 0.5, 1}, {0, 0, 1}, 0, INFINITY, front).polygon, back);
}

// A ray lying in the plane of a polygon does not hit it: Embree's watertight test finds the ray on all
// three edges (zero Plücker products) but then rejects the zero determinant. This holds exactly for
// representable in-plane rays; a ray tilted by a few ulps may hit or miss (sampled visibility accepts it).
TEST(RayCaster, GrazingRayInPlaneOfPolygonMisses) {
  Scene s;
  const int flat = addSquareZ(s, 0, 0, 1, 1, 1);
  const int wall = addPolygon(s, {{2, 0, 0}, {2, 1, 0}, {2, 1, 2}, {2, 0, 2}});  // x = 2 plane
  RayCaster rc(s);
  // Along the quad's plane, through its interior, its diagonal and along its edge
  const Hit h = rc.closestHit({-1, 0.5, 1}, {1, 0, 0});
  EXPECT_EQ(h.polygon, wall);  // passes through the flat quad, stops at the wall
  EXPECT_NEAR(h.t, 3, kDistanceTolerance);
  EXPECT_EQ(rc.closestHit({-1, -1, 1}, {1, 1, 0}).polygon, -1);  // along the diagonal, then past the wall
  EXPECT_NE(rc.closestHit({-1, 0, 1}, {1, 0, 0}).polygon, flat);  // along its edge (the wall's edge: either)
  EXPECT_EQ(rc.closestHit({-1, 0.3, 1}, {1, 0, 0}).polygon, wall);
  // A shadow segment in the plane of a polygon is not blocked by it
  EXPECT_FALSE(rc.occluded(Segment{{-1, 0.5, 1}, {1.5, 0.5, 1}}));
}

// Fan triangulation splits a quad along its diagonal 0–2; rays through the diagonal, and through an
// edge shared by two separate polygons, must hit (RTC_SCENE_FLAG_ROBUST: watertight traversal).
TEST(RayCaster, SharedEdgeIsWatertight) {
  Scene s;
  const int quad = addSquareZ(s, 0, 0, 1, 1, 1);                // diagonal (0,0)–(1,1)
  const int left = addSquareZ(s, 2, 0, 2.5, 1, 1);              // shares the edge x = 2.5 ...
  const int right = addSquareZ(s, 2.5, 0, 3, 1, 1);             // ... with this one
  const int skew = addPolygon(s, {{4, 0, 1}, {5.3, 0.1, 1.2}, {5.1, 1.3, 0.9}, {3.9, 0.8, 0.7}});
  RayCaster rc(s);
  Rng rng(3);
  int misses = 0;
  for (int i = 0; i < 10000; ++i) {
    const double u = rng.uniform();
    // Axis-parallel rays exactly on the diagonal and on the shared edge
    misses += rc.closestHit({u, u, 0}, {0, 0, 1}).polygon != quad;
    const int h = rc.closestHit({2.5, u, 0}, {0, 0, 1}).polygon;
    misses += h != left && h != right;
    // Oblique rays aimed at points of the diagonals of the quad and of a non-axis-aligned polygon
    const Vec3 o{rng.uniform() * 4 - 1, rng.uniform() * 4 - 1, -2 - rng.uniform()};
    misses += rc.closestHit(o, Vec3{u, u, 1} - o).polygon != quad;
    const std::vector<Vec3>& v = s.polygons[skew].vertices;
    misses += rc.closestHit(o, lerp(v[0], v[2], u) - o).polygon != skew;
  }
  EXPECT_EQ(misses, 0);
}

TEST(RayCaster, OcclusionBetweenParallelSquares) {
  Scene s;
  const int bottom = addSquareZ(s, 0, 0, 1, 1, 0);
  const int top = addSquareZ(s, 0, 0, 1, 1, 2);
  {
    Scene between = s;
    addSquareZ(between, 0.25, 0.25, 0.75, 0.75, 1);
    RayCaster rc(between);
    EXPECT_TRUE(rc.occluded(Segment{{0.5, 0.5, 0}, {0.5, 0.5, 2}, bottom, top}));
    EXPECT_TRUE(rc.occluded(Segment{{0.5, 0.5, 2}, {0.5, 0.5, 0}, top, bottom}));  // either direction
    EXPECT_TRUE(rc.occluded(Segment{{0.1, 0.1, 0}, {0.9, 0.9, 2}, bottom, top}));
    EXPECT_FALSE(rc.occluded(Segment{{0.1, 0.1, 0}, {0.1, 0.1, 2}, bottom, top}));  // past its side
  }
  {
    Scene beside = s;
    addSquareZ(beside, 2, 0, 3, 1, 1);
    RayCaster rc(beside);
    EXPECT_FALSE(rc.occluded(Segment{{0.5, 0.5, 0}, {0.5, 0.5, 2}, bottom, top}));
    EXPECT_FALSE(rc.occluded(Segment{{0, 0, 0}, {1, 1, 2}, bottom, top}));
  }
}

TEST(RayCaster, SegmentShorterThanMarginIsNotOccluded) {
  Scene s;
  addSquareZ(s, 0, 0, 1, 1, 1);
  RayCaster rc(s);
  const double e = rc.segmentEpsilon();
  EXPECT_GT(e, 0);
  EXPECT_FALSE(rc.occluded(Segment{{0.5, 0.5, 1}, {0.5, 0.5, 1}}));
  EXPECT_FALSE(rc.occluded(Segment{{0.5, 0.5, 1 - 0.5 * e}, {0.5, 0.5, 1 + 0.5 * e}}));
  EXPECT_TRUE(rc.occluded(Segment{{0.5, 0.5, 0.5}, {0.5, 0.5, 1.5}}));
}

// A room (floor, ceiling, four walls): segments between floor and ceiling points, corners and edge points
// included, ignore floor and ceiling; the walls meeting at those corners and edges start or stop exactly
// at the ends (excluded by the margin) or contain the whole segment (in-plane: no hit).
TEST(RayCaster, SegmentBetweenSurfacesMissesThemEvenAtEdgesAndCorners) {
  Scene s;
  const int floor = addPolygon(s, {{0, 0, 0}, {0, 0, 1}, {1, 0, 1}, {1, 0, 0}});
  const int ceiling = addPolygon(s, {{0, 1, 0}, {1, 1, 0}, {1, 1, 1}, {0, 1, 1}});
  addPolygon(s, {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}});  // z = 0
  addPolygon(s, {{0, 0, 1}, {0, 1, 1}, {1, 1, 1}, {1, 0, 1}});  // z = 1
  addPolygon(s, {{0, 0, 0}, {0, 1, 0}, {0, 1, 1}, {0, 0, 1}});  // x = 0
  addPolygon(s, {{1, 0, 0}, {1, 0, 1}, {1, 1, 1}, {1, 1, 0}});  // x = 1
  RayCaster rc(s);
  std::vector<Vec3> floorPoints, ceilingPoints;
  for (double x : {0.0, 0.5, 1.0}) {
    for (double z : {0.0, 0.3, 1.0}) {
      floorPoints.push_back({x, 0, z});
      ceilingPoints.push_back({x, 1, z});
    }
  }
  for (const Vec3& a : floorPoints) {
    for (const Vec3& b : ceilingPoints) {
      EXPECT_FALSE(rc.occluded(Segment{a, b, floor, ceiling})) << "from " << a.x << "," << a.z << " to " << b.x << "," << b.z;
      EXPECT_FALSE(rc.occluded(Segment{b, a, ceiling, floor}));
    }
  }
  // Not ignoring the end polygons, a corner-to-corner diagonal still leaves them at t = 0 and 1
  EXPECT_FALSE(rc.occluded(Segment{{0, 0, 0}, {1, 1, 1}}));
}

// The Cornell-box trap: a light lying in the ceiling plane, overlapping the ceiling. Shadow rays leave the
// light through the ceiling exactly at their start, which the margin excludes.
TEST(RayCaster, LightCoplanarWithCeilingDoesNotOccludeItsOwnRays) {
  Scene s;
  const int floor = addPolygon(s, {{0, 0, 0}, {0, 0, 1}, {1, 0, 1}, {1, 0, 0}});
  const int ceiling = addPolygon(s, {{0, 1, 0}, {0, 1, 1}, {1, 1, 1}, {1, 1, 0}});
  const int light = addPolygon(s, {{0.4, 1, 0.4}, {0.4, 1, 0.6}, {0.6, 1, 0.6}, {0.6, 1, 0.4}});
  RayCaster rc(s);
  Rng rng(5);
  int blocked = 0;
  for (int i = 0; i < 1000; ++i) {
    const Segment seg{pointOn(s, light, rng), pointOn(s, floor, rng), light, floor};
    blocked += rc.occluded(seg);
  }
  EXPECT_EQ(blocked, 0);
  (void)ceiling;
}

/// Shadow segments from a light above a floor to floor points on the +x bottom edge of a box standing on
/// the floor (its bottom corners included) or up to `outside` beyond it; the light lies entirely on the
/// +x side, so only the box's +x face touches the segments, at their floor end. Returns the number
/// reported occluded.
int touchingEdgeOcclusions(const RayCasterOptions& options, double outside, bool reversed) {
  Scene s;
  const int floor = addPolygon(s, {{0, 0, 0}, {0, 0, 1}, {1, 0, 1}, {1, 0, 0}});
  addBox(s, {0.4, 0, 0.4}, {0.6, 0.3, 0.6});
  const int light = addPolygon(s, {{0.65, 1, 0.2}, {1, 1, 0.2}, {1, 1, 0.8}, {0.65, 1, 0.8}});
  RayCaster rc(s, options);
  Rng rng(11);
  int blocked = 0;
  for (int i = 0; i < 10000; ++i) {
    double z = 0.4 + 0.2 * rng.uniform();
    if (i % 100 == 0) z = 0.4;  // the box's bottom corners
    if (i % 100 == 1) z = 0.6;
    const Vec3 onFloor{0.6 + outside * rng.uniform(), 0, z};
    const Vec3 onLight = pointOn(s, light, rng);
    blocked += rc.occluded(reversed ? Segment{onFloor, onLight, floor, light} : Segment{onLight, onFloor, light, floor});
  }
  return blocked;
}

// A box resting on the floor touches it along its bottom edges: a floor point on that edge is visible
// from a light on the edge's outer side, and the +x face that meets the segment at its very end must not
// occlude it. Regression for the float trap: with the margin at tol::kRayEpsilon × diagonal only (1.7e-7
// here, about 3 float ulps of the coordinates) Embree's float end points fall inside the box often enough
// to report a large fraction of these segments occluded.
TEST(RayCaster, PolygonTouchingEndPointDoesNotOcclude) {
  EXPECT_EQ(touchingEdgeOcclusions({}, 0, false), 0);
  EXPECT_EQ(touchingEdgeOcclusions({}, 0, true), 0);
  EXPECT_EQ(touchingEdgeOcclusions({}, 1e-6, false), 0);
  RayCasterOptions bare;
  bare.segmentEpsilon = tol::kRayEpsilon * std::sqrt(3.0);
  const int bareCount = touchingEdgeOcclusions(bare, 0, false);
  std::printf("touching edge, margin tol::kRayEpsilon x diagonal only: %d of 10000 falsely occluded\n", bareCount);
  // ...and points under the box, beyond the margin, are occluded (by its +x face)
  Scene s;
  const int floor = addPolygon(s, {{0, 0, 0}, {0, 0, 1}, {1, 0, 1}, {1, 0, 0}});
  addBox(s, {0.4, 0, 0.4}, {0.6, 0.3, 0.6});
  RayCaster rc(s);
  EXPECT_TRUE(rc.occluded(Segment{{0.8, 1, 0.5}, {0.6 - 1e-3, 0, 0.5}, -1, floor}));
  EXPECT_FALSE(rc.occluded(Segment{{0.8, 1, 0.5}, {0.6, 0, 0.5}, -1, floor}));
}

TEST(RayCaster, BatchedOcclusionEqualsSingle) {
  const Scene s = randomScene(1);
  RayCaster rc(s);
  const std::vector<Segment> segments = randomSegments(s, 10000, 2);
  std::unique_ptr<bool[]> batched(new bool[segments.size()]);
  rc.occluded(segments, std::span<bool>(batched.get(), segments.size()));
  int differ = 0, blocked = 0;
  for (size_t i = 0; i < segments.size(); ++i) {
    const bool single = rc.occluded(segments[i]);
    differ += single != batched[i];
    blocked += single;
  }
  EXPECT_EQ(differ, 0);
  // The test is only meaningful if both outcomes occur often
  EXPECT_GT(blocked, 1000);
  EXPECT_LT(blocked, 9000);
}

TEST(RayCaster, BatchedClosestHitEqualsSingle) {
  const Scene s = randomScene(4);
  RayCaster rc(s);
  Rng rng(5);
  std::vector<Vec3> origins, dirs;
  std::vector<Ray> rays;
  for (int i = 0; i < 10000; ++i) {
    const Vec3 o{rng.uniform(), rng.uniform(), rng.uniform()};
    const Vec3 d{rng.uniform() - 0.5, rng.uniform() - 0.5, rng.uniform() - 0.5};
    origins.push_back(o);
    dirs.push_back(d);
    rays.push_back({o, d, 0.01 * (i % 3), i % 5 == 0 ? 0.5 : INFINITY, i % 2 == 0 ? rc.closestHit(o, d).polygon : -1});
  }
  std::vector<Hit> plain(origins.size()), ranged(rays.size());
  rc.closestHit(origins, dirs, plain);
  rc.closestHit(rays, ranged);
  int differ = 0, hits = 0;
  for (size_t i = 0; i < rays.size(); ++i) {
    const Hit a = rc.closestHit(origins[i], dirs[i]);
    differ += a.polygon != plain[i].polygon || a.t != plain[i].t;
    const Hit b = rc.closestHit(rays[i].origin, rays[i].dir, rays[i].tMin, rays[i].tMax, rays[i].ignore);
    differ += b.polygon != ranged[i].polygon || b.t != ranged[i].t || !(b.point == ranged[i].point);
    hits += b.polygon >= 0;
  }
  EXPECT_EQ(differ, 0);
  EXPECT_GT(hits, 1000);
}

TEST(RayCaster, MultiThreadedBatchesEqualSingleThreaded) {
  const Scene s = randomScene(6);
  RayCaster rc(s);
  const std::vector<Segment> segments = randomSegments(s, 100000, 7);
  const size_t n = segments.size();
  std::unique_ptr<bool[]> serial(new bool[n]), parallel(new bool[n]), parallelSingle(new bool[n]);
  rc.occluded(segments, std::span<bool>(serial.get(), n));
  const uint64_t before = rc.raysCast();
  tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 500), [&](const tbb::blocked_range<size_t>& r) {
    rc.occluded(std::span<const Segment>(segments).subspan(r.begin(), r.size()),
                std::span<bool>(parallel.get() + r.begin(), r.size()));
  });
  const uint64_t batchedRays = rc.raysCast() - before;
  tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 100), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t i = r.begin(); i != r.end(); ++i) parallelSingle[i] = rc.occluded(segments[i]);
  });
  int differ = 0;
  for (size_t i = 0; i < n; ++i) differ += serial[i] != parallel[i] || serial[i] != parallelSingle[i];
  EXPECT_EQ(differ, 0);
  // Every thread's count arrives: both parallel passes cast as many rays as the serial one
  EXPECT_EQ(rc.raysCast() - before, 2 * batchedRays);
  EXPECT_EQ(before, batchedRays);
}

TEST(RayCaster, RaysCastCountsEveryRayGivenToEmbree) {
  Scene s;
  addSquareZ(s, 0, 0, 1, 1, 1);
  RayCaster rc(s);
  EXPECT_EQ(rc.raysCast(), 0u);
  rc.closestHit({0.5, 0.5, 0}, {0, 0, 1});
  rc.occluded(Segment{{0.5, 0.5, 0}, {0.5, 0.5, 2}});
  rc.occluded(Segment{{0.5, 0.5, 0}, {0.5, 0.5, 0}});  // degenerate: no ray
  rc.closestHit({0.5, 0.5, 0}, {0, 0, 1}, 2, 1);        // empty range: no ray
  EXPECT_EQ(rc.raysCast(), 2u);
  std::vector<Segment> segments(37, Segment{{0.5, 0.5, 0}, {0.5, 0.5, 2}});
  segments[5].to = segments[5].from;
  std::unique_ptr<bool[]> out(new bool[segments.size()]);
  rc.occluded(segments, std::span<bool>(out.get(), segments.size()));
  EXPECT_EQ(rc.raysCast(), 2u + 36u);
  EXPECT_FALSE(out[5]);
  EXPECT_TRUE(out[36]);
  std::vector<Vec3> origins(20, Vec3{0.5, 0.5, 0}), dirs(20, Vec3{0, 0, 1});
  std::vector<Hit> hits(20);
  rc.closestHit(origins, dirs, hits);
  EXPECT_EQ(rc.raysCast(), 2u + 36u + 20u);
}

}  // namespace
}  // namespace penumbra

namespace penumbra {
namespace {

TEST(RayCaster, TwoSidedSurfaceIsHitOnTheSideFacingTheRay) {
  // A square in z = 0 facing +z (polygon 0), its twin facing -z (polygon 2), and a square at z = 1 (1).
  Scene scene;
  addPolygon(scene, {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}});
  addPolygon(scene, {{0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}});
  addPolygon(scene, {{0, 1, 0}, {1, 1, 0}, {1, 0, 0}, {0, 0, 0}});
  scene.polygons[0].twin = 2;
  scene.polygons[2].twin = 0;
  RayCaster caster(scene);
  EXPECT_EQ(caster.triangleCount(), 4);  // the twins are one surface
  EXPECT_EQ(caster.closestHit({0.5, 0.5, 0.5}, {0, 0, -1}).polygon, 0);   // from above: the +z side
  EXPECT_EQ(caster.closestHit({0.5, 0.5, -0.5}, {0, 0, 1}).polygon, 2);   // from below: the -z side
  // Ignoring either side ignores the surface: a ray leaving it upwards finds the upper square.
  EXPECT_EQ(caster.closestHit({0.5, 0.5, 0}, {0, 0, 1}, 0, INFINITY, 2).polygon, 1);
  EXPECT_EQ(caster.closestHit({0.5, 0.5, 0}, {0, 0, -1}, 0, INFINITY, 0).polygon, -1);
  EXPECT_FALSE(caster.occluded(Segment{{0.5, 0.5, 0}, {0.5, 0.5, 1}, 2, 1}));
  EXPECT_TRUE(caster.occluded(Segment{{0.5, 0.5, -1}, {0.5, 0.5, 1}, -1, 1}));
}

}  // namespace
}  // namespace penumbra
