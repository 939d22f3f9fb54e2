// Refinement of the links that leave a light source (issue 14): their own threshold ε_src, a fraction
// of the source's power, and the irradiance criterion (the paper §4.4): split a receiver for a source
// where the exact irradiance departs from the element's interpolation of its corners' values.
#include <gtest/gtest.h>

#include <cmath>

#include "radiosity/link_estimator.h"
#include "radiosity/solver.h"
#include "raycast/ray_caster.h"
#include "support/build_scene.h"
#include "visibility/exact_visibility.h"

using namespace penumbra;
using namespace penumbra::testing;

namespace {

SolverOptions baseOptions() {
  SolverOptions o;
  o.bfEps = 1e-3;
  o.minArea = 1e-4;
  o.tolerance = 1e-6;
  o.maxIterations = 6;
  o.progress = false;
  return o;
}

/// A solved scene with exact visibility of its sources (the oracle).
struct ExactRun {
  explicit ExactRun(const Scene& s, const SolverOptions& o)
      : caster(s), oracle(s, caster), mesh(Mesh::fromScene(s, o.minArea)), links(mesh, caster, oracle, o),
        solver(mesh, links, o) {
    solver.run();
  }
  RayCaster caster;
  ExactVisibility oracle;
  Mesh mesh;
  SourceVisibilityLinks links;
  Solver solver;
};

/// Leaves of polygon `polygon` (their element ids).
std::vector<int> leavesOf(const Mesh& mesh, int polygon) {
  std::vector<int> out;
  for (int e : mesh.leaves())
    if (mesh.element(e).polygon == polygon) out.push_back(e);
  return out;
}

}  // namespace

TEST(SourceRefinement, IrradianceCriterionLeavesALinearIrradianceWhole) {
  // A unit square 1 below the centre of a 100 × 100 source: the exact irradiance over it is constant to
  // ~1e-4 (F = 0.99… at the centre and the corners alike), so its bilinear interpolation is exact and the
  // irradiance criterion splits nothing. The power criterion at the same ε_src splits it: the square
  // receives 1e-4 of the source's power (≥ ε_src = 1e-5) until its elements are 1/10 of it.
  Scene s;
  const int lamp = addMaterial(s, Rgb(0.0), Rgb(1.0));
  const int floor = addMaterial(s, Rgb(0.5));
  addRectZ(s, -49.5, 50.5, -49.5, 50.5, 1, false, lamp);
  const int recv = addRectZ(s, 0, 1, 0, 1, 0, true, floor);
  SolverOptions o = baseOptions();
  o.srcEps = 1e-5;
  o.sourceRefinement = SolverOptions::SourceRefinement::kPower;
  const ExactRun power(s, o);
  o.sourceRefinement = SolverOptions::SourceRefinement::kIrradiance;
  const ExactRun irradiance(s, o);
  EXPECT_GE(leavesOf(power.mesh, recv).size(), 16u);
  EXPECT_EQ(leavesOf(irradiance.mesh, recv).size(), 1u);
  // The same irradiance either way (the link's quadrature of exact point factors), to 0.1 %
  EXPECT_NEAR(irradiance.solver.radiosity(irradiance.mesh.root(recv)).g, power.solver.radiosity(power.mesh.root(recv)).g,
              1e-3 * power.solver.radiosity(power.mesh.root(recv)).g);
}

