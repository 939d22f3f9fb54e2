// The mixed discontinuity-mesh hierarchy: a partition of every receiver into quadtree cells and
// triangles that follows the shadows, with consistent areas, neighbours and coverage.
#include "hierarchy/dm_hierarchy.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <numbers>

#include "dm/discontinuity_mesh.h"
#include "geometry/polygon.h"
#include "raycast/ray_caster.h"
#include "scene/scene.h"
#include "support/build_scene.h"
#include "support/built_dm.h"
#include "visibility/exact_visibility.h"

using namespace penumbra;
using penumbra::testing::BoxUnderTable;
using penumbra::testing::boxUnderTable;

namespace {

using P2 = std::array<double, 2>;

/// A shipped scene's discontinuity mesh and the mixed hierarchy on it.
struct Fixture : Built {
  std::unique_ptr<Mesh> mesh;
  DmHierarchyStats stats;
  explicit Fixture(const std::string& name, double minArea = 0, const DmHierarchyOptions& options = {}) {
    scene = shippedScene(name);
    build();
    double maxArea = 0;
    for (const Polygon& p : scene.polygons) maxArea = std::max(maxArea, p.area);
    mesh = std::make_unique<Mesh>(Mesh::fromScene(scene, minArea > 0 ? minArea : maxArea / 4096, false));
    stats = buildDmHierarchy(*mesh, *dm, options);
  }
};

double cross(const P2& a, const P2& b, const P2& c) {
  return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
}

double area2(const std::vector<P2>& p) {
  double a = 0;
  for (size_t i = 0; i < p.size(); ++i) a += p[i][0] * p[(i + 1) % p.size()][1] - p[(i + 1) % p.size()][0] * p[i][1];
  return 0.5 * a;
}

/// Area of convex counter-clockwise `a` ∩ convex counter-clockwise `b`, by vertex enumeration (an oracle
/// independent of the production clipper, geometry/clip.h): the intersection's corners are the vertices
/// of each inside the other and the crossings of their edges; sorted by angle about their mean, they
/// bound it. A point within distance `slack` outside the other's edges counts as inside (the rounding
/// of points on the other's boundary); the area this can add is at most slack × the perimeter.
double intersectionArea(const std::vector<P2>& a, const std::vector<P2>& b, double slack) {
  std::vector<P2> pts;
  auto inside = [&](const std::vector<P2>& poly, const P2& q) {
    for (size_t k = 0; k < poly.size(); ++k) {
      const P2& s = poly[k];
      const P2& t = poly[(k + 1) % poly.size()];
      if (cross(s, t, q) < -slack * std::hypot(t[0] - s[0], t[1] - s[1])) return false;
    }
    return true;
  };
  for (const P2& q : a)
    if (inside(b, q)) pts.push_back(q);
  for (const P2& q : b)
    if (inside(a, q)) pts.push_back(q);
  for (size_t i = 0; i < a.size(); ++i)
    for (size_t j = 0; j < b.size(); ++j) {
      const P2 &p = a[i], &p2 = a[(i + 1) % a.size()], &q = b[j], &q2 = b[(j + 1) % b.size()];
      const P2 r{p2[0] - p[0], p2[1] - p[1]}, s{q2[0] - q[0], q2[1] - q[1]};
      const double den = r[0] * s[1] - r[1] * s[0];
      if (den == 0) continue;  // parallel: their shared points are vertices, counted above
      const double t = ((q[0] - p[0]) * s[1] - (q[1] - p[1]) * s[0]) / den;
      const double u = ((q[0] - p[0]) * r[1] - (q[1] - p[1]) * r[0]) / den;
      if (t >= 0 && t <= 1 && u >= 0 && u <= 1) pts.push_back({p[0] + t * r[0], p[1] + t * r[1]});
    }
  if (pts.size() < 3) return 0;
  P2 c{0, 0};
  for (const P2& q : pts) c = {c[0] + q[0] / pts.size(), c[1] + q[1] / pts.size()};
  std::sort(pts.begin(), pts.end(), [&](const P2& x, const P2& y) {
    return std::atan2(x[1] - c[1], x[0] - c[0]) < std::atan2(y[1] - c[1], y[0] - c[0]);
  });
  return std::max(0.0, area2(pts));
}

std::vector<P2> ccw(std::vector<P2> p) {
  if (area2(p) < 0) std::reverse(p.begin(), p.end());
  return p;
}

/// Point location finds every leaf at its centroid (leaves thinner than rounding excepted): clusters'
/// outlines and the pruning must agree with the elements' orientation, whatever the normal's direction.
void checkLocation(const Fixture& f) {
  const Mesh& mesh = *f.mesh;
  int checked = 0;
  for (int e : mesh.leaves()) {
    const Element& el = mesh.element(e);
    const std::vector<Vec3> c = mesh.cornerPositions(e);
    double longest = 0;
    for (size_t k = 0; k < c.size(); ++k) longest = std::max(longest, length(c[(k + 1) % c.size()] - c[k]));
    if (el.area / longest < 1e-7 * std::sqrt(f.scene.polygons[el.polygon].area)) continue;
    EXPECT_EQ(mesh.locateLeaf(el.polygon, el.centroid), e) << "polygon " << el.polygon;
    ++checked;
  }
  EXPECT_GT(checked, 0);
}

void checkStructure(const Fixture& f) {
  const Mesh& mesh = *f.mesh;
  mesh.validate();  // children areas sum to the parent's (1e-9), depths, parents: aborts otherwise
  // Children's areas sum to their parent's, here with the test's own tolerance.
  for (int e = 0; e < mesh.elementCount(); ++e) {
    const Element& el = mesh.element(e);
    if (el.isLeaf()) continue;
    double sum = 0;
    for (const Element& c : mesh.childElements(e)) sum += c.area;
    EXPECT_NEAR(sum, el.area, 1e-9 * el.area) << "element " << e;
  }
  // Leaves tile every polygon: their areas sum to it (slivers dropped by the builder are rounding-sized).
  std::vector<double> leafArea(f.scene.polygons.size(), 0);
  for (int e : mesh.leaves()) leafArea[mesh.element(e).polygon] += mesh.element(e).area;
  for (size_t p = 0; p < f.scene.polygons.size(); ++p)
    EXPECT_NEAR(leafArea[p], f.scene.polygons[p].area, 1e-9 * f.scene.polygons[p].area) << "polygon " << p;
  // Neighbours are symmetric.
  const auto nb = mesh.leafNeighbours();
  long pairs = 0;
  for (int e = 0; e < mesh.elementCount(); ++e)
    for (int n : nb[e]) {
      EXPECT_TRUE(std::binary_search(nb[n].begin(), nb[n].end(), e)) << e << " → " << n;
      ++pairs;
    }
  EXPECT_GT(pairs, 0);
  checkLocation(f);
}

/// Every penumbra/umbra triangle of the discontinuity mesh is covered exactly once by the initial leaves:
/// the areas of its intersections with the leaves sum to its area (the leaves do not overlap and leave
/// no gap inside it).
void checkCoverage(const Fixture& f) {
  const Mesh& mesh = *f.mesh;
  int checked = 0;
  for (const DmLight& l : f.dm->lights())
    for (const DmReceiver& rec : l.receivers) {
      std::vector<std::vector<P2>> leaves;
      for (int e : mesh.leaves()) {
        if (mesh.element(e).polygon != rec.polygon) continue;
        std::vector<P2> p;
        for (const Vec3& v : mesh.cornerPositions(e)) p.push_back(rec.to2D(v));
        leaves.push_back(ccw(p));
      }
      for (const DmFace& face : rec.faces) {
        if (face.shade == DmShade::kLit) continue;
        for (const auto& t : face.triangles) {
          const std::vector<P2> tri = ccw({t[0], t[1], t[2]});
          const double a = area2(tri);
          if (a <= 1e-12 * face.area + 1e-300) continue;  // slivers: their area is the rounding itself
          double covered = 0;
          // A distance: 1e-13 × the receiver's size, a hundred times the rounding of its coordinates
          const double slack = 1e-13 * std::sqrt(f.scene.polygons[rec.polygon].area);
          for (const auto& leaf : leaves) covered += intersectionArea(tri, leaf, slack);
          // Relative to the receiver: the tolerance is the rounding of the leaves' corners.
          EXPECT_NEAR(covered, a, 1e-9 * std::sqrt(a) * std::sqrt(f.scene.polygons[rec.polygon].area) + 1e-15)
              << "receiver " << rec.polygon;
          ++checked;
        }
      }
    }
  EXPECT_GT(checked, 0);
}

TEST(DmHierarchy, OccluderScene) {
  Fixture f("occluder");
  EXPECT_EQ(f.stats.receivers, 1);
  EXPECT_GT(f.stats.dmTriangles, 0);
  EXPECT_GT(f.stats.litLeaves, 0);
  checkStructure(f);
  checkCoverage(f);
  // Quadtree cells and triangles live in one hierarchy; every triangle below a quadtree root.
  int triangles = 0;
  for (int e : f.mesh->leaves()) {
    const Element& el = f.mesh->element(e);
    if (el.origin == ElementOrigin::DmFace || el.origin == ElementOrigin::Fill) {
      ++triangles;
      EXPECT_EQ(el.shape, ElementShape::Triangle);
      EXPECT_GT(el.depth, 0);
    }
  }
  EXPECT_EQ(triangles, f.stats.dmTriangles + f.stats.fillTriangles);
}

TEST(DmHierarchy, ContactAndParallelDegenerateScenes) {
  for (const char* name : {"degenerate_contact", "degenerate_parallel", "degenerate_coplanar"}) {
    SCOPED_TRACE(name);
    Fixture f(name);
    EXPECT_GT(f.stats.receivers, 0);
    checkStructure(f);
    checkCoverage(f);
  }
}

TEST(DmHierarchy, TrianglesFollowTheShadowBoundary) {
  // Every initial triangle marked as lying in penumbra/umbra has its centroid in a penumbra/umbra face,
  // and fill triangles in lit faces (checked against the discontinuity mesh's point location).
  Fixture f("occluder");
  int dmTriangles = 0;
  for (int e = 0; e < f.mesh->elementCount(); ++e) {
    const Element& el = f.mesh->element(e);
    if (el.origin != ElementOrigin::DmFace && el.origin != ElementOrigin::Fill) continue;
    const DmFace* face = f.dm->locate(el.centroid, el.polygon, f.scene.lights[0]);
    ASSERT_NE(face, nullptr);
    EXPECT_EQ(face->shade != DmShade::kLit, el.origin == ElementOrigin::DmFace);
    dmTriangles += el.origin == ElementOrigin::DmFace;
  }
  EXPECT_EQ(dmTriangles, f.stats.dmTriangles);
}

}  // namespace

