// Element hierarchy: subdivision geometry, shared vertices, point location and interpolation weights.
#include "hierarchy/mesh.h"

#include <gtest/gtest.h>

#include "core/rng.h"
#include "support/build_scene.h"

using namespace penumbra;
using namespace penumbra::testing;

namespace {

Scene quadAndTriangle() {
  Scene s;
  const int m = addMaterial(s, Rgb(0.5));
  // A non-rectangular convex quad (trapezoid) and a triangle, both in z = 0 facing up.
  addPolygon(s, {{0, 0, 0}, {3, 0, 0}, {2.5, 2, 0}, {0.5, 1.5, 0}}, m);
  addPolygon(s, {{4, 0, 0}, {6, 0, 0}, {5, 2, 0}}, m);
  // A convex pentagon.
  addPolygon(s, {{0, 3, 0}, {2, 3, 0}, {2.5, 4, 0}, {1, 5, 0}, {-0.5, 4, 0}}, m);
  return s;
}

/// Splits every leaf of polygon `poly` `levels` times.
void splitUniformly(Mesh& mesh, int poly, int levels) {
  for (int l = 0; l < levels; ++l) {
    std::vector<int> leaves;
    for (int e : mesh.leaves())
      if (mesh.element(e).polygon == poly) leaves.push_back(e);
    for (int e : leaves) mesh.subdivide(e);
  }
}

TEST(Mesh, ChildrenAreasSumToParent) {
  Scene s = quadAndTriangle();
  Mesh mesh = Mesh::fromScene(s, 1e-6);
  for (int p = 0; p < 3; ++p) splitUniformly(mesh, p, 3);
  mesh.validate();  // aborts on violation
  for (int e = 0; e < mesh.elementCount(); ++e) {
    const Element& el = mesh.element(e);
    if (el.isLeaf()) continue;
    double sum = 0;
    for (const Element& c : mesh.childElements(e)) sum += c.area;
    EXPECT_NEAR(sum, el.area, 1e-12 * el.area);  // the split is exact up to rounding
  }
  // Roots keep the polygon areas.
  for (int p = 0; p < 3; ++p) EXPECT_NEAR(mesh.element(mesh.root(p)).area, s.polygons[p].area, 1e-12);
}

TEST(Mesh, LeavesOfAPolygonShareVertices) {
  Scene s = quadAndTriangle();
  Mesh mesh = Mesh::fromScene(s, 1e-6);
  const int before = mesh.vertexCount();
  splitUniformly(mesh, 0, 2);  // quad: 16 leaves on a 5×5 grid of vertices
  EXPECT_EQ(mesh.vertexCount() - before, 25 - 4);
  const int mid = mesh.vertexCount();
  splitUniformly(mesh, 1, 2);  // triangle: 16 leaves, 15 vertices
  EXPECT_EQ(mesh.vertexCount() - mid, 15 - 3);
}

TEST(Mesh, SubdivisionRespectsMinimumArea) {
  Scene s;
  const int m = addMaterial(s, Rgb(0.5));
  addRectZ(s, 0, 1, 0, 1, 0, true, m);
  Mesh mesh = Mesh::fromScene(s, 1.0 / 64);
  int levels = 0;
  while (true) {
    bool any = false;
    for (int e : mesh.leaves())
      if (mesh.canSubdivide(e)) {
        mesh.subdivide(e);
        any = true;
      }
    if (!any) break;
    ++levels;
  }
  // 1 → 1/4 → 1/16 → 1/64; a 1/64 element would give 1/256 < A_ε children.
  EXPECT_EQ(levels, 3);
  EXPECT_EQ(mesh.leafCount(), 64);
  for (int e : mesh.leaves()) EXPECT_GE(mesh.element(e).area, 1.0 / 64 - 1e-15);
}

TEST(Mesh, LocateLeafAndWeightsReproduceThePoint) {
  Scene s = quadAndTriangle();
  Mesh mesh = Mesh::fromScene(s, 1e-6);
  for (int p = 0; p < 3; ++p) splitUniformly(mesh, p, 3);
  Rng rng(7);
  for (int p = 0; p < 3; ++p) {
    for (int k = 0; k < 200; ++k) {
      const Vec3 x = mesh.samplePoint(mesh.root(p), rng.uniform(), rng.uniform());
      const int leaf = mesh.locateLeaf(p, x);
      ASSERT_TRUE(mesh.element(leaf).isLeaf());
      EXPECT_EQ(mesh.element(leaf).polygon, p);
      std::array<double, 4> w;
      const int n = mesh.cornerWeights(leaf, x, w);
      ASSERT_GE(n, 3);
      Vec3 back;
      double sum = 0;
      for (int c = 0; c < n; ++c) {
        EXPECT_GE(w[c], -1e-9);  // inside the leaf
        back += mesh.vertex(mesh.element(leaf).corners[c]) * w[c];
        sum += w[c];
      }
      EXPECT_NEAR(sum, 1.0, 1e-12);
      EXPECT_NEAR(distance(back, x), 0.0, 1e-9);  // weights are the point's coordinates in the leaf
    }
  }
}

TEST(Mesh, SamplePointsAreInsideAndCoverTheElement) {
  // Stratified sampling of a triangle with the sqrt map: mean of samples → centroid.
  Scene s = quadAndTriangle();
  Mesh mesh = Mesh::fromScene(s, 1e-6);
  const int tri = mesh.root(1);
  Vec3 mean;
  const int n = 64;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) mean += mesh.samplePoint(tri, (i + 0.5) / n, (j + 0.5) / n);
  mean = mean / (n * n);
  EXPECT_NEAR(distance(mean, mesh.element(tri).centroid), 0.0, 1e-3);
}

}  // namespace