TEST(SourceRefinement, IrradianceCriterionSplitsWhereTheIrradianceIsNotLinear) {
  // A small source 0.3 above one corner of a unit square: the irradiance peaks under it and falls off
  // like 1/r⁴; far from it, it is nearly linear. The irradiance criterion refines under the source and
  // hardly at the far corner; and its leaves' interpolation of the exact corner values matches the exact
  // irradiance at interior points everywhere to the accuracy ε_src asks for.
  Scene s;
  const int lamp = addMaterial(s, Rgb(0.0), Rgb(1.0));
  const int floor = addMaterial(s, Rgb(0.5));
  addRectZ(s, -0.05, 0.05, -0.05, 0.05, 0.3, false, lamp);
  const int recv = addRectZ(s, 0, 1, 0, 1, 0, true, floor);
  SolverOptions o = baseOptions();
  o.srcEps = 2e-4;
  o.sourceRefinement = SolverOptions::SourceRefinement::kIrradiance;
  const ExactRun run(s, o);
  const Mesh& mesh = run.mesh;
  const int nearLeaf = mesh.locateLeaf(recv, {0.02, 0.02, 0});
  const int farLeaf = mesh.locateLeaf(recv, {0.95, 0.95, 0});
  EXPECT_LE(mesh.element(nearLeaf).area, 1.0 / 256);  // four levels or more under the source
  EXPECT_GE(mesh.element(farLeaf).area, 1.0 / 16);    // two levels at most at the far corner
  EXPECT_GE(mesh.element(farLeaf).area, 16 * mesh.element(nearLeaf).area);
  // Per leaf: the power the interpolation misplaces, A × mean |E − E_interp| over a 4 × 4 grid of interior
  // points (not the criterion's own 3 × 3), is below a few times ε_src Φ unless the leaf is at A_ε.
  const double phi = 0.01;  // Ke 1 × 0.1²
  const Vec3 n{0, 0, 1};
  for (int e : leavesOf(mesh, recv)) {
    const Element& el = mesh.element(e);
    if (!mesh.canSubdivide(e)) continue;
    double f[4];
    for (int k = 0; k < 4; ++k) f[k] = run.oracle.evaluate(mesh.vertex(el.corners[k]), n, recv, 0, 0).formFactor;
    double err = 0;
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b) {
        const double u = (a + 0.25) / 4, v = (b + 0.75) / 4;
        const double interp = f[0] * (1 - u) * (1 - v) + f[1] * u * (1 - v) + f[2] * u * v + f[3] * (1 - u) * v;
        err += std::fabs(run.oracle.evaluate(mesh.samplePoint(e, u, v), n, recv, 0, 0).formFactor - interp);
      }
    EXPECT_LT(el.area * err / 16, 3 * o.srcEps * phi) << "leaf " << e << " area " << el.area;
  }
}

TEST(SourceRefinement, IrradianceCriterionDoesNotSplitInUmbra) {
  // A 0.2 × 0.2 source at height 1 over x ∈ [0.9, 1.1]; a black plate at height 0.5 hides it from every
  // point of the 2 × 1 receiver with x < 0.9 (umbra), penumbra for 0.9 < x < 1.1. Leaves wholly in the
  // umbra, away from the penumbra, stay at the size of the splits that separated them from it: nothing
  // there varies for that source. The penumbra is refined.
  Scene s;
  const int lamp = addMaterial(s, Rgb(0.0), Rgb(1.0));
  const int floor = addMaterial(s, Rgb(0.5));
  const int black = addMaterial(s, Rgb(0.0));
  addRectZ(s, 0.9, 1.1, 0.4, 0.6, 1, false, lamp);
  addRectZ(s, -1, 1.0, -1, 2, 0.5, true, black);
  const int recv = addRectZ(s, 0, 2, 0, 1, 0, true, floor);
  SolverOptions o = baseOptions();
  o.srcEps = 2e-4;
  o.sourceRefinement = SolverOptions::SourceRefinement::kIrradiance;
  const ExactRun run(s, o);
  const Mesh& mesh = run.mesh;
  int umbra = 0;
  double smallestPenumbra = 1;
  for (int e : leavesOf(mesh, recv)) {
    const Element& el = mesh.element(e);
    double xmax = -1, xmin = 3;
    for (int k = 0; k < el.cornerCount; ++k) {
      xmax = std::max(xmax, mesh.vertex(el.corners[k]).x);
      xmin = std::min(xmin, mesh.vertex(el.corners[k]).x);
    }
    if (xmax <= 0.5) {
      ++umbra;
      EXPECT_GE(el.area, 0.125 - 1e-12) << "leaf " << e << " in umbra at x ≤ " << xmax;
    }
    if (xmax > 0.9 && xmin < 1.1) smallestPenumbra = std::min(smallestPenumbra, el.area);
  }
  EXPECT_GT(umbra, 0);
  EXPECT_LE(smallestPenumbra, 1.0 / 64);  // 8× finer than the umbra's leaves at the least
}

