// link_diag: where the links of a QT/RT solve go (issue 15: the light-per-desk office). Runs the solver
// as `penumbra solve SCENE --clustering on|off` does (contact split, the scene's options) and prints,
// per link kind (element links from a light, element links between reflectors, cluster links carrying a
// light's emission, cluster links between reflectors), how many there are, the power they carry and
// how far their two ends are apart (centroid distance in the floor plane, bins of the office's 4 m
// cells), plus the solver's phases per iteration. Printed figures, no assertions.
//
//   link_diag SCENE [--clustering on|off] [--cluster-refine bound|estimate] [--cluster-bound sphere|oriented] [--threads N] [--bf-eps E]
#include <tbb/global_control.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>

#include "hierarchy/contact.h"
#include "radiosity/solver.h"
#include "raycast/ray_caster.h"
#include "scene/scene.h"

using namespace penumbra;

namespace {

constexpr std::array<double, 4> kBins = {2.0, 4.0, 8.0, 16.0};  // floor-plane distance bins (m)

int binOf(double d) {
  for (size_t i = 0; i < kBins.size(); ++i)
    if (d < kBins[i]) return static_cast<int>(i);
  return static_cast<int>(kBins.size());
}

struct Row {
  std::array<long, kBins.size() + 1> count{};
  std::array<double, kBins.size() + 1> power{};
  long total() const {
    long t = 0;
    for (long c : count) t += c;
    return t;
  }
};

void print(const char* name, const Row& r) {
  std::printf("%-34s %9ld", name, r.total());
  double p = 0;
  for (double x : r.power) p += x;
  for (size_t i = 0; i < r.count.size(); ++i) std::printf(" %9ld (%5.1f%%)", r.count[i], p > 0 ? 100 * r.power[i] / p : 0.0);
  std::printf("  power %.4g W\n", p);
}

double planeDistance(const Vec3& a, const Vec3& b) { return std::hypot(a.x - b.x, a.z - b.z); }

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: link_diag SCENE [--clustering on|off] [--cluster-refine bound|estimate] [--cluster-bound sphere|oriented] [--threads N] [--bf-eps E]\n");
    return 2;
  }
  bool clustering = true, estimate = false, sphere = false;
  int threads = 0;
  double bfEps = -1;
  for (int i = 2; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--clustering")) clustering = !std::strcmp(argv[i + 1], "on");
    else if (!std::strcmp(argv[i], "--cluster-refine")) estimate = !std::strcmp(argv[i + 1], "estimate");
    else if (!std::strcmp(argv[i], "--cluster-bound")) sphere = !std::strcmp(argv[i + 1], "sphere");
    else if (!std::strcmp(argv[i], "--threads")) threads = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--bf-eps")) bfEps = std::atof(argv[i + 1]);
  }
  std::unique_ptr<tbb::global_control> limit;
  if (threads > 0) limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, threads);

  const Scene scene = splitContactFootprints(loadScene(argv[1], {}));
  SolverOptions o = sceneSolverOptions(scene);
  o.clustering = clustering;
  o.clusterRefinement = estimate ? SolverOptions::ClusterRefinement::kEstimate : SolverOptions::ClusterRefinement::kBound;
  o.clusterBound = sphere ? SolverOptions::ClusterBound::kSphere : SolverOptions::ClusterBound::kOriented;
  o.progress = false;
  if (bfEps > 0) o.bfEps = bfEps;
  Mesh mesh = Mesh::fromScene(scene, o.minArea);
  RayCaster caster(scene);
  Solver solver(mesh, caster, o);
  solver.run();

  const SolverStats& st = solver.stats();
  std::printf("%s: %zu polygons, %zu lights, clustering %s, eps_BF %.3g W\n", argv[1], scene.polygons.size(),
              scene.lights.size(), clustering ? "on" : "off", o.bfEps);
  std::printf("solver %.2f s: initial linking %.2f, refine %.2f, solve %.2f; rays %ld; leaves %d\n", st.totalSeconds,
              st.linkSeconds, st.refineSeconds, st.solveSeconds, st.rays, mesh.leafCount());
  for (const IterationRecord& r : st.iterations)
    std::printf("  iteration %2d: refine %6.2f s solve %6.2f s, %8ld links (%7ld new) %7ld cluster links, %9ld rays, %3d sweeps\n",
                r.iteration, r.refineSeconds, r.solveSeconds, r.links, r.newLinks, r.clusterLinks, r.rays, r.sweeps);

  // Element links: per kind, distance bin and the power they carry, max_c(B_q) F A_p
  std::array<Row, 2> element;        // from a light, between reflectors
  std::array<std::array<long, 3>, 2> cls{};  // unoccluded, partial, occluded
  std::array<long, 2> atLeafSource{};        // links whose source is an unsplit polygon root
  for (size_t k = 0; k < solver.links().size(); ++k) {
    const Link& l = solver.links()[k];
    const Element& p = mesh.element(l.receiver);
    const Element& q = mesh.element(l.source);
    const int kind = scene.materials[scene.polygons[q.polygon].material].isEmitter() ? 0 : 1;
    const int bin = binOf(planeDistance(p.centroid, q.centroid));
    ++element[kind].count[bin];
    element[kind].power[bin] += solver.gatheredRadiosity(k).maxComponent() * l.formFactor * p.area;
    ++cls[kind][static_cast<int>(l.cls)];
    atLeafSource[kind] += q.parent < 0 ? 1 : 0;
  }
  std::printf("\nlinks by floor-plane distance:            total       <2 m (power)      2-4 m          4-8 m          8-16 m         >16 m\n");
  print("element links from a light", element[0]);
  print("element links between reflectors", element[1]);
  for (int kind = 0; kind < 2; ++kind)
    std::printf("  %s: unoccluded %ld, partial %ld, occluded %ld; source a whole polygon %ld\n",
                kind == 0 ? "from a light" : "between reflectors", cls[kind][0], cls[kind][1], cls[kind][2],
                atLeafSource[kind]);

  // Cluster links: the power a cluster link carries is transfer × Φ_source × A_receiver
  if (const ClusterTree* tree = solver.clusterTree()) {
    std::vector<double> emitted(tree->nodeCount(), 0), reflected(tree->nodeCount(), 0);
    for (int n = tree->nodeCount() - 1; n >= 0; --n) {
      const ClusterNode& nd = tree->node(n);
      if (nd.isLeaf()) {
        const int poly = tree->polygonOf(n);
        const double a = scene.polygons[poly].area;
        const Rgb e = scene.materials[scene.polygons[poly].material].emission;
        emitted[n] = e.maxComponent() * a;
        reflected[n] = (solver.radiosity(mesh.root(poly)) - e).maxComponent() * a;
      } else {
        emitted[n] = emitted[nd.left] + emitted[nd.right];
        reflected[n] = reflected[nd.left] + reflected[nd.right];
      }
    }
    std::array<Row, 2> cluster;
    std::array<std::array<long, 3>, 2> shape{};  // polygon ← node, node ← polygon, node ← node
    for (const ClusterLink& l : solver.clusterLinks()) {
      const ClusterNode& a = tree->node(l.receiver);
      const ClusterNode& b = tree->node(l.source);
      const int kind = emitted[l.source] > 0 ? 0 : 1;
      const int bin = binOf(planeDistance(a.centre, b.centre));
      ++cluster[kind].count[bin];
      cluster[kind].power[bin] += (l.transfer * reflected[l.source] + l.transferEmitted * emitted[l.source]) * a.area;
      ++shape[kind][a.isLeaf() ? 0 : (b.isLeaf() ? 1 : 2)];
    }
    print("cluster links from a light's node", cluster[0]);
    print("cluster links between reflectors", cluster[1]);
    for (int kind = 0; kind < 2; ++kind)
      std::printf("  %s: polygon <- node %ld, node <- polygon %ld, node <- node %ld\n",
                  kind == 0 ? "from a light's node" : "between reflectors", shape[kind][0], shape[kind][1], shape[kind][2]);
  }
  const Rgb power = solver.totalPower();
  std::printf("\ntotal power %.6g %.6g %.6g W, emitted %.6g W; invariants %s\n", power.r, power.g, power.b,
              solver.emittedPower().g, solver.invariants().ok() ? "ok" : "VIOLATED");
  return 0;
}