namespace {

TEST(Mesh, LeafNeighboursAreSymmetricAndShareEdges) {
  // Refine a quad and a triangle unevenly (random leaves split), then check that neighbour relations are
  // symmetric, stay inside the polygon, and that every interior leaf edge has a neighbour.
  Scene s = quadAndTriangle();
  Mesh mesh = Mesh::fromScene(s, 1e-9);
  Rng rng(3);
  for (int round = 0; round < 6; ++round)
    for (int e : mesh.leaves())
      if (mesh.element(e).polygon < 2 && rng.uniform() < 0.35) mesh.subdivide(e);
  const auto nb = mesh.leafNeighbours();
  int pairs = 0;
  for (int e : mesh.leaves())
    for (int n : nb[e]) {
      EXPECT_TRUE(mesh.element(n).isLeaf());
      EXPECT_EQ(mesh.element(n).polygon, mesh.element(e).polygon);
      EXPECT_NE(n, e);
      EXPECT_TRUE(std::binary_search(nb[n].begin(), nb[n].end(), e)) << e << " -> " << n << " but not back";
      ++pairs;
    }
  EXPECT_GT(pairs, 100);
  // Geometric check: points of every leaf edge not on the polygon boundary (at 0.3 and 0.7 of it, never a
  // vertex of the dyadic splits), nudged outwards perpendicular to the edge, lie in one of the neighbours.
  int interior = 0;
  for (int e : mesh.leaves()) {
    const Element& el = mesh.element(e);
    for (int k = 0; k < el.cornerCount; ++k) {
      const Vec3 a = mesh.vertex(el.corners[k]), b = mesh.vertex(el.corners[(k + 1) % el.cornerCount]);
      const Vec3 outward = normalize(cross(b - a, s.polygons[el.polygon].normal));
      for (double t : {0.3, 0.7}) {
        const Vec3 out = lerp(a, b, t) + outward * 1e-9;
        const int other = mesh.locateLeaf(el.polygon, out);
        if (other == e) continue;  // boundary of the polygon
        ++interior;
        EXPECT_TRUE(std::binary_search(nb[e].begin(), nb[e].end(), other))
            << "leaf " << e << " (polygon " << el.polygon << ", depth " << el.depth << ") edge " << k
            << ": point is in leaf " << other << " (depth " << mesh.element(other).depth << ")";
      }
    }
  }
  EXPECT_GT(interior, 100);
}

}  // namespace