namespace {

/// The umbra scene, with a reflecting occluder (so reflector links refine too), every coordinate × scale.
Scene occluderScene(double scale) {
  Scene s;
  const int lamp = addMaterial(s, Rgb(0.0), Rgb(1.0));
  const int floor = addMaterial(s, Rgb(0.5));
  const int grey = addMaterial(s, Rgb(0.6));
  auto rect = [&](double x0, double x1, double y0, double y1, double z, bool up, int m) {
    return addRectZ(s, x0 * scale, x1 * scale, y0 * scale, y1 * scale, z * scale, up, m);
  };
  rect(0.9, 1.1, 0.4, 0.6, 1, false, lamp);
  rect(0.2, 1.0, -0.5, 1.5, 0.5, true, grey);
  rect(0.2, 1.0, -0.5, 1.5, 0.5, false, grey);
  rect(0, 2, 0, 1, 0, true, floor);
  return s;
}

}  // namespace

TEST(SourceRefinement, DefaultsAreScaleInvariant) {
  // The scene's default thresholds (ε_BF relative to the emitted power, ε_src to each source's, A_ε to
  // the largest polygon) make the same scene × 1000 refine the same way: the same leaves and links,
  // with ray-cast links (power criterion) and with exact visibility (irradiance criterion).
  for (const bool exact : {false, true}) {
    long leaves[2], links[2];
    for (int k = 0; k < 2; ++k) {
      const Scene s = occluderScene(k == 0 ? 1.0 : 1000.0);
      SolverOptions o = sceneSolverOptions(s);
      o.progress = false;
      o.maxIterations = 4;
      EXPECT_EQ(o.srcEps, kDefaultSrcEps);
      if (exact) {
        o.sourceRefinement = SolverOptions::SourceRefinement::kIrradiance;
        const ExactRun run(s, o);
        leaves[k] = run.mesh.leafCount();
        links[k] = static_cast<long>(run.solver.links().size());
      } else {
        RayCaster caster(s);
        Mesh mesh = Mesh::fromScene(s, o.minArea);
        Solver solver(mesh, caster, o);
        solver.run();
        leaves[k] = mesh.leafCount();
        links[k] = static_cast<long>(solver.links().size());
      }
    }
    // Decisions that sit on a threshold may flip with the rounding of the scaled coordinates: 1 % slack
    EXPECT_NEAR(static_cast<double>(leaves[1]), static_cast<double>(leaves[0]), 0.01 * leaves[0]) << "exact " << exact;
    EXPECT_NEAR(static_cast<double>(links[1]), static_cast<double>(links[0]), 0.01 * links[0]) << "exact " << exact;
    EXPECT_GT(leaves[0], 20) << "exact " << exact;
  }
}

TEST(SourceRefinement, SourceLinksFollowEpsSrcAndNotEpsBf) {
  // ε_src alone governs the links from the source: with ε_src fixed, raising ε_BF 100× changes nothing
  // on a receiver that sees only the source (no reflector link carries enough to matter), while raising
  // ε_src 100× coarsens it.
  Scene s;
  const int lamp = addMaterial(s, Rgb(0.0), Rgb(1.0));
  const int floor = addMaterial(s, Rgb(0.5));
  addRectZ(s, -0.05, 0.05, -0.05, 0.05, 0.3, false, lamp);
  const int recv = addRectZ(s, 0, 1, 0, 1, 0, true, floor);
  auto leavesWith = [&](double bfEps, double srcEps) {
    SolverOptions o = baseOptions();
    o.bfEps = bfEps;
    o.srcEps = srcEps;
    RayCaster caster(s);
    Mesh mesh = Mesh::fromScene(s, o.minArea);
    Solver solver(mesh, caster, o);
    solver.run();
    return leavesOf(mesh, recv).size();
  };
  const size_t base = leavesWith(1e-3, 1e-3);
  EXPECT_GT(base, 4u);
  EXPECT_EQ(leavesWith(1e-1, 1e-3), base);
  EXPECT_LT(leavesWith(1e-3, 1e-1), base);
}

TEST(SourceRefinement, AScenesOwnBfEpsSetsEpsSrc) {
  // A scene file's bf_eps (W) without src_eps: ε_src is that threshold as a fraction of the emitted
  // power, so the scene's source links refine at its own parameters as when ε_BF judged them; its
  // src_eps wins; neither: the default.
  Scene s = occluderScene(1.0);
  const double phi = 1.0 * 0.2 * 0.2;
  EXPECT_EQ(sceneSolverOptions(s).srcEps, kDefaultSrcEps);
  s.solver.bfEps = 4e-6;
  EXPECT_NEAR(sceneSolverOptions(s).srcEps, 4e-6 / phi, 1e-15);
  s.solver.srcEps = 3e-3;
  EXPECT_EQ(sceneSolverOptions(s).srcEps, 3e-3);
}