namespace {

TEST(DmHierarchy, DeskChairPartitionsEveryReceiver) {
  // The paper-like scene at its own A_ε: areas, neighbours and coverage of the DM's penumbra/umbra
  // triangles by the initial leaves, and an initial mesh of the paper's size (N_init 3 365 there).
  Fixture f("desk_chair", 0.002);
  EXPECT_GT(f.stats.receivers, 10);
  EXPECT_GT(f.stats.dmTriangles, 500);
  EXPECT_GT(f.stats.clusters, 10);
  EXPECT_LT(f.mesh->leafCount(), 10000);
  checkStructure(f);
  checkCoverage(f);
}

}  // namespace

namespace {

TEST(DmHierarchy, ContactFootprintsOnDeskChairAndBooks) {
  // With the contact footprints as constraints the hierarchy is still a partition of every receiver
  // (areas, neighbours, point location), and it still covers every penumbra/umbra triangle of the DM
  // exactly once (desk_chair); the footprints are those of the contact split (20 on desk_chair, 68 on
  // books: the stderr line of solve and study).
  DmHierarchyOptions o;
  o.contactFootprints = true;
  {
    Fixture f("desk_chair", 0.002, o);
    EXPECT_EQ(f.stats.footprints, 20);
    checkStructure(f);
    checkCoverage(f);
  }
  {
    Fixture f("books", 0.001, o);
    EXPECT_EQ(f.stats.footprints, 68);
    f.mesh->validate();
    checkLocation(f);
  }
}

TEST(DmHierarchy, BooksLocatesEveryLeaf) {
  // books has shadowed receivers facing −x and −z (a mirrored 2D frame): point location must find every
  // leaf there too (a cluster outline oriented against the normal once made whole walls unlocatable).
  Fixture f("books", 0.001);
  EXPECT_GT(f.stats.receivers, 50);
  f.mesh->validate();
  checkLocation(f);
}

}  // namespace

