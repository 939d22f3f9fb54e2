// Hierarchical radiosity with ray-cast visibility against known answers and properties.
#include <gtest/gtest.h>

#include "radiosity/solver.h"
#include "support/build_scene.h"

using namespace penumbra;
using namespace penumbra::testing;

namespace {

/// Area-weighted mean radiosity of polygon `poly`'s leaves (its root's pulled value).
Rgb meanRadiosity(const Solver& s, int poly) { return s.radiosity(s.mesh().root(poly)); }

SolverOptions fineOptions() {
  SolverOptions o;
  o.bfEps = 1e-4;
  o.minArea = 1e-3;
  o.rays = 16;
  o.tolerance = 1e-6;
  o.maxIterations = 10;
  o.progress = false;
  return o;
}

/// A unit-square light (Ke 1) at height 1 facing down over a receiver [x0,x1]×[y0,y1] at height 0 facing
/// up (ρ 0.5): polygon 0 the light, 1 the receiver.
Scene lightOverReceiver(double x0, double x1, double y0, double y1) {
  Scene s;
  const int emit = addMaterial(s, Rgb(0.0), Rgb(1.0));
  const int recv = addMaterial(s, Rgb(0.5));
  addRectZ(s, 0, 1, 0, 1, 1, false, emit);
  addRectZ(s, x0, x1, y0, y1, 0, true, recv);
  return s;
}

TEST(Solver, ParallelSquaresMatchHowellC11) {
  // Unit squares at distance 1: F12 = 0.199825 (Howell C-11); receiver B = ρ F12 Ke.
  Scene s = lightOverReceiver(0, 1, 0, 1);
  Mesh mesh = Mesh::fromScene(s, 1e-3);
  RayCaster caster(s);
  Solver solver(mesh, caster, fineOptions());
  solver.run();
  EXPECT_TRUE(solver.stats().converged);
  // 1%: the tolerance; the estimator's quadrature error here is a few 0.1%.
  EXPECT_NEAR(meanRadiosity(solver, 1).g, 0.5 * 0.199825, 0.01 * 0.5 * 0.199825);
  EXPECT_GT(mesh.leafCount(), 2);  // it refined
}

TEST(Solver, PerpendicularSquaresMatchHowellC14) {
  // Unit squares sharing an edge at a right angle: F = 0.200044 (Howell C-14, w = h = l = 1).
  Scene s;
  const int emit = addMaterial(s, Rgb(0.0), Rgb(1.0));
  const int recv = addMaterial(s, Rgb(0.5));
  addPolygon(s, {{0, 0, 0}, {0, 1, 0}, {0, 1, 1}, {0, 0, 1}}, emit);  // x = 0, facing +x
  addRectZ(s, 0, 1, 0, 1, 0, true, recv);
  Mesh mesh = Mesh::fromScene(s, 1e-3);
  RayCaster caster(s);
  SolverOptions o = fineOptions();
  o.bfEps = 1e-3;  // measured: -0.06% (the point form factors are exact; only the quadrature errs)
  Solver solver(mesh, caster, o);
  solver.run();
  EXPECT_NEAR(meanRadiosity(solver, 1).g, 0.5 * 0.200044, 0.01 * 0.5 * 0.200044);
}

TEST(Solver, ClosedBoxEnergyBalance) {
  // In a closed enclosure of uniform reflectance ρ: Σ A_i B_i = Φ_e / (1 − ρ).
  const double rho = 0.5, ke = 9.0;
  Scene s = closedBox(rho, ke);
  Mesh mesh = Mesh::fromScene(s, 1e-3);
  RayCaster caster(s);
  SolverOptions o = fineOptions();
  o.bfEps = 1e-2;
  Solver solver(mesh, caster, o);
  solver.run();
  const double emitted = ke / 9.0;  // the lamp is one ninth of the unit ceiling
  EXPECT_NEAR(solver.emittedPower().g, emitted, 1e-12);
  EXPECT_NEAR(solver.totalPower().g, emitted / (1 - rho), 1e-3 * emitted / (1 - rho));
}

TEST(Solver, ClosedBoxEnergyBalanceAtEveryBfEps) {
  // Issue 12: Σ A B = Φ_e / (1 − ρ) to 0.1 % at every ε_BF down to 1e-4. Before the weighted source
  // frontier the box lost 0.62 / 0.86 / 0.52 / 0.30 % at ε_BF 3e-3 / 1e-3 / 3e-4 / 1e-4: links from a
  // source with children gathered its mean B with its mean form factor, missing their covariance. The
  // 0.1 % bound is the issue's; what remains (measured ≤ 0.05 %) is the quadrature of the form factors
  // (fixed seeds, so the test is deterministic), and it fails at once if either fix is switched off.
  const double rho = 0.5, ke = 9.0, expected = (ke / 9.0) / (1 - rho);
  for (double eps : {1e-2, 3e-3, 1e-3, 3e-4, 1e-4}) {
    Scene s = closedBox(rho, ke);
    Mesh mesh = Mesh::fromScene(s, 1e-3);
    RayCaster caster(s);
    SolverOptions o = fineOptions();
    o.bfEps = eps;
    o.maxIterations = 30;
    Solver solver(mesh, caster, o);
    solver.run();
    EXPECT_TRUE(solver.stats().converged) << "bf_eps " << eps;
    EXPECT_NEAR(solver.totalPower().g, expected, 1e-3 * expected) << "bf_eps " << eps;
    EXPECT_TRUE(solver.invariants().ok()) << "bf_eps " << eps;
  }
}

TEST(Solver, ClosedBoxLosesEnergyWithThePlainMeanGather) {
  // The regression the test above guards, shown on its own: with the plain mean (sourceFrontier 0) and
  // the N-point unoccluded estimate (nearPoints 0) the box is more than 0.3 % short at ε_BF 1e-3.
  Scene s = closedBox(0.5, 9.0);
  Mesh mesh = Mesh::fromScene(s, 1e-3);
  RayCaster caster(s);
  SolverOptions o = fineOptions();
  o.bfEps = 1e-3;
  o.sourceFrontier = 0;
  o.nearPoints = 0;
  Solver solver(mesh, caster, o);
  solver.run();
  EXPECT_LT(solver.totalPower().g, 2.0 * (1 - 3e-3));
}

TEST(Solver, FormFactorEstimatesAreReciprocal) {
  Scene s = closedBox(0.5, 1.0);
  Mesh mesh = Mesh::fromScene(s, 1e-3);
  for (int r = 0; r < mesh.rootCount(); ++r) mesh.subdivide(mesh.root(r));
  RayCaster caster(s);
  Solver solver(mesh, caster, fineOptions());
  int checked = 0;
  for (int p = 0; p < mesh.elementCount(); p += 3)
    for (int q = 1; q < mesh.elementCount(); q += 5) {
      if (mesh.element(p).polygon == mesh.element(q).polygon) continue;
      const Link pq = solver.estimate(p, q), qp = solver.estimate(q, p);
      const double a = mesh.element(p).area * pq.formFactor, b = mesh.element(q).area * qp.formFactor;
      EXPECT_NEAR(a, b, 1e-12 * std::max(a, b) + 1e-300);  // exact up to rounding: G_pq is symmetric
      EXPECT_EQ(pq.cls, qp.cls);
      checked += pq.formFactor > 0 ? 1 : 0;
    }
  EXPECT_GT(checked, 50);
}

TEST(Solver, FormFactorOfUnequalElementsFromTheSmallSideAlone) {
  // A 0.1 × 0.1 receiver under a 1 × 1 light at height 1: the side weights (∝ 1/A²) put 1e-4 on the
  // light's side, so the estimate is in effect the receiver's side. It must be reciprocal, exactly, and
  // match the exact mean of F(x → light) over the receiver (a 40 × 40 midpoint rule of Lambert's
  // formula): 16 stratified points and the 8 × 8 grid of light links on a smooth integrand, within 2e-3.
  Scene s = lightOverReceiver(0.45, 0.55, 0.45, 0.55);
  Mesh mesh = Mesh::fromScene(s, 1e-4);
  RayCaster caster(s);
  Solver solver(mesh, caster, fineOptions());
  const int light = mesh.root(0), small = mesh.root(1);
  const Link pq = solver.estimate(small, light), qp = solver.estimate(light, small);
  EXPECT_NEAR(mesh.element(small).area * pq.formFactor, mesh.element(light).area * qp.formFactor,
              1e-12 * mesh.element(small).area * pq.formFactor);
  double exact = 0;
  constexpr int kSide = 40;
  for (int a = 0; a < kSide; ++a)
    for (int b = 0; b < kSide; ++b)
      exact += mesh.pointFormFactor(mesh.samplePoint(small, (a + 0.5) / kSide, (b + 0.5) / kSide),
                                    s.polygons[1].normal, light);
  exact /= kSide * kSide;
  EXPECT_NEAR(exact, 0.2395, 1e-3);  // F of a point 1 below the centre of a unit square, 0.2395
  EXPECT_NEAR(pq.formFactor, exact, 2e-3 * exact);
  EXPECT_EQ(pq.cls, LinkClass::Unoccluded);
}

TEST(Solver, PushPullConservesAreaWeightedRadiosity) {
  Scene s = closedBox(0.6, 3.0);
  Mesh mesh = Mesh::fromScene(s, 1e-3);
  RayCaster caster(s);
  SolverOptions o = fineOptions();
  o.bfEps = 5e-3;
  Solver solver(mesh, caster, o);
  solver.run();
  int inner = 0;
  for (int e = 0; e < mesh.elementCount(); ++e) {
    const Element& el = mesh.element(e);
    if (el.isLeaf()) continue;
    Rgb sum;
    for (int c = el.firstChild; c < el.firstChild + el.childCount; ++c)
      sum += solver.radiosity(c) * mesh.element(c).area;
    EXPECT_NEAR(sum.g, solver.radiosity(e).g * el.area, 1e-12 * (1 + sum.g));
    ++inner;
  }
  EXPECT_GT(inner, 10);
  // And the roots' A·B sums to the leaves' total power.
  Rgb roots;
  for (int r = 0; r < mesh.rootCount(); ++r) roots += solver.radiosity(mesh.root(r)) * mesh.element(mesh.root(r)).area;
  EXPECT_NEAR(roots.r, solver.totalPower().r, 1e-12 * roots.r);
}

TEST(Solver, SmallerBfEpsNeverGivesFewerLeaves) {
  long previous = 0;
  for (double eps : {0.5, 0.1, 0.02, 0.005}) {
    Scene s = closedBox(0.5, 9.0);
    Mesh mesh = Mesh::fromScene(s, 1e-3);
    RayCaster caster(s);
    SolverOptions o = fineOptions();
    o.bfEps = eps;
    Solver solver(mesh, caster, o);
    solver.run();
    EXPECT_GE(mesh.leafCount(), previous) << "bf_eps " << eps;
    previous = mesh.leafCount();
  }
  EXPECT_GT(previous, 100);
}

TEST(Solver, SameSeedSameSolution) {
  Scene s = closedBox(0.5, 9.0);
  std::vector<Rgb> first;
  for (int run = 0; run < 2; ++run) {
    Mesh mesh = Mesh::fromScene(s, 1e-3);
    RayCaster caster(s);
    SolverOptions o = fineOptions();
    o.bfEps = 0.01;
    Solver solver(mesh, caster, o);
    solver.run();
    std::vector<Rgb> b;
    for (int e = 0; e < mesh.elementCount(); ++e) b.push_back(solver.radiosity(e));
    if (run == 0) first = b;
    else EXPECT_EQ(first, b);  // bitwise: the parallel refinement decides in a fixed order
  }
}

TEST(Solver, VertexRadiosityIsContinuousAcrossTVertices) {
  // Interpolated radiosity at points on both sides of every leaf edge must agree.
  Scene s = closedBox(0.5, 9.0);
  Mesh mesh = Mesh::fromScene(s, 1e-3);
  RayCaster caster(s);
  SolverOptions o = fineOptions();
  o.bfEps = 0.01;
  Solver solver(mesh, caster, o);
  solver.run();
  const std::vector<Rgb> vv = solver.vertexRadiosity();
  int checked = 0;
  for (int e : mesh.leaves()) {
    const Element& el = mesh.element(e);
    for (int k = 0; k < el.cornerCount; ++k) {
      const Vec3 a = mesh.vertex(el.corners[k]), b = mesh.vertex(el.corners[(k + 1) % el.cornerCount]);
      for (double t : {0.3, 0.61}) {
        const Vec3 x = lerp(a, b, t);
        const Vec3 inward = normalize(mesh.element(e).centroid - x) * 1e-9;
        const Vec3 outward = inward * -1.0;
        const Rgb in = solver.radiosityAt(el.polygon, x + inward, vv);
        const Rgb out = solver.radiosityAt(el.polygon, x + outward, vv);
        const Polygon& poly = s.polygons[el.polygon];
        // Skip edges on the polygon boundary (the outward point leaves the polygon).
        if (mesh.locateLeaf(el.polygon, x + outward) == e) continue;
        (void)poly;
        EXPECT_NEAR(in.g, out.g, 1e-6 * (1 + in.g));
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 100);
}

}  // namespace

// --- links to the sources through a SourceVisibility (the exact and backprojection configurations)

#include "geometry/form_factor.h"

namespace {

/// Exact visibility for scenes without occluders: Lambert's formula on the light clipped to the
/// receiver's tangent half-space; zero unless x is strictly in front of the (one-sided) light.
class UnoccludedLambert : public SourceVisibility {
 public:
  explicit UnoccludedLambert(const Scene& s) : m_scene(s) {}
  SourceSample evaluate(const Vec3& x, const Vec3& n, int, int light, uint64_t) const override {
    SourceSample s;
    const Polygon& l = m_scene.polygons[light];
    if (dot(l.normal, x - l.vertices[0]) <= 0) return s;
    s.formFactor = s.unoccludedFormFactor = pointPolygonFormFactorClipped(x, n, m_scene.polygons[light].vertices);
    s.visibleFraction = s.formFactor > 0 ? 1 : 0;
    return s;
  }
  bool exact() const override { return true; }

 private:
  const Scene& m_scene;
};

TEST(SolverWithSources, ParallelSquaresMatchHowellC11) {
  Scene s = lightOverReceiver(0, 1, 0, 1);
  Mesh mesh = Mesh::fromScene(s, 1e-3);
  RayCaster caster(s);
  UnoccludedLambert sources(s);
  SolverOptions o = fineOptions();
  o.bfEps = 1e-3;
  SourceVisibilityLinks links(mesh, caster, sources, o);
  Solver solver(mesh, links, o);
  solver.run();
  EXPECT_TRUE(solver.stats().converged);
  EXPECT_EQ(mesh.element(mesh.root(0)).childCount, 0);  // the source stays whole
  // The direct part comes from exact values at the leaf corners (trapezoid rule over the leaves):
  // -0.12% measured, inside the 1%.
  EXPECT_NEAR(meanRadiosity(solver, 1).g, 0.5 * 0.199825, 0.005 * 0.5 * 0.199825);
  // Display values at the vertices are the exact direct irradiance times ρ (no indirect light here).
  const std::vector<Rgb> vv = solver.vertexRadiosity();
  for (int e : mesh.leaves()) {
    const Element& el = mesh.element(e);
    if (el.polygon != 1) continue;
    for (int k = 0; k < el.cornerCount; ++k) {
      const Vec3& x = mesh.vertex(el.corners[k]);
      EXPECT_NEAR(vv[el.corners[k]].g, 0.5 * pointPolygonFormFactorClipped(x, {0, 0, 1}, s.polygons[0].vertices),
                  1e-12);
    }
  }
  EXPECT_GT(solver.stats().sourceEvaluations, 0);
  EXPECT_EQ(solver.stats().rays, 0);  // no link needed a shadow ray
}

TEST(SolverWithSources, ClosedBoxEnergyBalance) {
  const double rho = 0.5, ke = 9.0;
  Scene s = closedBox(rho, ke);
  Mesh mesh = Mesh::fromScene(s, 1e-3);
  RayCaster caster(s);
  UnoccludedLambert sources(s);  // a closed box has no occluders
  SolverOptions o = fineOptions();
  o.bfEps = 1e-2;
  SourceVisibilityLinks links(mesh, caster, sources, o);
  Solver solver(mesh, links, o);
  solver.run();
  const double emitted = ke / 9.0;
  // 0.1 %, the bound of the ray-cast box above (issue 12); measured 0.044 % short (fixed seeds:
  // deterministic), the quadrature of the source links' form factors (it was 3 %)
  EXPECT_NEAR(solver.totalPower().g, emitted / (1 - rho), 1e-3 * emitted / (1 - rho));
}

}  // namespace

TEST(Solver, PartialLinkWeighsVisibilityByTheKernel) {
  // A small receiver under a large source with a blocker half-way that hides the source's centre, the
  // part with the largest kernel cosθ cosθ'/r²: a quarter of the source's area is hidden but two thirds
  // of its form factor (issue 12: the drawer front under the desk's overhang sees the ceiling and the
  // walls through a slit in the same way). The truth: the exact form factor of the source minus that of
  // the blocker's shadow on it, per receiver point (the shadow of a square at half the height is a
  // square twice its size), averaged over a grid of the receiver.
  Scene s;
  const int grey = addMaterial(s, Rgb(0.5));
  const int recv = addRectZ(s, -0.05, 0.05, -0.05, 0.05, 0, true, grey);
  const int src = addRectZ(s, -2, 2, -2, 2, 1, false, grey);
  addRectZ(s, -0.5, 0.5, -0.5, 0.5, 0.5, false, grey);  // the blocker
  double truth = 0;
  const int g = 20;
  const Vec3 up{0, 0, 1};
  for (int i = 0; i < g; ++i)
    for (int j = 0; j < g; ++j) {
      const Vec3 x{-0.05 + 0.1 * (i + 0.5) / g, -0.05 + 0.1 * (j + 0.5) / g, 0};
      const std::vector<Vec3> shadow = {
          {-1 - x.x, -1 - x.y, 1}, {1 - x.x, -1 - x.y, 1}, {1 - x.x, 1 - x.y, 1}, {-1 - x.x, 1 - x.y, 1}};
      truth += std::fabs(pointPolygonFormFactor(x, up, s.polygons[src].vertices)) -
               std::fabs(pointPolygonFormFactor(x, up, shadow));
    }
  truth /= g * g;  // 0.277 (of an unoccluded 0.831: the hidden quarter of the area carries 2/3 of F)
  Mesh mesh = Mesh::fromScene(s, 1e-3);
  RayCaster caster(s);
  SolverOptions o = fineOptions();
  o.rays = 256;
  const Solver solver(mesh, caster, o);
  const Link l = solver.estimate(mesh.root(recv), mesh.root(src));
  EXPECT_EQ(l.cls, LinkClass::Partial);
  // 3 %: the ratio estimator's noise with 256 stratified rays (measured below 1 %); weighting every ray
  // by the point form factor at the receiver alone gives the visible *area* fraction, 0.75 × 0.831 =
  // 0.62 (2.2× the truth).
  EXPECT_NEAR(l.formFactor, truth, 0.03 * truth);
  o.kernelVisibility = false;
  const Solver plain(mesh, caster, o);
  EXPECT_GT(plain.estimate(mesh.root(recv), mesh.root(src)).formFactor, 1.5 * truth);
}
