// QT/BP against QT/exact: the discontinuity mesh's backprojections and the exact oracle must give the
// same answers at the points where the solver asks (link quadrature points, element corners, leaf
// vertices).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <string>

#include "dm/check.h"
#include "dm/discontinuity_mesh.h"
#include "pipeline/configuration.h"
#include "scene/scene.h"
#include "support/built_dm.h"
#include "support/qt_bp_run.h"
#include "visibility/exact_visibility.h"

using namespace penumbra;

namespace {

// QT/BP on desk_chair (the scene's parameters): at every leaf vertex (the direct irradiance at vertices)
// and for every link to the light (quadrature points and corners, the link estimate) the discontinuity
// mesh answers as the oracle, to rounding. Before: F = 0 at lit vertices on receivers' boundaries (an
// edge in the receiver's plane compiled as the plane through x and it), sliver faces at vertices, and
// the backrest's corners 7.5e-17 inside a chair post (F = 0.029 against the exact 0): L2 1.07 between
// the QT/BP and QT/exact images.
TEST(BpExact, DeskChairBackprojectionsAnswerAsTheOracleWhereTheSolverAsks) {
  QtBpRun qb("desk_chair");
  const Scene& scene = qb.scene;
  const RayCaster& caster = qb.caster;
  const ExactVisibility& oracle = qb.cache.oracle();
  const DiscontinuityMesh& dm = qb.cache.discontinuityMesh();
  const SolverOptions& so = qb.options;
  ConfiguredRun& run = qb.run;
  const Mesh& mesh = run.mesh();
  // |F_bp − F_oracle| relative to the unoccluded F, and to F where F ≥ 1e-6 F_unoccluded
  auto expectSame = [](double bp, double ex, double fu, const std::string& what) {
    const double d = std::fabs(bp - ex);
    EXPECT_LE(d, 1e-9 * fu) << what << ": " << bp << " against " << ex << " (unoccluded " << fu << ")";
    if (ex >= 1e-6 * fu) {
      EXPECT_LE(d, 1e-9 * ex) << what << ": " << bp << " against " << ex;
    }
  };
  std::set<int> seen;
  int vertices = 0;
  for (int e = 0; e < mesh.elementCount(); ++e) {
    const Element& el = mesh.element(e);
    if (!el.isLeaf() || scene.materials[scene.polygons[el.polygon].material].isEmitter()) continue;
    for (int k = 0; k < el.cornerCount; ++k) {
      if (!seen.insert(el.corners[k]).second) continue;
      const Vec3& x = mesh.vertex(el.corners[k]);
      const Vec3& n = scene.polygons[el.polygon].normal;
      for (int light : scene.lights) {
        const SourceSample a = dm.evaluate(x, n, el.polygon, light, 0), b = oracle.evaluate(x, n, el.polygon, light, 0);
        expectSame(a.formFactor, b.formFactor, b.unoccludedFormFactor,
                   "vertex " + std::to_string(el.corners[k]) + " of polygon " + std::to_string(el.polygon));
        ++vertices;
      }
    }
  }
  const SourceVisibilityLinks exactLinks(run.mesh(), caster, oracle, so);
  const Solver exactSolver(run.mesh(), exactLinks, so);
  int links = 0;
  for (const Link& l : run.solver().links()) {
    if (!scene.materials[scene.polygons[mesh.element(l.source).polygon].material].isEmitter()) continue;
    const Link a = run.solver().estimate(l.receiver, l.source), b = exactSolver.estimate(l.receiver, l.source);
    expectSame(a.formFactor, b.formFactor, b.unoccluded, "link " + std::to_string(l.receiver) + "<-" + std::to_string(l.source));
    EXPECT_EQ(a.cls, b.cls) << "link " << l.receiver << "<-" << l.source;
    ++links;
  }
  EXPECT_GT(vertices, 10000);
  EXPECT_GT(links, 10000);
}

}  // namespace