namespace {

std::vector<P2> footprint2(const BoxUnderTable& b) {
  std::vector<P2> out;
  for (const Vec3& v : b.footprint) out.push_back({v.x, v.y});
  return out;
}

/// area(leaf ∩ footprint) of every floor leaf of `mesh`, with the leaf's area.
std::vector<std::pair<double, double>> floorOverlaps(const Mesh& mesh, const BoxUnderTable& b) {
  std::vector<std::pair<double, double>> out;
  for (int e : mesh.leaves()) {
    if (mesh.element(e).polygon != b.floor) continue;
    std::vector<P2> p;
    for (const Vec3& v : mesh.cornerPositions(e)) p.push_back({v.x, v.y});
    out.push_back({intersectionArea(ccw(p), footprint2(b), 1e-13), mesh.element(e).area});
  }
  return out;
}

TEST(DmHierarchy, ContactFootprintsSplitTheCellsTheirOutlinesCross) {
  BoxUnderTable b = boxUnderTable();
  Built built;
  built.scene = b.scene;
  built.build();
  const double footprintArea = 0.3 * 0.3;
  for (bool footprints : {false, true}) {
    SCOPED_TRACE(footprints ? "footprints" : "the discontinuity mesh alone");
    Mesh mesh = Mesh::fromScene(built.scene, 12.0 / 4096, false);
    DmHierarchyOptions o;
    o.contactFootprints = footprints;
    const DmHierarchyStats st = buildDmHierarchy(mesh, *built.dm, o);
    mesh.validate();
    // The leaves tile the floor: their areas sum to it (the tolerance is rounding)
    double floorLeaves = 0;
    for (int e : mesh.leaves())
      if (mesh.element(e).polygon == b.floor) floorLeaves += mesh.element(e).area;
    EXPECT_NEAR(floorLeaves, 12.0, 1e-9 * 12.0);
    // A leaf straddles the footprint when it overlaps it by more than rounding and is not inside it.
    // Tolerance: 1e-9 of the footprint's area, far above the corners' rounding, far below any leaf.
    const double tol = 1e-9 * footprintArea;
    int straddling = 0;
    double inside = 0;
    for (const auto& [overlap, area] : floorOverlaps(mesh, b)) {
      if (overlap > tol && overlap < area - tol) ++straddling;
      if (overlap >= area - tol) inside += area;
    }
    if (footprints) {
      EXPECT_EQ(st.footprints, 1);  // the box's bottom on the floor, nothing else lies on anything
      EXPECT_GT(st.footprintCells, 0);
      EXPECT_EQ(straddling, 0);
      EXPECT_NEAR(inside, footprintArea, 1e-9 * footprintArea);  // the footprint is tiled by leaves of its own
      // The elements marked as straddling are the floor's inner nodes that do; no leaf is marked
      int marked = 0;
      for (int e = 0; e < mesh.elementCount(); ++e) {
        if (!mesh.straddlesFootprint(e)) continue;
        ++marked;
        EXPECT_FALSE(mesh.element(e).isLeaf());
        EXPECT_EQ(mesh.element(e).polygon, b.floor);
      }
      EXPECT_TRUE(mesh.straddlesFootprint(mesh.root(b.floor)));
      EXPECT_TRUE(mesh.straddlesAsSource(mesh.root(b.floor)));  // FootprintLinks::kBoth, the default
      EXPECT_GT(marked, 1);
      // kReceivers marks the same elements for gathering only; kNone marks none
      for (auto links : {DmHierarchyOptions::FootprintLinks::kReceivers, DmHierarchyOptions::FootprintLinks::kNone}) {
        Mesh other = Mesh::fromScene(built.scene, 12.0 / 4096, false);
        DmHierarchyOptions lo = o;
        lo.footprintLinks = links;
        buildDmHierarchy(other, *built.dm, lo);
        int otherMarked = 0;
        for (int e = 0; e < other.elementCount(); ++e) {
          otherMarked += other.straddlesFootprint(e);
          EXPECT_FALSE(other.straddlesAsSource(e));
        }
        EXPECT_EQ(otherMarked, links == DmHierarchyOptions::FootprintLinks::kNone ? 0 : marked);
      }
    } else {
      // The reason for the option: in umbra the discontinuity mesh has no edge along the footprint
      EXPECT_EQ(st.footprints, 0);
      EXPECT_GT(straddling, 0);
    }
  }
}

TEST(DmHierarchy, ContactFootprintsPowerRuleKnowsEachSourcesHiddenShare) {
  // FootprintLinks::kPower marks the same straddling elements as kBoth, as receivers and sources, and
  // gives each its hidden share: the part of its area inside the footprint, here from the leaves'
  // exact intersections with it (the builder uses their centroids, which is the same when no leaf
  // straddles). kBoth sets none (every link of a straddling source is split).
  BoxUnderTable b = boxUnderTable();
  Built built;
  built.scene = b.scene;
  built.build();
  auto build = [&](DmHierarchyOptions::FootprintLinks links) {
    Mesh mesh = Mesh::fromScene(built.scene, 12.0 / 4096, false);
    DmHierarchyOptions o;
    o.contactFootprints = true;
    o.footprintLinks = links;
    buildDmHierarchy(mesh, *built.dm, o);
    mesh.validate();
    return mesh;
  };
  const Mesh power = build(DmHierarchyOptions::FootprintLinks::kPower);
  const Mesh both = build(DmHierarchyOptions::FootprintLinks::kBoth);
  ASSERT_EQ(power.elementCount(), both.elementCount());  // the rule changes the marks, not the mesh
  // The hidden area under every element, from its leaves' exact overlaps with the footprint
  std::vector<double> hidden(power.elementCount(), 0);
  std::map<int, double> leafOverlap;
  for (int e : power.leaves()) {
    if (power.element(e).polygon != b.floor) continue;
    std::vector<P2> p;
    for (const Vec3& v : power.cornerPositions(e)) p.push_back({v.x, v.y});
    leafOverlap[e] = intersectionArea(ccw(p), footprint2(b), 1e-13);
  }
  auto under = [&](auto&& self, int e) -> double {
    const Element& el = power.element(e);
    if (el.isLeaf()) return leafOverlap.count(e) ? leafOverlap[e] : 0.0;
    double h = 0;
    for (int k = 0; k < el.childCount; ++k) h += self(self, el.firstChild + k);
    return hidden[e] = h;
  };
  under(under, power.root(b.floor));
  int marked = 0, withHidden = 0;
  for (int e = 0; e < power.elementCount(); ++e) {
    EXPECT_EQ(power.straddlesFootprint(e), both.straddlesFootprint(e));
    EXPECT_EQ(power.straddlesAsSource(e), both.straddlesFootprint(e));
    EXPECT_LT(both.hiddenShare(e), 0);
    if (!power.straddlesFootprint(e)) {
      EXPECT_LT(power.hiddenShare(e), 0);
      continue;
    }
    ++marked;
    const double expected = hidden[e] / power.element(e).area;
    // Tolerance: the share is stored as a float (relative 6e-8); a leaf straddling would be off by a whole leaf
    EXPECT_NEAR(power.hiddenShare(e), expected, 1e-6 * expected) << "element " << e;
    EXPECT_LT(expected, 1);  // not wholly hidden (some marked cells have no hidden leaf: share 0)
    withHidden += expected > 0;
  }
  EXPECT_GT(marked, 1);
  EXPECT_GE(withHidden, 1);  // measured: the floor's root alone; its other marked nodes hold no hidden leaf
  // The floor's root: the footprint (0.3 × 0.3) over the floor (12)
  EXPECT_NEAR(power.hiddenShare(power.root(b.floor)), 0.09 / 12.0, 1e-6 * 0.09 / 12.0);
}

TEST(DmHierarchy, ContactFootprintsOnAReceiverWithoutShadow) {
  // A box on an open floor, a light far above and to the side, the floor lit all over but the box's
  // shadow; a second box on a tile the light does not reach at all (it faces away: no discontinuity
  // mesh receiver): its footprint still splits the tile.
  using namespace penumbra::testing;
  Scene s;
  const int grey = addMaterial(s, Rgb(0.5));
  const int lamp = addMaterial(s, Rgb(0.0), Rgb(5.0));
  addRectZ(s, -1, 1, -1, 1, 3, false, lamp);
  const int tile = addRectZ(s, 0, 2, 0, 2, 4, true, grey);  // above the light, facing up: never lit
  addRectZ(s, 0.5, 1.1, 0.7, 1.3, 4, false, grey);         // a box's bottom lying on it (its other faces left out)
  Built built;
  built.scene = s;
  built.build();
  Mesh mesh = Mesh::fromScene(built.scene, 4.0 / 1024, false);
  DmHierarchyOptions o;
  o.contactFootprints = true;
  const DmHierarchyStats st = buildDmHierarchy(mesh, *built.dm, o);
  mesh.validate();
  EXPECT_EQ(st.footprints, 1);
  double inside = 0, total = 0;
  int straddling = 0;
  for (int e : mesh.leaves()) {
    if (mesh.element(e).polygon != tile) continue;
    std::vector<P2> p;
    for (const Vec3& v : mesh.cornerPositions(e)) p.push_back({v.x, v.y});
    const double a = mesh.element(e).area;
    const double overlap = intersectionArea(ccw(p), {{0.5, 0.7}, {1.1, 0.7}, {1.1, 1.3}, {0.5, 1.3}}, 1e-13);
    total += a;
    if (overlap >= a - 1e-9 * 0.36) inside += a;
    else if (overlap > 1e-9 * 0.36) ++straddling;
  }
  EXPECT_NEAR(total, 4.0, 4e-9);
  EXPECT_NEAR(inside, 0.36, 0.36e-9);
  EXPECT_EQ(straddling, 0);
}

}  // namespace
