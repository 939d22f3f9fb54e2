// bp_diag: diagnostics of the backprojections against the exact oracle (printed figures, no
// assertions; they were disabled GoogleTest cases in tests/study until issue 13; the assertion they
// investigate is study.BpExact.DeskChairBackprojectionsAnswerAsTheOracleWhereTheSolverAsks).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <set>
#include <string>
#include <tuple>

#include "dm/check.h"
#include "dm/discontinuity_mesh.h"
#include "pipeline/configuration.h"
#include "render/image.h"
#include "scene/scene.h"
#include "support/built_dm.h"
#include "support/qt_bp_run.h"
#include "visibility/exact_visibility.h"

using namespace penumbra;

namespace {

int usage() {
  std::fprintf(stderr,
               "usage: bp_diag desk_chair|books|walk|diff\n"
               "  desk_chair, books  the largest differences between backprojections and oracle at the leaf\n"
               "                     vertices and links of a QT/BP run, with the faces' and the oracle's structures\n"
               "  walk               BP_WALK=scene,polygon,x,y,z,dx,dy,dz: both along x + t d for t = 10^-k\n"
               "  diff               BP_DIFF_A, BP_DIFF_B (PNGs) -> BP_DIFF_OUT: a false-colour difference\n");
  return 2;
}

struct Diff {
  double rel = 0;
  int vertex = -1, polygon = -1, light = -1;
  Vec3 x;
  double fBp = 0, fEx = 0, fu = 0;
  bool onMesh = false;
};

void diagnose(const std::string& name) {
  QtBpRun qb(name);
  const Scene& scene = qb.scene;
  const RayCaster& caster = qb.caster;
  const ExactVisibility& oracle = qb.cache.oracle();
  const DiscontinuityMesh& dm = qb.cache.discontinuityMesh();
  const SolverOptions& so = qb.options;
  ConfiguredRun& run = qb.run;
  const Mesh& mesh = run.mesh();
  std::printf("%s: %d leaves, %zu links, fallbacks %llu boundary %llu\n", name.c_str(), mesh.leafCount(), run.solver().links().size(),
              static_cast<unsigned long long>(dm.fallbacks()), static_cast<unsigned long long>(dm.boundaryQueries()));

  // Leaf vertices
  std::vector<Diff> diffs;
  std::set<int> seen;
  for (int e = 0; e < mesh.elementCount(); ++e) {
    const Element& el = mesh.element(e);
    if (!el.isLeaf() || scene.materials[scene.polygons[el.polygon].material].isEmitter()) continue;
    for (int k = 0; k < el.cornerCount; ++k) {
      const int v = el.corners[k];
      if (!seen.insert(v).second) continue;
      for (int light : scene.lights) {
        const Vec3& n = scene.polygons[el.polygon].normal;
        const SourceSample a = dm.evaluate(mesh.vertex(v), n, el.polygon, light, 0);
        const SourceSample b = oracle.evaluate(mesh.vertex(v), n, el.polygon, light, 0);
        Diff d;
        d.fu = std::max(a.unoccludedFormFactor, b.unoccludedFormFactor);
        d.rel = std::fabs(a.formFactor - b.formFactor) / std::max(d.fu, 1e-300);
        d.vertex = v, d.polygon = el.polygon, d.light = light, d.x = mesh.vertex(v);
        d.fBp = a.formFactor, d.fEx = b.formFactor;
        d.onMesh = dm.locate(mesh.vertex(v), el.polygon, light) != nullptr;
        diffs.push_back(d);
      }
    }
  }
  std::sort(diffs.begin(), diffs.end(), [](const Diff& a, const Diff& b) { return a.rel > b.rel; });
  int big = 0, big6 = 0;
  for (const Diff& d : diffs) big += d.rel > 1e-9, big6 += d.rel > 1e-6;
  std::printf("vertices: %zu, |ΔF|/Fu > 1e-9: %d, > 1e-6: %d\n", diffs.size(), big, big6);
  std::map<int, int> perPolygon;
  for (const Diff& d : diffs)
    if (d.rel > 1e-6) perPolygon[d.polygon]++;
  for (auto [p, c] : perPolygon) std::printf("  polygon %d (%s): %d\n", p, scene.polygons[p].object.c_str(), c);
  for (size_t i = 0; i < std::min<size_t>(40, diffs.size()); ++i) {
    const Diff& d = diffs[i];
    const DmFace* f = dm.locate(d.x, d.polygon, d.light);
    std::string fs = "off-mesh";
    if (f) {
      const VisibleSource vs = oracle.visibleSource(d.x, scene.polygons[d.polygon].normal, d.polygon, d.light);
      fs = std::string(f->shade == DmShade::kLit ? "lit" : f->shade == DmShade::kUmbra ? "umbra" : "penumbra") +
           (sameStructure(vs, f->backprojection.structure()) ? " same-structure" : " DIFFERENT-structure") +
           " face-area " + std::to_string(f->area) + "\n     face: " + structureString(f->backprojection.structure()) +
           "\n     oracle: " + structureString(vs) + " Fu_bp " +
           std::to_string(dm.evaluate(d.x, scene.polygons[d.polygon].normal, d.polygon, d.light, 0).unoccludedFormFactor) +
           " Fface(x) " + std::to_string(f->backprojection.formFactor(d.x, scene.polygons[d.polygon].normal));
    }
    std::printf("  v%d poly %d (%s) x=(%.9g %.9g %.9g) Fbp %.9g Fex %.9g Fu %.6g rel %.3g %s\n", d.vertex, d.polygon,
                scene.polygons[d.polygon].object.c_str(), d.x[0], d.x[1], d.x[2], d.fBp, d.fEx, d.fu, d.rel, fs.c_str());
  }

  if (const char* polys = std::getenv("BP_DUMP_POLYGONS")) {
    for (const char* c = polys; *c;) {
      const int p = std::atoi(c);
      std::printf("polygon %d (%s) n=(%g %g %g):", p, scene.polygons[p].object.c_str(), scene.polygons[p].normal[0],
                  scene.polygons[p].normal[1], scene.polygons[p].normal[2]);
      for (const Vec3& v : scene.polygons[p].vertices) std::printf(" (%.17g %.17g %.17g)", v[0], v[1], v[2]);
      std::printf("\n");
      while (*c && *c != ',') ++c;
      if (*c) ++c;
    }
  }

  // Links to sources: the QT/BP solver's estimate against one with the oracle on the same mesh
  Mesh& m2 = run.mesh();
  const SourceVisibilityLinks exactLinks(m2, caster, oracle, so);
  const Solver exactSolver(m2, exactLinks, so);
  int classDiff = 0, ffDiff = 0;
  double maxRel = 0;
  for (const Link& l : run.solver().links()) {
    if (!scene.materials[scene.polygons[mesh.element(l.source).polygon].material].isEmitter()) continue;
    const Link a = run.solver().estimate(l.receiver, l.source);
    const Link b = exactSolver.estimate(l.receiver, l.source);
    const double rel = std::fabs(a.formFactor - b.formFactor) / std::max(b.unoccluded, 1e-300);
    maxRel = std::max(maxRel, rel);
    if (a.cls != b.cls) ++classDiff;
    if (rel > 1e-9) {
      ++ffDiff;
      if (ffDiff < 20)
        std::printf("  link %d<-%d poly %d (%s) Fbp %.9g Fex %.9g Fu %.6g rel %.3g cls %d/%d\n", l.receiver, l.source,
                    mesh.element(l.receiver).polygon, scene.polygons[mesh.element(l.receiver).polygon].object.c_str(),
                    a.formFactor, b.formFactor, b.unoccluded, rel, int(a.cls), int(b.cls));
    }
  }
  std::printf("links: class differs %d, |ΔF|/Fu > 1e-9: %d, max %.3g\n", classDiff, ffDiff, maxRel);
}

// Oracle and DM along a segment: $BP_WALK = "scene,polygon,x,y,z,dx,dy,dz": at x + t d for t = 10^-k.
int walk() {
  const char* spec = std::getenv("BP_WALK");
  if (!spec) return usage();
  char name[64];
  int poly;
  double p[6];
  if (std::sscanf(spec, "%63[^,],%d,%lf,%lf,%lf,%lf,%lf,%lf", name, &poly, &p[0], &p[1], &p[2], &p[3], &p[4], &p[5]) != 8)
    return usage();
  const Scene scene = shippedScene(name);
  const RayCaster caster(scene);
  VisibilityCache cache(scene, caster);
  const ExactVisibility& oracle = cache.oracle();
  const DiscontinuityMesh& dm = cache.discontinuityMesh();
  const int light = scene.lights[0];
  const Vec3& n = scene.polygons[poly].normal;
  for (int k = -1; k <= 17; ++k) {
    const double t = k == 17 ? 0 : std::pow(10.0, -k);
    const Vec3 x = Vec3{p[0], p[1], p[2]} + Vec3{p[3], p[4], p[5]} * t;
    const SourceSample a = dm.evaluate(x, n, poly, light, 0);
    const VisibleSource vs = oracle.visibleSource(x, n, poly, light);
    const DmFace* f = dm.locate(x, poly, light);
    std::printf("t %-8.0e Fbp %.12g Fex %.12g (path %d) %s | face %s area %.3g\n", t, a.formFactor, vs.formFactor,
                int(vs.path), structureString(vs).c_str(),
                f ? structureString(f->backprojection.structure()).c_str() : "none", f ? f->area : 0.0);
  }
  return 0;
}

// Writes a false-colour difference of two PNGs ($BP_DIFF_A, $BP_DIFF_B) to $BP_DIFF_OUT.
int diffImages() {
  const char* pa = std::getenv("BP_DIFF_A");
  const char* pb = std::getenv("BP_DIFF_B");
  const char* po = std::getenv("BP_DIFF_OUT");
  if (!pa || !pb || !po) return usage();
  const ImageFile a = readImage(pa), b = readImage(pb);
  const int w = a.image.width, h = a.image.height;
  std::vector<uint8_t> out(static_cast<size_t>(w) * h * 3);
  std::vector<std::tuple<int, int, int>> big;
  for (int i = 0; i < w * h; ++i) {
    int d = 0;
    for (int c = 0; c < 3; ++c) d = std::max(d, std::abs(int(a.rgb8[3 * i + c]) - int(b.rgb8[3 * i + c])));
    const int g = b.rgb8[3 * i + 1] / 3;
    out[3 * i] = static_cast<uint8_t>(std::min(255, d * 16 + g));
    out[3 * i + 1] = static_cast<uint8_t>(d ? 0 : g);
    out[3 * i + 2] = static_cast<uint8_t>(d ? 0 : g);
    if (d > 8) big.push_back({d, i % w, i / w});
  }
  writePng(po, w, h, out);
  std::sort(big.rbegin(), big.rend());
  std::printf("%zu pixels differ by > 8\n", big.size());
  for (size_t i = 0; i < std::min<size_t>(big.size(), 20); ++i)
    std::printf("  (%d, %d): %d\n", std::get<1>(big[i]), std::get<2>(big[i]), std::get<0>(big[i]));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string what = argc == 2 ? argv[1] : "";
  if (what == "desk_chair" || what == "books") {
    diagnose(what);
    return 0;
  }
  if (what == "walk") return walk();
  if (what == "diff") return diffImages();
  return usage();
}
