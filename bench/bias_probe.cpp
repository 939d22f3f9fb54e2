// bias_probe: where a radiosity solution's per-region error against the path-traced truth comes from
// (issue 12, docs/results.md). Not a Google Benchmark: a measuring tool with its own main.
//
//   bias_probe SCENE.json TRUTH_DIR [key=value ...]
//
// Solves the study's radiosity reference (QT/exact, A_ε/4^level, ε_BF/4^level, τ/10, the contact split)
// and, at the pixel centres of each region (object:side as the study names them), compares with the
// truth (TRUTH_DIR/truth.exr, a study cache entry):
//   display  the solution's image (vertex-interpolated radiosity),
//   exDir    the display with its direct part replaced by the exact direct light at the pixel (the study's
//            radiosity reference row: exact direct + the solution's interreflected light),
//   fg       a final gather: the exact direct light plus ρ/π ∫ L_solution cos dω by cosine-weighted rays
//            into the solution's displayed radiance (the receiver's own links are not used),
//   links    the indirect irradiance the receiver's leaf gathers over its links (and its ancestors'),
// and splits the indirect irradiance of fg and links by the object the light comes from. If fg matches
// the truth and links do not, the receiver's links lose the light; if fg is dark too, its surroundings are.
//
// Keys: regions=a:-z,b:+y (default: every region of at least 200 pixels), level=1, fg=256 (rays per pixel),
// hitDirect=0 (1: fg's hits take their direct light from a shadow ray per light at the hit, the study's
// default row, and the display's interreflected part only; 2: that, and the other on the same rays),bins=0 with axis=x|y|z (a profile of the first region along that axis), split=1, and solver options
// nearPoints, rays, sourceFrontier, vertexGather, kernelVisibility, sourceQuadrature, bfEps, minArea
// (absolute, after level), config=QT/exact; dump=OBJECT,x,y,z lists the links gathered at that point.
#include <tbb/parallel_for.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <string>

#include "core/rng.h"
#include "hierarchy/contact.h"
#include "pipeline/configuration.h"
#include "radiosity/solver.h"
#include "render/camera.h"
#include "render/image.h"
#include "render/renderer.h"
#include "render/solution_view.h"
#include "study/truth.h"
#include "visibility/exact_visibility.h"

using namespace penumbra;

namespace {

struct Acc {
  long n = 0;
  double truth = 0, display = 0, direct = 0, fg = 0, displayDirect = 0;  // radiance, Σ channels
  double fgDisplayHits = 0;  // with hitDirect=2: fg with the hits' direct light from the display
  double eTruth = 0, eFg = 0, eLinks = 0, eLinksPoint = 0;  // indirect irradiance, Σ channels
  std::map<std::string, double> fgBy, linksBy, partialBy;
  void add(const Acc& o) {
    n += o.n;
    truth += o.truth, display += o.display, direct += o.direct, fg += o.fg, displayDirect += o.displayDirect;
    fgDisplayHits += o.fgDisplayHits;
    eTruth += o.eTruth, eFg += o.eFg, eLinks += o.eLinks, eLinksPoint += o.eLinksPoint;
    for (auto& [k, v] : o.fgBy) fgBy[k] += v;
    for (auto& [k, v] : o.linksBy) linksBy[k] += v;
    for (auto& [k, v] : o.partialBy) partialBy[k] += v;
  }
};

void basis(const Vec3& n, Vec3& t, Vec3& b) {
  const Vec3 a = std::fabs(n.x) > 0.5 ? Vec3{0, 1, 0} : Vec3{1, 0, 0};
  t = normalize(cross(a, n));
  b = cross(n, t);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: bias_probe SCENE.json TRUTH_DIR [key=value ...]\n");
    return 2;
  }
  std::map<std::string, std::string> kv;
  for (int i = 3; i < argc; ++i) {
    std::string a = argv[i];
    const size_t eq = a.find('=');
    if (eq == std::string::npos) return std::fprintf(stderr, "bad argument %s\n", argv[i]), 2;
    kv[a.substr(0, eq)] = a.substr(eq + 1);
  }
  auto num = [&](const char* k, double d) { return kv.count(k) ? std::stod(kv[k]) : d; };
  const Scene input = loadScene(argv[1]);
  const Scene scene = num("split", 1) != 0 ? splitContactFootprints(input) : input;
  RayCaster caster(scene);
  VisibilityCache shared(scene, caster);
  const ExactVisibility& oracle = shared.oracle();

