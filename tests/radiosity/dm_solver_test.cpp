// Hierarchical radiosity on the mixed discontinuity-mesh hierarchy (DM/RT, DM/BP): exact direct light at
// the vertices, crack-free interpolation, energy balance.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <numbers>
#include <string>

#include "dm/discontinuity_mesh.h"
#include "geometry/polygon.h"
#include "hierarchy/dm_hierarchy.h"
#include "radiosity/solver.h"
#include "raycast/ray_caster.h"
#include "scene/scene.h"
#include "support/build_scene.h"
#include "support/built_dm.h"
#include "visibility/exact_visibility.h"

using namespace penumbra;
using namespace penumbra::testing;

namespace {

/// `scene` (set first), its discontinuity mesh, the mixed hierarchy and a solved DM/RT or DM/BP run.
struct DmRun : Built {
  std::unique_ptr<Mesh> mesh;
  std::unique_ptr<LinkEstimator> links;
  std::unique_ptr<Solver> solver;
  void solve(SolverOptions o, bool backprojections, const DmHierarchyOptions& hierarchy = {}) {
    build();
    mesh = std::make_unique<Mesh>(Mesh::fromScene(scene, o.minArea, false));
    buildDmHierarchy(*mesh, *dm, hierarchy);
    o.progress = false;
    if (backprojections) links = std::make_unique<SourceVisibilityLinks>(*mesh, *caster, *dm, o);
    else links = std::make_unique<RayLinks>(*mesh, *caster, o);
    solver = std::make_unique<Solver>(*mesh, *links, o);
    solver->run();
  }
};

TEST(DmSolver, OccluderDirectIrradianceAtVerticesIsTheExactProbe) {
  // DM/BP: the direct irradiance the solver holds at every leaf vertex of the receiver is the exact
  // oracle's Ke·F there (backprojections are exact; 1e-9 is rounding of Lambert's sum).
  DmRun r;
  r.scene = shippedScene("occluder");
  r.solve(sceneSolverOptions(r.scene), true);
  const int light = r.scene.lights.at(0);
  const Rgb ke = r.scene.materials[r.scene.polygons[light].material].emission;
  int checked = 0;
  std::vector<char> seen(r.mesh->vertexCount(), 0);
  for (int e : r.mesh->leaves()) {
    const Element& el = r.mesh->element(e);
    if (r.scene.materials[r.scene.polygons[el.polygon].material].isEmitter()) continue;
    for (int k = 0; k < el.cornerCount; ++k) {
      const int v = el.corners[k];
      if (seen[v]) continue;
      seen[v] = 1;
      const Vec3& x = r.mesh->vertex(v);
      const double f = r.oracle->evaluate(x, r.scene.polygons[el.polygon].normal, el.polygon, light, 0).formFactor;
      EXPECT_NEAR(r.solver->vertexDirect(v).g, ke.g * f, 1e-9 * ke.g * std::max(f, 1e-3)) << "vertex " << v;
      ++checked;
    }
  }
  EXPECT_GT(checked, 100);
  EXPECT_EQ(r.dm->fallbacks(), 0u);
}

TEST(DmSolver, InterpolatedRadiosityIsContinuousAcrossEveryEdge) {
  // Points just inside and just outside every leaf edge (away from the polygon's outline) interpolate to
  // the same radiosity: no cracks between triangles and quads, or at T-vertices.
  DmRun r;
  r.scene = shippedScene("occluder");
  SolverOptions o = sceneSolverOptions(r.scene);
  r.solve(o, true);
  const std::vector<Rgb> vv = r.solver->vertexRadiosity();
  int checked = 0;
  for (int e : r.mesh->leaves()) {
    const Element& el = r.mesh->element(e);
    const Polygon& poly = r.scene.polygons[el.polygon];
    for (int k = 0; k < el.cornerCount; ++k) {
      const Vec3 a = r.mesh->vertex(el.corners[k]), b = r.mesh->vertex(el.corners[(k + 1) % el.cornerCount]);
      const double len = length(b - a);
      const Vec3 inward = normalize(cross(poly.normal, b - a));  // corners are counter-clockwise
      for (double t : {0.31, 0.67}) {
        const Vec3 x = lerp(a, b, t);
        const double h = 1e-9 * std::max(len, 1e-3);
        if (r.mesh->locateLeaf(el.polygon, x - inward * h) == e) continue;  // the outline: nothing outside
        bool onPolygon = true;  // the outward point must lie on the polygon
        for (size_t i = 0; i < poly.vertices.size(); ++i) {
          const Vec3& p = poly.vertices[i];
          const Vec3& q = poly.vertices[(i + 1) % poly.vertices.size()];
          onPolygon = onPolygon && dot(cross(q - p, (x - inward * h) - p), poly.normal) > 0;
        }
        if (!onPolygon) continue;
        const Rgb in = r.solver->radiosityAt(el.polygon, x + inward * h, vv);
        const Rgb out = r.solver->radiosityAt(el.polygon, x - inward * h, vv);
        // The radiosity varies by at most its gradient × 2h across the edge: 1e-6 relative is rounding.
        EXPECT_NEAR(in.g, out.g, 1e-6 * (1e-3 + std::fabs(in.g))) << "leaf " << e << " edge " << k;
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 200);
}

/// The closed unit box of build_scene.h with a floating cube inside (the same reflectance): a closed
/// environment with shadows on the floor and walls.
Scene boxWithOccluder(double rho, double ke) {
  Scene s = closedBox(rho, ke);
  const int m = addMaterial(s, Rgb(rho));
  const double x0 = 0.35, x1 = 0.65, y0 = 0.35, y1 = 0.65, z0 = 0.3, z1 = 0.5;
  addRectZ(s, x0, x1, y0, y1, z1, true, m);   // top, facing up
  addRectZ(s, x0, x1, y0, y1, z0, false, m);  // bottom, facing down
  addPolygon(s, {{x0, y0, z0}, {x1, y0, z0}, {x1, y0, z1}, {x0, y0, z1}}, m);  // y = y0, facing −y
  addPolygon(s, {{x0, y1, z0}, {x0, y1, z1}, {x1, y1, z1}, {x1, y1, z0}}, m);  // y = y1, facing +y
  addPolygon(s, {{x0, y0, z0}, {x0, y0, z1}, {x0, y1, z1}, {x0, y1, z0}}, m);  // x = x0, facing −x
  addPolygon(s, {{x1, y0, z0}, {x1, y1, z0}, {x1, y1, z1}, {x1, y0, z1}}, m);  // x = x1, facing +x
  return s;
}

TEST(DmSolver, ClosedBoxWithOccluderBalancesEnergy) {
  // Σ A B = Φ_e / (1 − ρ) in a closed environment of uniform reflectance, on the mixed hierarchy, with
  // both visibilities, to 0.1 % (the quadtree boxes' bound, issue 12; it was 3 %): measured 0.039 % over
  // with DM/RT, 0.014 % short with DM/BP (fixed seeds: deterministic), the solver's tolerance and the
  // form-factor quadrature.
  const double rho = 0.5, ke = 9.0;
  for (bool bp : {false, true}) {
    SCOPED_TRACE(bp ? "DM/BP" : "DM/RT");
    DmRun r;
    r.scene = boxWithOccluder(rho, ke);
    SolverOptions o = sceneSolverOptions(r.scene);
    o.minArea = 1e-3;
    o.bfEps = 2e-3;
    o.tolerance = 1e-4;
    o.maxIterations = 20;
    r.solve(o, bp);
    int triangles = 0;
    for (int e : r.mesh->leaves()) triangles += r.mesh->element(e).shape == ElementShape::Triangle;
    EXPECT_GT(triangles, 50);  // the hierarchy did follow shadows
    const double emitted = ke / 9.0;
    EXPECT_NEAR(r.solver->emittedPower().g, emitted, 1e-12);
    EXPECT_NEAR(r.solver->totalPower().g, emitted / (1 - rho), 1e-3 * emitted / (1 - rho));
  }
}

}  // namespace

namespace {

/// The part of leaf e's area inside the convex polygon `footprint` (on the floor z = 0, counter-clockwise
/// from above), by clipping the leaf's outline by each footprint edge (Sutherland–Hodgman, written here).
double areaInside(const Mesh& mesh, int e, const std::vector<Vec3>& footprint) {
  std::vector<Vec3> poly = mesh.cornerPositions(e);
  for (size_t k = 0; k < footprint.size() && !poly.empty(); ++k) {
    const Vec3 a = footprint[k], b = footprint[(k + 1) % footprint.size()];
    auto side = [&](const Vec3& p) { return (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x); };
    std::vector<Vec3> out;
    for (size_t i = 0; i < poly.size(); ++i) {
      const Vec3 &p = poly[i], &q = poly[(i + 1) % poly.size()];
      const double sp = side(p), sq = side(q);
      if (sp >= 0) out.push_back(p);
      if ((sp >= 0) != (sq >= 0)) out.push_back(p + (q - p) * (sp / (sp - sq)));
    }
    poly = std::move(out);
  }
  return poly.size() >= 3 ? polygonArea(poly) : 0.0;
}

TEST(DmSolver, ContactFootprintsLeaveTheHiddenPartDark) {
  // The box under the table (build_scene.h): its footprint lies in umbra, lit only by interreflection.
  // With the footprints as constraints every floor leaf is inside the footprint or outside it, and the
  // hidden leaves get nothing (every link to them is blocked by the box standing on them), while the
  // floor around the box, in the same umbra, gets its interreflected light; without them the leaves
  // that straddle the footprint carry their visible part's light into it (the control).
  for (bool bp : {false, true}) {
    for (bool footprints : {true, false}) {
      SCOPED_TRACE(std::string(bp ? "DM/BP" : "DM/RT") + (footprints ? ", footprints" : ", no footprints"));
      BoxUnderTable b = boxUnderTable();
      DmRun r;
      r.scene = b.scene;
      SolverOptions o;
      o.minArea = 12.0 / 4096;
      o.bfEps = 1e-3;
      o.maxIterations = 12;
      DmHierarchyOptions h;
      h.contactFootprints = footprints;
      r.solve(o, bp, h);
      // Area-weighted mean radiosity inside the footprint, and the mean of the leaves at 16 points of the
      // floor's ring around it (0.3 from the box's centre, 0.09–0.15 from the box: in the table's umbra)
      double hidden = 0, hiddenArea = 0, ring = 0, hiddenLeafMax = 0;
      const Vec3 centre{2.1, 1.4, 0};
      for (int k = 0; k < 16; ++k) {
        const double a = 2 * std::numbers::pi * (k + 0.5) / 16;
        ring += r.solver->radiosity(r.mesh->locateLeaf(b.floor, centre + Vec3{0.3 * std::cos(a), 0.3 * std::sin(a), 0})).g / 16;
      }
      for (int e : r.mesh->leaves()) {
        const Element& el = r.mesh->element(e);
        if (el.polygon != b.floor) continue;
        const double in = areaInside(*r.mesh, e, b.footprint);
        const double B = r.solver->radiosity(e).g;
        hidden += B * in;
        hiddenArea += in;
        if (in >= el.area * (1 - 1e-9)) hiddenLeafMax = std::max(hiddenLeafMax, B);
      }
      ASSERT_NEAR(hiddenArea, 0.09, 1e-9);  // the leaves' parts inside tile the footprint (0.3 × 0.3)
      hidden /= hiddenArea;
      EXPECT_GT(ring, 1e-4);  // the umbra around the box is lit by the room (measured 2.1e-3–2.4e-3)
      if (footprints) {
        // Nothing reaches the hidden part: 1e-6 of the ring allows for a ray grazing the contact
        EXPECT_LE(hiddenLeafMax, 1e-6 * ring);
        EXPECT_LE(hidden, 1e-6 * ring);
      } else {
        EXPECT_GT(hidden, 0.05 * ring);  // the straddling leaves average their lit part in
      }
    }
  }
}

TEST(DmSolver, ContactFootprintsPowerRuleSplitsOnlyTheSourceLinksWhoseHiddenShareMatters) {
  // FootprintLinks::kPower: no link gathers on a straddling element (as kBoth and kReceivers), and a
  // straddling source keeps a link only while its hidden share h misplaces less than ε_BF of the power
  // the link carries (h B F A < ε_BF). The box under the table: the floor's inner nodes straddle the
  // box's footprint, and they light the table's underside and the walls.
  BoxUnderTable b = boxUnderTable();
  SolverOptions o;
  o.minArea = 12.0 / 4096;
  o.bfEps = 1e-3;
  o.maxIterations = 12;
  std::map<DmHierarchyOptions::FootprintLinks, size_t> links;
  for (auto rule : {DmHierarchyOptions::FootprintLinks::kReceivers, DmHierarchyOptions::FootprintLinks::kPower,
                    DmHierarchyOptions::FootprintLinks::kBoth}) {
    DmRun r;
    r.scene = b.scene;
    DmHierarchyOptions h;
    h.contactFootprints = true;
    h.footprintLinks = rule;
    r.solve(o, true, h);
    links[rule] = r.solver->links().size();
    if (rule != DmHierarchyOptions::FootprintLinks::kPower) continue;
    int onStraddlingSources = 0;
    double worst = 0;
    for (const Link& l : r.solver->links()) {
      EXPECT_FALSE(r.mesh->straddlesFootprint(l.receiver) && !r.mesh->element(l.receiver).isLeaf())
          << "a link gathers on straddling element " << l.receiver;
      if (!r.mesh->straddlesAsSource(l.source)) continue;
      ++onStraddlingSources;
      const double share = r.mesh->hiddenShare(l.source);
      ASSERT_GE(share, 0);
      const double f = l.cls == LinkClass::Partial ? l.formFactor + o.visibilityFactor * (l.unoccluded - l.formFactor)
                                                   : l.formFactor;
      const double misplaced =
          share * r.solver->radiosity(l.source).maxComponent() * f * r.mesh->element(l.receiver).area;
      worst = std::max(worst, misplaced / o.bfEps);
    }
    // The links were judged on the radiosity before the last iteration's solve, which converged to τ:
    // 1.05 allows the sources' radiosity to have risen 5 % since (measured: see the message)
    EXPECT_LT(worst, 1.05) << onStraddlingSources << " links on straddling sources";
    EXPECT_GT(onStraddlingSources, 0);  // the rule keeps some: the floor's nodes still shoot as a whole
    // The hidden part stays dark (as with kBoth, ContactFootprintsLeaveTheHiddenPartDark)
    double hiddenLeafMax = 0, ring = 0;
    const Vec3 centre{2.1, 1.4, 0};
    for (int k = 0; k < 16; ++k) {
      const double a = 2 * std::numbers::pi * (k + 0.5) / 16;
      ring += r.solver->radiosity(r.mesh->locateLeaf(b.floor, centre + Vec3{0.3 * std::cos(a), 0.3 * std::sin(a), 0})).g / 16;
    }
    for (int e : r.mesh->leaves()) {
      const Element& el = r.mesh->element(e);
      if (el.polygon == b.floor && areaInside(*r.mesh, e, b.footprint) >= el.area * (1 - 1e-9))
        hiddenLeafMax = std::max(hiddenLeafMax, r.solver->radiosity(e).g);
    }
    EXPECT_GT(ring, 1e-4);
    EXPECT_LE(hiddenLeafMax, 1e-6 * ring);
  }
  // Fewer links than splitting every link of a straddling source, at least those of the receivers' rule
  EXPECT_LT(links[DmHierarchyOptions::FootprintLinks::kPower], links[DmHierarchyOptions::FootprintLinks::kBoth]);
  EXPECT_GE(links[DmHierarchyOptions::FootprintLinks::kPower], links[DmHierarchyOptions::FootprintLinks::kReceivers]);
}

}  // namespace

namespace {

TEST(DmSolver, ContactFootprintOutlineVerticesShowTheLitSide) {
  // A low box (2 cm) on the floor, the lamp 2.5 m above mostly in front of its −y face and 5 cm beyond
  // that face's plane: at the face's foot the face hides that strip of the lamp from the floor within
  // 0.4 mm (a thin penumbra the discontinuity mesh bounds by its own edge), so the exact irradiance on
  // the contact line itself is a few per cent below the lit floor's a millimetre away, and at the
  // corners lower still. With the footprints as constraints the floor's leaves have vertices on the
  // outline; their exact direct light is taken on the DM edge the outline replaced (Mesh::directProbe),
  // so that the lit floor in front of the box interpolates the lit side's values. Measured: the
  // displayed direct light 1–2 cm in front of the face against the exact value there, and the same mesh
  // interpolating the exact values at the outline's vertices themselves (the control).
  Scene s;
  const int grey = addMaterial(s, Rgb(0.5));
  const int lamp = addMaterial(s, Rgb(0.0), Rgb(10.0));
  const int floor = addRectZ(s, 0, 4, 0, 3, 0, true, grey);
  const Vec3 lo{1.8, 1.3, 0}, hi{2.2, 1.7, 0.02};
  addRectZ(s, 1.5, 2.5, 0.7, lo.y + 0.05, 2.5, false, lamp);
  addBox(s, lo, hi, grey, true);
  DmRun r;
  r.scene = s;
  SolverOptions o;
  o.minArea = 12.0 / 4096;
  o.bfEps = 1e-3;
  o.maxIterations = 4;
  DmHierarchyOptions h;
  h.contactFootprints = true;
  r.solve(o, true, h);
  const int light = r.scene.lights.at(0);
  const double ke = 10.0;
  const Vec3 n{0, 0, 1};
  auto exact = [&](const Vec3& x) { return ke * r.oracle->evaluate(x, n, floor, light, 0).formFactor; };
  // Every probe: the vertex itself off the outline; on it, a point outside the footprint within the snap
  // distance, where the solver holds the exact value (backprojections: rounding of Lambert's sum)
  const double snap = h.snapTolerance * std::sqrt(o.minArea);
  int onOutline = 0, moved = 0;
  for (int e : r.mesh->leaves()) {
    const Element& el = r.mesh->element(e);
    if (el.polygon != floor) continue;
    for (int k = 0; k < el.cornerCount; ++k) {
      const int v = el.corners[k];
      const Vec3& x = r.mesh->vertex(v);
      const bool onX = (std::abs(x.x - lo.x) < 1e-12 || std::abs(x.x - hi.x) < 1e-12) && x.y >= lo.y - 1e-12 && x.y <= hi.y + 1e-12;
      const bool onY = (std::abs(x.y - lo.y) < 1e-12 || std::abs(x.y - hi.y) < 1e-12) && x.x >= lo.x - 1e-12 && x.x <= hi.x + 1e-12;
      const Vec3 p = r.mesh->directProbe(v, floor);
      EXPECT_NEAR(r.solver->vertexDirect(v).g, exact(p), 1e-9 * ke) << "vertex " << v << " at " << x.x << "," << x.y << " probe " << p.x << "," << p.y << " exact at vertex " << exact(x);
      if (!(onX || onY)) {
        EXPECT_EQ(p, x) << "vertex " << v << " off the outline keeps its own point";
        continue;
      }
      ++onOutline;
      EXPECT_FALSE(p.x > lo.x && p.x < hi.x && p.y > lo.y && p.y < hi.y) << "vertex " << v;
      EXPECT_LE(length(p - x), snap * (1 + 1e-9)) << "vertex " << v;
      moved += p == x ? 0 : 1;
    }
  }
  EXPECT_GE(onOutline, 8);  // at least the four corners and a point on each side
  EXPECT_GE(moved, 2);      // at least the lit face's two corners
  // The displayed direct light 1 and 2 cm in front of the lit face (9 points each), and the control
  double err = 0, errControl = 0;
  int points = 0;
  std::vector<double> w;
  for (double d : {0.01, 0.02})
    for (int k = 0; k < 9; ++k) {
      const Vec3 x{lo.x + (k + 0.5) / 9 * (hi.x - lo.x), lo.y - d, 0};
      const int leaf = r.mesh->locateLeaf(floor, x);
      const std::span<const int> ring = r.mesh->boundaryWeights(leaf, x, w);
      ASSERT_FALSE(w.empty());
      double shown = 0, control = 0;
      for (size_t i = 0; i < w.size(); ++i) {
        shown += w[i] * r.solver->vertexDirect(ring[i]).g;
        control += w[i] * exact(r.mesh->vertex(ring[i]));
      }
      const double e = exact(x);
      ASSERT_GT(e, 0.1);  // lit: the lamp is in front of the face
      err += std::abs(shown - e) / e;
      errControl += std::abs(control - e) / e;
      ++points;
    }
  err /= points;
  errControl /= points;
  std::printf("mean relative error of the displayed direct light 1-2 cm in front: %.4f (outline vertices' own values: %.4f)\n",
              err, errControl);
  EXPECT_LT(err, 0.5 * errControl);
}

}  // namespace