  SolverOptions o = sceneSolverOptions(scene);
  o.progress = false;
  o.seed = 1;
  o.srcEps = 0;  // the study's reference judges every link by ε_BF
  const double shrink = std::pow(4.0, num("level", 1));
  o.minArea /= shrink;
  o.bfEps /= shrink;
  o.tolerance /= 10;
  o.maxIterations = std::max(o.maxIterations, 30);
  o.nearPoints = static_cast<int>(num("nearPoints", o.nearPoints));
  o.rays = static_cast<int>(num("rays", o.rays));
  o.sourceFrontier = static_cast<int>(num("sourceFrontier", o.sourceFrontier));
  o.vertexGather = num("vertexGather", 1) != 0;
  o.kernelVisibility = num("kernelVisibility", 1) != 0;
  o.sourceQuadrature = static_cast<int>(num("sourceQuadrature", o.sourceQuadrature));
  o.bfEps = num("bfEps", o.bfEps);
  o.minArea = num("minArea", o.minArea);
  const std::string config = kv.count("config") ? kv["config"] : "QT/exact";
  ConfiguredRun run(scene, caster, *parseConfiguration(config), o, &shared);
  run.run();
  const Solver& solver = run.solver();
  const Mesh& mesh = run.mesh();
  std::fprintf(stderr, "solved: %d leaves, %zu links, %.1f s\n", mesh.leafCount(), solver.links().size(),
               run.totalSeconds());
  const std::vector<Rgb> vv = solver.vertexRadiosity();
  const RadianceFunction display = solutionRadiance(solver, vv);
  // hitDirect: what the final gather's rays see is the display's interreflected part plus the hit's own
  // direct light (finalGatherIndirectImage's directAtHits)
  const bool hitDirect = num("hitDirect", 0) != 0, bothFg = num("hitDirect", 0) == 2;
  const std::vector<Rgb> vr = hitDirect ? solver.vertexGather(true) : std::vector<Rgb>();
  const HitDirectLight hitLight(scene, caster);
  // The display's direct part: ρ × the exact direct irradiance at the vertices, interpolated alike
  std::vector<Rgb> vd(mesh.vertexCount());
  for (int e : mesh.leaves())
    for (int v : mesh.leafBoundaries().of(e))
      vd[v] = scene.materials[scene.polygons[mesh.element(e).polygon].material].reflectance * solver.vertexDirect(v);

  const Image truth = readImage(std::string(argv[2]) + "/truth.exr").image;
  const CameraDesc& cd = scene.cameras.front();
  const Camera camera(cd);
  const std::vector<std::string> objects = pixelObjects(scene, caster, cd);
  std::map<std::string, std::vector<size_t>> pixels;
  for (size_t i = 0; i < objects.size(); ++i)
    if (!objects[i].empty()) pixels[objects[i]].push_back(i);
  std::vector<std::string> regions;
  if (kv.count("regions")) {
    std::stringstream ss(kv["regions"]);
    for (std::string r; std::getline(ss, r, ',');) regions.push_back(r);
  } else {
    for (auto& [name, idx] : pixels)
      if (idx.size() >= 200) regions.push_back(name);
  }
  const int fgRays = static_cast<int>(num("fg", 256));
  const int side = std::max(1, static_cast<int>(std::lround(std::sqrt(fgRays))));
  const int bins = static_cast<int>(num("bins", 0));
  const int axis = kv.count("axis") ? (kv["axis"] == "x" ? 0 : kv["axis"] == "y" ? 1 : 2) : 1;

  // Per mesh element: the begin of its links (links are sorted by receiver).
  const std::vector<Link>& links = solver.links();
  std::vector<size_t> begin(mesh.elementCount() + 1, 0);
  for (const Link& l : links) ++begin[l.receiver + 1];
  for (int e = 0; e < mesh.elementCount(); ++e) begin[e + 1] += begin[e];

  if (kv.count("dump")) {  // the links gathered at one point: dump=polygonObject,x,y,z
    std::stringstream ss(kv["dump"]);
    std::string ob, c;
    std::getline(ss, ob, ',');
    Vec3 x;
    for (int a = 0; a < 3; ++a) std::getline(ss, c, ','), x[a] = std::stod(c);
    int poly = -1;
    for (size_t i = 0; i < scene.polygons.size(); ++i)
      if (scene.polygons[i].object == ob && mesh.locateLeaf(static_cast<int>(i), x) >= 0) {
        const Polygon& P = scene.polygons[i];
        if (std::fabs(dot(P.normal, x - P.vertices[0])) > 1e-9) continue;
        const int leaf = mesh.locateLeaf(static_cast<int>(i), x);
        (void)leaf;
        bool inside = true;  // the point is inside this (convex) piece
        for (size_t k = 0; k < P.vertices.size(); ++k) {
          const Vec3& a = P.vertices[k];
          const Vec3& b = P.vertices[(k + 1) % P.vertices.size()];
          inside = inside && dot(cross(b - a, x - a), P.normal) >= -1e-12;
        }
        if (inside) poly = static_cast<int>(i);
      }
    std::printf("dump at (%g %g %g) on polygon %d\n", x.x, x.y, x.z, poly);
    for (int el = mesh.locateLeaf(poly, x); el >= 0; el = mesh.element(el).parent)
      for (size_t kk = begin[el]; kk < begin[el + 1]; ++kk) {
        const Link& l = links[kk];
        const Element& q = mesh.element(l.source);
        const Rgb bq = solver.gatheredRadiosity(kk);
        std::printf("  recv %d (area %.5f depth %d) <- %s elem %d (area %.4f depth %d) %s F %.5f Fu %.5f Fpt %.5f B %.4f  FB %.6f\n",
                    el, mesh.element(el).area, mesh.element(el).depth, scene.polygons[q.polygon].object.c_str(),
                    l.source, q.area, q.depth, l.cls == LinkClass::Unoccluded ? "U" : l.cls == LinkClass::Partial ? "P" : "O",
                    l.formFactor, l.unoccluded, mesh.pointFormFactor(x, scene.polygons[poly].normal, l.source),
                    bq.sum() / 3, l.formFactor * bq.sum() / 3);
      }
  }
  // "exDir": the display with its direct part replaced by the exact direct light at the pixel (the study's
  // radiosity reference: exact direct + the solution's interreflected light)
  std::printf("%-28s %6s %9s %8s %8s %8s | %7s %8s | %9s %8s %8s %8s\n", "region", "pixels", "truth", "display",
              "exDir", "fg", "dir/tr", "dDir/dir", "E_ind tr", "fg/tr", "links/tr", "lpoint/tr");
  for (const std::string& region : regions) {
    const std::vector<size_t>& idx = pixels[region];
    if (idx.empty()) continue;
    std::vector<Acc> per(idx.size());
    std::vector<double> coord(idx.size()), coord2(idx.size());
    const int axis2 = kv.count("axis2") ? (kv["axis2"] == "x" ? 0 : kv["axis2"] == "y" ? 1 : 2) : 0;
    tbb::parallel_for(size_t(0), idx.size(), [&](size_t k) {
      const size_t i = idx[k];
      const int px = static_cast<int>(i % camera.width()), py = static_cast<int>(i / camera.width());
      const Vec3 d = camera.direction(px + 0.5, py + 0.5);
      const Hit hit = caster.closestHit(camera.position(), d);
      if (hit.polygon < 0) return;
      const Polygon& poly = scene.polygons[hit.polygon];
      const Material& mat = scene.materials[poly.material];
      SurfacePoint sp{hit.polygon, hit.point, poly.normal, dot(d, poly.normal) < 0};
      const Vec3 x = hit.point, n = poly.normal;
      coord[k] = x[axis];
      coord2[k] = x[axis2];
      Acc& a = per[k];
      a.n = 1;
      a.truth = truth.pixels[i].sum();
      a.display = display(sp).sum();
      Rgb eDir;
      for (int light : scene.lights)
        eDir += scene.materials[scene.polygons[light].material].emission *
                oracle.evaluate(x, n, hit.polygon, light, 0).formFactor;
      const Rgb ld = (mat.emission + mat.reflectance * eDir) / M_PI;
      a.direct = ld.sum();
      a.displayDirect = ((mat.emission + solver.radiosityAt(hit.polygon, x, vd)) / M_PI).sum();
      // Truth's indirect irradiance per channel: (T − L_direct) π / ρ
      for (int c = 0; c < 3; ++c)
        if (mat.reflectance[c] > 0) a.eTruth += (truth.pixels[i][c] - ld[c]) * M_PI / mat.reflectance[c];
      // Final gather into the solution's displayed radiance (reflected part only: the direct is exact)
      Vec3 t, b;
      basis(n, t, b);
      Rng rng(mixSeed(77, i));
      Rgb e, e0;
      for (int s = 0; s < side * side; ++s) {
        const double u1 = ((s % side) + rng.uniform()) / side, u2 = ((s / side) + rng.uniform()) / side;
        const double r = std::sqrt(u1), phi = 2 * M_PI * u2;
        const Vec3 dir = t * (r * std::cos(phi)) + b * (r * std::sin(phi)) + n * std::sqrt(std::max(0.0, 1 - u1));
        const Hit h = caster.closestHit(x, dir, 0, INFINITY, hit.polygon);
        if (h.polygon < 0) continue;
        const Polygon& hp = scene.polygons[h.polygon];
        if (!(dot(dir, hp.normal) < 0)) continue;
        const Rgb lr = hitDirect ? solver.radiosityAt(h.polygon, h.point, vr) +
                                       scene.materials[hp.material].reflectance *
                                           hitLight.irradiance(h.polygon, h.point, hp.normal, rng)
                                 : solver.radiosityAt(h.polygon, h.point, vv) - scene.materials[hp.material].emission;
        if (bothFg) e0 += (solver.radiosityAt(h.polygon, h.point, vv) - scene.materials[hp.material].emission) / (side * side);
        const Rgb contrib = lr / (side * side);  // E = π ∫ L cos/π dω ≈ π mean(L) = mean(B)
        e += contrib;
        a.fgBy[hp.object] += contrib.sum();
      }
      a.eFg = e.sum();
      a.fg = (ld + mat.reflectance * e / M_PI).sum();
      a.fgDisplayHits = (ld + mat.reflectance * e0 / M_PI).sum();
      // The receiver's links (the leaf and its ancestors), reflected light only
      for (int el = mesh.locateLeaf(hit.polygon, x); el >= 0; el = mesh.element(el).parent)
        for (size_t kk = begin[el]; kk < begin[el + 1]; ++kk) {
          const Link& l = links[kk];
          if (l.formFactor <= 0) continue;
          const int sp2 = mesh.element(l.source).polygon;
          Rgb bq = solver.gatheredRadiosity(kk) - scene.materials[scene.polygons[sp2].material].emission;
          if (scene.isLight(sp2)) continue;
          const double v = (bq * l.formFactor).sum();
          a.eLinks += v;
          a.linksBy[scene.polygons[sp2].object] += v;
          if (l.cls != LinkClass::Unoccluded) a.partialBy[scene.polygons[sp2].object] += v;
          a.eLinksPoint += (bq * (l.cls == LinkClass::Unoccluded ? mesh.pointFormFactor(x, n, l.source) : l.formFactor)).sum();
        }
    });
    auto print = [&](const std::string& name, const Acc& s) {
      std::printf("%-28s %6ld %9.5f %8.4f %8.4f %8.4f | %7.4f %8.4f | %9.5f %8.4f %8.4f %8.4f\n", name.c_str(), s.n,
                  s.truth / s.n, s.display / s.truth, (s.display - s.displayDirect + s.direct) / s.truth,
                  s.fg / s.truth, s.direct / s.truth,
                  s.direct > 0 ? s.displayDirect / s.direct : 0, s.eTruth / s.n, s.eFg / s.eTruth, s.eLinks / s.eTruth,
                  s.eLinksPoint / s.eTruth);
    };
    auto breakdown = [&](Acc sum) {
    std::set<std::string> objs;
    for (auto& [k, v] : sum.fgBy) objs.insert(k);
    for (auto& [k, v] : sum.linksBy) objs.insert(k);
    for (const std::string& ob : objs) {
      const double f = sum.fgBy[ob] / sum.n, l = sum.linksBy[ob] / sum.n;
      if (std::max(f, l) < 0.01 * sum.eFg / sum.n) continue;
      std::printf("    from %-20s fg %9.5f links %9.5f  (links/fg %.4f; partial %.0f %%)\n", ob.c_str(), f, l,
                  f > 0 ? l / f : 0, l > 0 ? 100 * sum.partialBy[ob] / sum.n / l : 0);
    }
    };
    Acc sum;
    for (const Acc& a : per) sum.add(a);
    print(region, sum);
    if (bothFg) std::printf("    fg with the hits' direct light from the display: %.4f\n", sum.fgDisplayHits / sum.truth);
    breakdown(sum);
    const int map = static_cast<int>(num("map", 0));
    if (map > 0 && region == regions.front()) {
      double lo = INFINITY, hi = -INFINITY, lo2 = INFINITY, hi2 = -INFINITY;
      for (size_t k = 0; k < per.size(); ++k)
        lo = std::min(lo, coord[k]), hi = std::max(hi, coord[k]), lo2 = std::min(lo2, coord2[k]), hi2 = std::max(hi2, coord2[k]);
      std::vector<Acc> cell(map * map);
      for (size_t k = 0; k < per.size(); ++k) {
        const int a = std::min(map - 1, static_cast<int>((coord[k] - lo) / (hi - lo + 1e-12) * map));
        const int b = std::min(map - 1, static_cast<int>((coord2[k] - lo2) / (hi2 - lo2 + 1e-12) * map));
        cell[a * map + b].add(per[k]);
      }
      std::printf("map: rows %c %.3f..%.3f, columns %c %.3f..%.3f; display direct / exact direct, then display / truth\n",
                  "xyz"[axis], lo, hi, "xyz"[axis2], lo2, hi2);
      for (int pass = 0; pass < 2; ++pass)
        for (int a = 0; a < map; ++a) {
          for (int b = 0; b < map; ++b) {
            const Acc& c = cell[a * map + b];
            if (c.n == 0) std::printf("   .   ");
            else std::printf(" %6.3f", pass == 0 ? c.displayDirect / c.direct : c.display / c.truth);
          }
          std::printf("\n");
        }
    }
    if (bins > 0 && region == regions.front()) {
      double lo = INFINITY, hi = -INFINITY;
      for (double c : coord) lo = std::min(lo, c), hi = std::max(hi, c);
      std::vector<Acc> bin(bins);
      for (size_t k = 0; k < per.size(); ++k) {
        const int bi = std::min(bins - 1, static_cast<int>((coord[k] - lo) / (hi - lo + 1e-12) * bins));
        bin[bi].add(per[k]);
      }
      for (int bi = 0; bi < bins; ++bi)
        if (bin[bi].n > 0) {
          char nm[64];
          std::snprintf(nm, sizeof nm, "  %c %.4f..%.4f", "xyz"[axis], lo + (hi - lo) * bi / bins,
                        lo + (hi - lo) * (bi + 1) / bins);
          print(nm, bin[bi]);
          if (num("binObjects", 0) != 0) breakdown(bin[bi]);
        }
    }
  }
  return 0;
}
