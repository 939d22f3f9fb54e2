#include "radiosity/solver.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <limits>
#include <numeric>
#include <span>

#include "core/error.h"
#include "core/log.h"
#include "core/rng.h"
#include "core/timer.h"
#include "geometry/form_factor.h"
#include "geometry/predicates.h"
#include "geometry/vec2.h"
#include "visibility/shaft.h"

namespace penumbra {
namespace {

/// n stratified sample positions in [0,1)²: a jittered √n × √n grid when n is a square, else N-rooks
/// (one sample per row and per column of an n × n grid).
void stratifiedSamples(int n, Rng& rng, std::vector<Vec2>& out) {
  out.resize(n);
  const int side = static_cast<int>(std::lround(std::sqrt(static_cast<double>(n))));
  if (side * side == n) {
    for (int i = 0; i < n; ++i)
      out[i] = {((i % side) + rng.uniform()) / side, ((i / side) + rng.uniform()) / side};
    return;
  }
  std::vector<int> perm(n);
  std::iota(perm.begin(), perm.end(), 0);
  for (int i = n - 1; i > 0; --i) std::swap(perm[i], perm[rng.nextU32() % static_cast<uint32_t>(i + 1)]);
  for (int i = 0; i < n; ++i) out[i] = {(i + rng.uniform()) / n, (perm[i] + rng.uniform()) / n};
}

/// True when some corner of `b` lies strictly in front of the plane of polygon `a` (relative tolerance
/// on the polygon size: touching and coplanar polygons do not see each other).
bool facesTowards(const Polygon& a, const Polygon& b) {
  const Vec3& o = a.vertices[0];
  const double scale = std::sqrt(std::max(a.area, b.area));
  for (const Vec3& v : b.vertices)
    if (dot(a.normal, v - o) > 1e-9 * scale) return true;
  return false;
}

/// Hands the heap's free pages back to the system (glibc's malloc_trim): after a phase that frees large
/// arrays (the refinement's merge, the frontier pools' blocks), glibc keeps freed chunks below its
/// dynamic mmap threshold (up to 32 MiB each) in the heap, resident, and the next phase's peak stacks on
/// them. No effect on any value.
void releaseFreeMemory() {
#if defined(__GLIBC__)
  malloc_trim(0);
#endif
}

}  // namespace

SolverOptions sceneSolverOptions(const Scene& scene) {
  SolverOptions s;
  double emitted = 0, maxArea = 0;
  for (const Polygon& p : scene.polygons) {
    emitted += scene.materials[p.material].emission.maxComponent() * p.area;
    maxArea = std::max(maxArea, p.area);
  }
  s.bfEps = scene.solver.bfEps.value_or(2e-4 * (emitted > 0 ? emitted : 1));
  // ε_src: the scene's, else a scene's own ε_BF as a fraction of its emitted power (its source links then
  // refine at its own parameters as they did when ε_BF judged them), else kDefaultSrcEps
  const double own = scene.solver.bfEps && emitted > 0 ? std::min(*scene.solver.bfEps / emitted, 0.5) : kDefaultSrcEps;
  s.srcEps = scene.solver.srcEps.value_or(own);
  s.minArea = scene.solver.minArea.value_or(maxArea / 4096);
  s.rays = scene.solver.rays.value_or(16);
  s.maxIterations = scene.solver.maxIterations.value_or(12);
  s.tolerance = scene.solver.tolerance.value_or(1e-3);
  return s;
}

std::string sourceRefinementName(SolverOptions::SourceRefinement r) {
  return r == SolverOptions::SourceRefinement::kIrradiance ? "irradiance" : "power";
}

std::optional<SolverOptions::SourceRefinement> parseSourceRefinement(const std::string& name) {
  if (name == "power") return SolverOptions::SourceRefinement::kPower;
  if (name == "irradiance") return SolverOptions::SourceRefinement::kIrradiance;
  return std::nullopt;
}

namespace {
/// Per polygon: 1 for light sources (emitters).
std::vector<uint8_t> lightPolygons(const Scene& scene) {
  std::vector<uint8_t> out;
  for (const Polygon& p : scene.polygons) out.push_back(scene.materials[p.material].isEmitter() ? 1 : 0);
  return out;
}
}  // namespace

Solver::Solver(Mesh& mesh, const RayCaster& caster, SolverOptions options)
    : Solver(mesh, std::make_unique<RayLinks>(mesh, caster, options), options) {}

Solver::Solver(Mesh& mesh, const LinkEstimator& links, SolverOptions options)
    : Solver(mesh, std::unique_ptr<LinkEstimator>(), std::move(options)) {
  m_estimator = &links;
}

Solver::Solver(Mesh& mesh, std::unique_ptr<LinkEstimator> own, SolverOptions options)
    : m_mesh(mesh), m_ownEstimator(std::move(own)), m_estimator(m_ownEstimator.get()), m_options(std::move(options)) {
  PENUMBRA_CHECK(m_options.rays >= 1, "rays per link must be at least 1");
  const Scene& scene = mesh.scene();
  for (const Polygon& p : scene.polygons) {
    m_emission.push_back(scene.materials[p.material].emission);
    m_reflectance.push_back(scene.materials[p.material].reflectance);
    m_isLight.push_back(scene.materials[p.material].isEmitter());
    m_sourcePower.push_back(scene.materials[p.material].emission.maxComponent() * p.area);
  }
  // ε_src is relative to the scene's emitted power Σ_q Φ_q (what ε_BF's default and a scene's own bf_eps
  // are relative to), the same for every source: a dim light's links are not refined more finely than
  // a bright one's would be
  const double emitted = std::accumulate(m_sourcePower.begin(), m_sourcePower.end(), 0.0);
  for (double& phi : m_sourcePower)
    if (phi > 0) phi = emitted;
  PENUMBRA_CHECK(m_options.sourceQuadrature >= 1, "source quadrature needs at least one point");
}

RayLinks::RayLinks(const Mesh& mesh, const RayCaster& caster, const SolverOptions& options)
    : m_mesh(mesh), m_caster(caster), m_rays(options.rays), m_nearPoints(options.nearPoints),
      m_lightGridReach(options.lightGridReach), m_seed(options.seed),
      m_kernelVisibility(options.kernelVisibility), m_midpointRule(options.midpointRule && options.kernelVisibility),
      m_isLight(lightPolygons(mesh.scene())) {
  PENUMBRA_CHECK(m_rays >= 1, "rays per link must be at least 1");
}

SourceVisibilityLinks::SourceVisibilityLinks(const Mesh& mesh, const RayCaster& caster, const SourceVisibility& sources,
                                             const SolverOptions& options)
    : m_rays(mesh, caster, options), m_mesh(mesh), m_sources(sources), m_quadrature(options.sourceQuadrature),
      m_irradianceGrid(options.srcEps > 0 && options.sourceRefinement == SolverOptions::SourceRefinement::kIrradiance
                           ? options.irradianceGrid
                           : 0),
      m_seed(options.seed), m_isLight(lightPolygons(mesh.scene())) {
  PENUMBRA_CHECK(m_quadrature >= 1, "source quadrature needs at least one point");
  PENUMBRA_CHECK(m_irradianceGrid >= 0, "the irradiance criterion needs a grid of at least one point");
}

double SourceVisibilityLinks::interpolationError(int receiver, int source, long* evaluations) const {
  // mean_k |F(x_k) − Σ_i w_i(x_k) F(v_i)| over a g × g grid of interior points x_k (at the centres of the
  // parameter cells, mapped as samplePoint maps them), with the element's own interpolation weights: bilinear in
  // (u, v) for quads, barycentric (1 − √u, √u (1 − v), √u v) for triangles (samplePoint's warp).
  const Element& p = m_mesh.element(receiver);
  const Element& q = m_mesh.element(source);
  const Vec3& np = m_mesh.scene().polygons[p.polygon].normal;
  const bool quad = p.shape == ElementShape::Quad && p.cornerCount == 4;
  if (!quad && !(p.shape == ElementShape::Triangle && p.cornerCount == 3)) return -1;
  auto exactAt = [&](const Vec3& x, uint64_t k) {
    return m_sources.evaluate(x, np, p.polygon, q.polygon, mixSeed(m_seed, static_cast<uint64_t>(receiver), k)).formFactor;
  };
  std::array<double, 4> fc{};
  for (int i = 0; i < p.cornerCount; ++i) fc[i] = exactAt(m_mesh.vertex(p.corners[i]), 200 + i);
  const int g = m_irradianceGrid;
  double err = 0;
  for (int a = 0; a < g; ++a)
    for (int b = 0; b < g; ++b) {
      const double u = (a + 0.5) / g, v = (b + 0.5) / g;
      double interp;
      if (quad) {
        interp = fc[0] * (1 - u) * (1 - v) + fc[1] * u * (1 - v) + fc[2] * u * v + fc[3] * (1 - u) * v;
      } else {
        const double su = std::sqrt(u);
        interp = fc[0] * (1 - su) + fc[1] * su * (1 - v) + fc[2] * su * v;
      }
      err += std::fabs(exactAt(m_mesh.samplePoint(receiver, u, v), 300 + a * g + b) - interp);
    }
  if (evaluations) *evaluations += p.cornerCount + g * g;
  return err / (g * g);
}

Link SourceVisibilityLinks::estimate(int receiver, int source, LinkCost& cost) const {
  if (m_isLight[m_mesh.element(source).polygon]) return estimateSourceLink(receiver, source, &cost.sourceEvaluations);
  return m_rays.estimate(receiver, source, cost);
}

Link SourceVisibilityLinks::estimateOrSplit(int receiver, int source,
                                            const std::function<bool(const Link&)>& surelySplit,
                                            LinkCost& cost) const {
  if (m_isLight[m_mesh.element(source).polygon]) return estimate(receiver, source, cost);
  return m_rays.estimateOrSplit(receiver, source, surelySplit, cost);
}

Link SourceVisibilityLinks::estimateSourceLink(int receiver, int source, long* evaluations) const {
  // F_pq = (1/M) Σ_k F(x_k → visible part of q) over M stratified points x_k of the receiver: each term
  // exact (oracle or backprojection), so only the quadrature over p is approximate.
  const Element& p = m_mesh.element(receiver);
  const Element& q = m_mesh.element(source);
  const Scene& scene = m_mesh.scene();
  const Vec3& np = scene.polygons[p.polygon].normal;
  const int m = m_quadrature;
  Rng rng(mixSeed(m_seed, static_cast<uint64_t>(receiver), static_cast<uint64_t>(source)));
  std::vector<Vec2> uv;
  stratifiedSamples(m, rng, uv);
  double f = 0, fu = 0;
  int full = 0, none = 0, counted = 0;
  for (int k = 0; k < m; ++k) {
    const Vec3 x = m_mesh.samplePoint(receiver, uv[k][0], uv[k][1]);
    const SourceSample ss =
        m_sources.evaluate(x, np, p.polygon, q.polygon, mixSeed(m_seed, receiver, k + 1));
    f += ss.formFactor;
    fu += ss.unoccludedFormFactor;
    if (ss.unoccludedFormFactor > 0) {
      full += ss.visibleFraction >= 1 ? 1 : 0;
      none += ss.formFactor <= 0 ? 1 : 0;
      ++counted;
    }
  }
  // With exact visibility the class is proven on the shaft between the element (clusters: their convex
  // outline) and the source: samples (even the corners) can all miss light falling between them, and an
  // "occluded" link is never refined.
  const std::vector<Vec3> outline = m_sources.exact() ? m_mesh.cornerPositions(receiver) : std::vector<Vec3>{};
  const bool shaftClassifies = outline.size() >= 3;
  // Otherwise classification also looks at the element's corners: a shadow boundary crossing the element
  // between the quadrature points must still make the link partial.
  const int corners = shaftClassifies ? 0 : p.cornerCount;
  for (int k = 0; k < corners; ++k) {
    const SourceSample ss = m_sources.evaluate(m_mesh.vertex(p.corners[k]), np, p.polygon, q.polygon,
                                               mixSeed(m_seed, receiver, 100 + k));
    if (ss.unoccludedFormFactor <= 0) continue;  // the corner does not face the light: says nothing
    full += ss.visibleFraction >= 1 ? 1 : 0;
    none += ss.formFactor <= 0 ? 1 : 0;
    ++counted;
  }
  if (evaluations) *evaluations += m + corners;
  Link link;
  link.receiver = receiver;
  link.source = source;
  link.formFactor = f / m;
  link.unoccluded = fu / m;
  link.cls = full == counted ? LinkClass::Unoccluded : (none == counted ? LinkClass::Occluded : LinkClass::Partial);
  if (shaftClassifies) {
    switch (classifyShaft(scene, outline, p.polygon, q.polygon)) {
      case ShaftClass::kUnoccluded: link.cls = LinkClass::Unoccluded; break;
      case ShaftClass::kOccluded: link.cls = LinkClass::Occluded; break;
      case ShaftClass::kPartial: link.cls = LinkClass::Partial; break;
    }
  }
  // The irradiance criterion (SourceRefinement::kIrradiance): nothing to misplace where the source is
  // wholly hidden
  if (m_irradianceGrid > 0)
    link.interpolationError = link.cls == LinkClass::Occluded ? 0.0 : interpolationError(receiver, source, evaluations);
  return link;
}

bool Solver::straddles(int e) const { return m_mesh.straddlesFootprint(e) && canSplit(e); }

bool Solver::straddlesAsSource(int e) const { return m_mesh.straddlesAsSource(e) && canSplit(e); }

bool Solver::splitsStraddlingSource(const Link& l, double margin) const {
  if (!straddlesAsSource(l.source)) return false;
  const double h = m_mesh.hiddenShare(l.source);
  if (h < 0) return true;  // every link on a straddling source (FootprintLinks::kBoth)
  // The power its hidden share misplaces (FootprintLinks::kPower): the link carries about (1 − h) of
  // what the source's visible part sends, as the BF criterion counts it
  const double f = l.cls == LinkClass::Partial
                       ? l.formFactor + m_options.visibilityFactor * (l.unoccluded - l.formFactor)
                       : l.formFactor;
  return h * m_radiosity[l.source].maxComponent() * f * m_mesh.element(l.receiver).area >= margin * m_options.bfEps;
}

bool Solver::canSplit(int e) const {
  // With exact source visibility the source stays whole (the paper): links to it are refined on the
  // receiver side only.
  if (m_estimator->keepsSourcesWhole() && isLightElement(e)) return false;
  return m_mesh.canSubdivide(e);
}

Link RayLinks::estimate(int receiver, int source, LinkCost& cost) const {
  return estimateOrSplit(receiver, source, nullptr, cost);
}

bool RayLinks::whollyInFront(const Element& a, const Element& b) const {
  if (a.cornerCount == 0 || b.cornerCount == 0) return false;
  const Polygon& pa = m_mesh.scene().polygons[a.polygon];
  for (int k = 0; k < b.cornerCount; ++k)
    if (planeSide(pa.normal, pa.vertices[0], m_mesh.vertex(b.corners[k])) <= 0) return false;
  return true;
}

int RayLinks::midpointSide(double r2, double areas, bool near, bool grid) {
  // Small rules whose errors against a 48 × 48 rule were below those of the jittered estimate they
  // replace in median and 99th percentile, per band of r² / (A_p + A_q), the maxima about the same
  // (docs/results.md, "Session 13"): the grid's 8 × 8 by 6 × 6 for near pairs and 4 × 4 for light
  // links, the N points by 3 × 3 within 16 and 2 × 2 beyond.
  if (grid) return near ? 6 : 4;
  return r2 < 16 * areas ? 3 : 2;
}

double RayLinks::midpointG(int lo, int hi, double wLo, double wHi, int side) const {
  // Each element's corners once; every point of one element is strictly in front of the other's plane
  // and sees all of it in front of its own tangent plane, so Lambert's formula needs no clip (the value
  // Mesh::pointFormFactor would return, without its tests).
  const Element& eLo = m_mesh.element(lo);
  const Element& eHi = m_mesh.element(hi);
  const Scene& scene = m_mesh.scene();
  const Vec3& nLo = scene.polygons[eLo.polygon].normal;
  const Vec3& nHi = scene.polygons[eHi.polygon].normal;
  std::array<Vec3, 4> cLo, cHi;
  for (int k = 0; k < eLo.cornerCount; ++k) cLo[k] = m_mesh.vertex(eLo.corners[k]);
  for (int k = 0; k < eHi.cornerCount; ++k) cHi[k] = m_mesh.vertex(eHi.corners[k]);
  const std::span<const Vec3> loopLo(cLo.data(), eLo.cornerCount), loopHi(cHi.data(), eHi.cornerCount);
  double fLo = 0, fHi = 0;
  for (int a = 0; a < side; ++a)
    for (int b = 0; b < side; ++b) {
      const double u = (a + 0.5) / side, v = (b + 0.5) / side;
      fLo += std::max(0.0, pointPolygonFormFactor(m_mesh.samplePoint(lo, u, v), nLo, loopHi));
      fHi += std::max(0.0, pointPolygonFormFactor(m_mesh.samplePoint(hi, u, v), nHi, loopLo));
    }
  return (wLo * eLo.area * fLo + wHi * eHi.area * fHi) / (side * side);
}

Link Solver::estimate(int receiver, int source, long* rays, long* evaluations) const {
  LinkCost cost;
  const Link link = m_estimator->estimate(receiver, source, cost);
  if (rays) *rays += cost.rays;
  if (evaluations) *evaluations += cost.sourceEvaluations;
  return link;
}

Link RayLinks::estimateOrSplit(int receiver, int source, const std::function<bool(const Link&)>& surelySplit,
                               LinkCost& cost) const {
  // A_p F_pq ≈ G_pq = ½ [A_p (1/N) Σ_k F(dA_{x_k} → q) V_k + A_q (1/N) Σ_k F(dA_{y_k} → p) V_k] over N
  // stratified pairs (x_k on p, y_k on q): the exact unoccluded point-to-polygon form factor (Lambert) at
  // the sample points of both elements, times the visibility V_k of the shadow ray x_k → y_k. The
  // unoccluded part is a quadrature of a bounded integrand (no 1/r² singularity to regularise between
  // adjacent elements), so closed environments conserve energy; the visibility is the paper's fraction
  // of unblocked rays; and the symmetric G makes A_p F_pq = A_q F_qp exact.
  const Element& p = m_mesh.element(receiver);
  const Scene& scene = m_mesh.scene();
  const int n = m_rays;

  // Sample points: generated for the lower element id first, so (p, q) and (q, p) compute the same G.
  const int lo = std::min(receiver, source), hi = std::max(receiver, source);
  const Element& eLo = m_mesh.element(lo);
  const Element& eHi = m_mesh.element(hi);
  const Vec3& nLo = scene.polygons[eLo.polygon].normal;
  const Vec3& nHi = scene.polygons[eHi.polygon].normal;
  Rng rng(mixSeed(m_seed, static_cast<uint64_t>(lo), static_cast<uint64_t>(hi)));
  // The per-pair arrays reuse this thread's buffers (an estimate allocated seven of them)
  struct Scratch {
    std::vector<Vec2> sLo, sHi;
    std::vector<int> pairing, segmentOf;
    std::vector<double> ffLo, ffHi;
    std::vector<Segment> segments;
    std::unique_ptr<bool[]> blocked;
    size_t blockedSize = 0;
  };
  thread_local Scratch scratch;
  std::vector<Vec2>& sLo = scratch.sLo;
  std::vector<Vec2>& sHi = scratch.sHi;
  stratifiedSamples(n, rng, sLo);
  stratifiedSamples(n, rng, sHi);
  std::vector<int>& pairing = scratch.pairing;
  pairing.resize(n);
  std::iota(pairing.begin(), pairing.end(), 0);
  for (int i = n - 1; i > 0; --i) std::swap(pairing[i], pairing[rng.nextU32() % static_cast<uint32_t>(i + 1)]);
  // Each element wholly in front of the other: the unoccluded part by the midpoint rule below, and every
  // pair of points is a valid ray (the rays give the visible fraction only)
  const bool smooth = m_midpointRule && whollyInFront(eLo, eHi) && whollyInFront(eHi, eLo);

  // Per pair i: the point form factors at both ends, and the shadow ray where the pair is a possible
  // light path (each point in front of the other).
  std::vector<double>& ffLo = scratch.ffLo;
  std::vector<double>& ffHi = scratch.ffHi;
  ffLo.assign(n, 0.0);
  ffHi.assign(n, 0.0);
  std::vector<int>& segmentOf = scratch.segmentOf;
  segmentOf.assign(n, -1);
  std::vector<Segment>& segments = scratch.segments;
  segments.clear();
  double unoccLo = 0, unoccHi = 0;
  for (int i = 0; i < n; ++i) {
    const Vec3 x = m_mesh.samplePoint(lo, sLo[i][0], sLo[i][1]);
    const Vec3 y = m_mesh.samplePoint(hi, sHi[pairing[i]][0], sHi[pairing[i]][1]);
    if (!smooth) {
      ffLo[i] = m_mesh.pointFormFactor(x, nLo, hi);
      ffHi[i] = m_mesh.pointFormFactor(y, nHi, lo);
      unoccLo += ffLo[i];
      unoccHi += ffHi[i];
    }
    const Vec3 d = y - x;
    if (dot(nLo, d) > 0 && dot(nHi, d) < 0) {
      segmentOf[i] = static_cast<int>(segments.size());
      segments.push_back({x, y, eLo.polygon, eHi.polygon});
    }
  }
  Link link;
  link.receiver = receiver;
  link.source = source;
  // Each side's term is an unbiased estimate of G; they are combined with weights ∝ 1/A² (the
  // variance of A·mean F grows with the element's area: a small element next to a large one has its
  // peak of F(y → small) in a sliver of the large one), which keeps G symmetric in the pair.
  const double wLo = eHi.area * eHi.area / (eLo.area * eLo.area + eHi.area * eHi.area), wHi = 1 - wLo;
  // Near pairs (centroids closer than about their size, e.g. elements meeting at a concave corner):
  // F(x → q) varies fast over p there (logarithmically at a shared edge), and the N points err by
  // several per cent on one link; links to light sources carry the most power, and take the grid while
  // they are within lightGridReach (farther their integrand is smooth). The unoccluded part costs no
  // ray, so these take nearPoints² more points of each element (a jittered grid), and the rays give
  // only the visible fraction.
  const int side = m_nearPoints;
  const double r2 = lengthSquared(eLo.centroid - eHi.centroid), areas = eLo.area + eHi.area;
  const bool near = r2 < 2 * areas;
  const bool grid =
      side > 0 && (near || ((isLightElement(lo) || isLightElement(hi)) && r2 < m_lightGridReach * areas));
  const double gUnocc = smooth ? midpointG(lo, hi, wLo, wHi, midpointSide(r2, areas, near, grid))
                               : (wLo * eLo.area * unoccLo + wHi * eHi.area * unoccHi) / n;
  link.unoccluded = gUnocc / p.area;
  if (gUnocc <= 0) return link;

  // Visibility of each pair; pairs without a valid ray take the mean of the others.
  if (scratch.blockedSize < segments.size() + 1) {
    scratch.blockedSize = segments.size() + 1;
    scratch.blocked.reset(new bool[scratch.blockedSize]);
  }
  bool* blocked = scratch.blocked.get();
  m_caster.occluded(std::span<const Segment>(segments), std::span<bool>(blocked, segments.size()));
  cost.rays += static_cast<long>(segments.size());
  size_t blockedCount = 0;
  for (size_t i = 0; i < segments.size(); ++i) blockedCount += blocked[i] ? 1 : 0;
  const double meanVisibility =
      segments.empty() ? 1.0 : 1.0 - static_cast<double>(blockedCount) / static_cast<double>(segments.size());
  double visLo = 0, visHi = 0;
  for (int i = 0; i < n; ++i) {
    const double v = segmentOf[i] >= 0 ? (blocked[segmentOf[i]] ? 0.0 : 1.0) : meanVisibility;
    visLo += ffLo[i] * v;
    visHi += ffHi[i] * v;
  }
  // The visible fraction of the form factor by the kernel of each ray (SolverOptions::kernelVisibility)
  double kernelFraction = -1;
  if (m_kernelVisibility && blockedCount > 0 && blockedCount < segments.size()) {
    double kSum = 0, kVis = 0;
    for (size_t i = 0; i < segments.size(); ++i) {
      const Vec3 d = segments[i].to - segments[i].from;
      const double dr2 = lengthSquared(d);
      const double k = dot(nLo, d) * -dot(nHi, d) / (dr2 * dr2);
      kSum += k;
      kVis += blocked[i] ? 0.0 : k;
    }
    if (kSum > 0) kernelFraction = kVis / kSum;
  }
  link.cls = blockedCount == 0 ? LinkClass::Unoccluded
                               : (blockedCount == segments.size() ? LinkClass::Occluded : LinkClass::Partial);
  // F with the unoccluded part G (scale: G over the N-point unoccluded estimate)
  auto setFormFactor = [&](double g, double scale) {
    link.unoccluded = g / p.area;
    link.formFactor = kernelFraction >= 0 ? g * kernelFraction / p.area
                                          : scale * (wLo * eLo.area * visLo + wHi * eHi.area * visHi) / n / p.area;
  };
  if (smooth) {  // every pair a ray, so the classes' fractions are exact: 1, 0, or the kernel's
    link.formFactor = link.cls == LinkClass::Unoccluded ? link.unoccluded
                      : link.cls == LinkClass::Occluded ? 0.0
                                                        : link.unoccluded * kernelFraction;
    return link;
  }
  setFormFactor(gUnocc, 1);
  if (!grid) return link;
  // A link the N points already put well above the refinement threshold is split whatever the grid
  // says: the grid is only worth computing for links that may stay.
  if (surelySplit && surelySplit(link)) {
    link.provisional = true;
    return link;
  }
  double fLo = 0, fHi = 0;
  for (int a = 0; a < side; ++a)
    for (int b = 0; b < side; ++b) {
      fLo += m_mesh.pointFormFactor(m_mesh.samplePoint(lo, (a + rng.uniform()) / side, (b + rng.uniform()) / side), nLo, hi);
      fHi += m_mesh.pointFormFactor(m_mesh.samplePoint(hi, (a + rng.uniform()) / side, (b + rng.uniform()) / side), nHi, lo);
    }
  const double accurate = (wLo * eLo.area * fLo + wHi * eHi.area * fHi) / (side * side);
  if (!(accurate > 0)) {
    // The grid found no point of either element in front of the other
    link.unoccluded = accurate / p.area;
    link.formFactor = 0;
    link.cls = LinkClass::Unoccluded;
    return link;
  }
  setFormFactor(accurate, accurate / gUnocc);
  return link;
}

bool Solver::surelySplits(const Link& l) const {
  // The power test of wantsRefinement against kSplitMargin × its threshold. The N-point unoccluded
  // estimate of a link that takes the grid came out at most 2.5× the grid's in the light-per-desk
  // office's sampled links (lowest ratio grid / N points 0.40, docs/results.md): with a margin of 4 the
  // full estimate decides every link it could decide otherwise. The visibility is the same rays' in both.
  constexpr double kSplitMargin = 4;
  if (straddles(l.receiver) || splitsStraddlingSource(l, kSplitMargin)) return true;
  if (l.interpolationError >= 0) return false;
  if (!(canSplit(l.receiver) || canSplit(l.source))) return false;
  const double b = m_radiosity[l.source].maxComponent();
  const double area = m_mesh.element(l.receiver).area;
  const bool fromSource = m_options.srcEps > 0 && isLightElement(l.source);
  double threshold = m_options.bfEps;
  if (fromSource) threshold = m_options.srcEps * m_sourcePower[m_mesh.element(l.source).polygon];
  const double f = l.cls == LinkClass::Partial
                       ? l.formFactor + m_options.visibilityFactor * (l.unoccluded - l.formFactor)
                       : l.formFactor;
  return b * f * area >= kSplitMargin * threshold;
}

bool Solver::wantsRefinement(const Link& l) const {
  // No link stays on an element straddling a hidden contact footprint (Mesh::markStraddling), as a
  // receiver; as a source, none or those whose hidden share matters (splitsStraddlingSource)
  if (straddles(l.receiver) || splitsStraddlingSource(l)) return true;
  const double b = m_radiosity[l.source].maxComponent();
  const double area = m_mesh.element(l.receiver).area;
  // Links from a light source against their own threshold, a fraction of the source's power (srcEps)
  const bool fromSource = m_options.srcEps > 0 && isLightElement(l.source);
  double threshold = m_options.bfEps;
  if (fromSource) threshold = m_options.srcEps * m_sourcePower[m_mesh.element(l.source).polygon];
  // The irradiance criterion: the power that interpolating the exact irradiance over p misplaces
  if (fromSource && l.interpolationError >= 0) {
    if (b * l.interpolationError * area < threshold) return false;
    return canSplit(l.receiver) || canSplit(l.source);
  }
  // BF: the power the link carries (partial links as if unoccluded, by the visibility factor)
  const double f = l.cls == LinkClass::Partial
                       ? l.formFactor + m_options.visibilityFactor * (l.unoccluded - l.formFactor)
                       : l.formFactor;
  if (b * f * area < threshold) return false;
  return canSplit(l.receiver) || canSplit(l.source);
}

void Solver::updateNodePower() {
  // Bottom-up over the tree (parents are stored before their children).
  const int nodes = m_tree->nodeCount();
  m_nodeReflected.assign(nodes, Rgb());
  m_nodeEmitted.assign(nodes, Rgb());
  m_nodeAxisPower.assign(nodes, {});
  const Scene& scene = m_mesh.scene();
  for (int n = nodes - 1; n >= 0; --n) {
    const ClusterNode& nd = m_tree->node(n);
    if (nd.isLeaf()) {
      const int poly = m_tree->polygonOf(n);
      const double a = scene.polygons[poly].area;
      const Rgb& b = m_radiosity[m_mesh.root(poly)];
      m_nodeEmitted[n] = m_emission[poly] * a;
      m_nodeReflected[n] = (b - m_emission[poly]) * a;
      m_nodeAxisPower[n] = axisWeights(scene.polygons[poly].normal, (b * a).maxComponent());
    } else {
      m_nodeReflected[n] = m_nodeReflected[nd.left] + m_nodeReflected[nd.right];
      for (int k = 0; k < 6; ++k) m_nodeAxisPower[n][k] = m_nodeAxisPower[nd.left][k] + m_nodeAxisPower[nd.right][k];
      m_nodeEmitted[n] = m_nodeEmitted[nd.left] + m_nodeEmitted[nd.right];
    }
  }
}

long Solver::openClusterPairs(std::vector<std::pair<int, int>> pending, std::vector<std::pair<int, int>>& elementPairs,
                              bool openGiven) {
  const Scene& scene = m_mesh.scene();
  const RayCaster* caster = m_estimator->rayCaster();
  PENUMBRA_CHECK(caster != nullptr, "clustering needs a link estimator with a ray caster");
  const bool byEstimate = m_options.clusterRefinement == SolverOptions::ClusterRefinement::kEstimate;
  std::vector<std::pair<int, int>> kept;  // pairs that become cluster links
  std::vector<std::pair<double, double>> keptTest;  // their test estimates (0, 0 when kept by the bound)
  std::vector<long> rays;
  // Round by round: the pairs whose bound reaches ε_BF are estimated together (in parallel, deterministic
  // per pair) and decided in order.
  for (bool first = true; !pending.empty(); first = false) {
    std::vector<std::pair<int, int>> estimateThese, next;
    auto open = [&](int a, int b) {
      // Open the larger node (a polygon is opened by the element links only).
      const ClusterNode& na = m_tree->node(a);
      const ClusterNode& nb = m_tree->node(b);
      const bool openA = !na.isLeaf() && (nb.isLeaf() || na.radius >= nb.radius);
      if (openA) {
        next.emplace_back(na.left, b);
        next.emplace_back(na.right, b);
      } else {
        next.emplace_back(a, nb.left);
        next.emplace_back(a, nb.right);
      }
    };
    // Pairs already decided (refine's reopened links): opened, not tested again
    if (first && openGiven) {
      for (const auto& [a, b] : pending) open(a, b);
      pending.swap(next);
      continue;
    }
    // The bounds of the round's pairs of nodes in parallel (each a pure function of the pair), the
    // decisions below in order
    std::vector<double> bounds(pending.size(), 1), powers(pending.size(), 0);
    tbb::parallel_for(tbb::blocked_range<size_t>(0, pending.size(), 256), [&](const tbb::blocked_range<size_t>& r) {
      for (size_t k = r.begin(); k != r.end(); ++k) {
        const auto [a, b] = pending[k];
        if (a == b || (m_tree->node(a).isLeaf() && m_tree->node(b).isLeaf())) continue;
        bounds[k] = m_tree->transferBound(a, b);
        powers[k] = clusterPowerBound(a, b);
      }
    });
    for (size_t k = 0; k < pending.size(); ++k) {
      const auto [a, b] = pending[k];
      const ClusterNode& na = m_tree->node(a);
      const ClusterNode& nb = m_tree->node(b);
      // A node's self pair: every ordered pair of its children's (a polygon does not see itself).
      if (a == b) {
        if (na.isLeaf()) continue;
        for (int x : {na.left, na.right})
          for (int y : {na.left, na.right}) next.emplace_back(x, y);
        continue;
      }
      // Two polygons: an ordinary element link between their roots, when they face each other and the
      // receiver reflects (as without clustering).
      if (na.isLeaf() && nb.isLeaf()) {
        const int i = m_tree->polygonOf(a), j = m_tree->polygonOf(b);
        if (m_reflectance[i].maxComponent() > 0 && facesTowards(scene.polygons[i], scene.polygons[j]) &&
            facesTowards(scene.polygons[j], scene.polygons[i]))
          elementPairs.emplace_back(m_mesh.root(i), m_mesh.root(j));
        continue;
      }
      // The most power the pair can carry (clusterPowerBound).
      const double bound = bounds[k];
      const double power = powers[k];
      // At the memory limit the pair stays one cluster link (it carries its transfer, only less finely).
      if (power < m_options.bfEps || m_budget.exceeded()) {
        kept.emplace_back(a, b);
        keptTest.emplace_back(std::numeric_limits<double>::quiet_NaN(), 0.0);
      } else if (byEstimate && bound < 1) {
        estimateThese.emplace_back(a, b);
      } else {
        open(a, b);
      }
    }
    // The estimate test: the power the pair carries by an estimate of its transfer with a seed of its
    // own. The pairs it keeps are those whose estimate came out low, so that estimate is biased low
    // (measured: a light-per-desk office lost 3 % of the direct light); their link's transfer is
    // estimated afresh with the pair's usual seed, independent of the decision.
    if (!estimateThese.empty()) {
      std::vector<double> t(estimateThese.size());
      std::vector<long> r(estimateThese.size(), 0);
      const uint64_t testSeed = mixSeed(m_options.seed, 0x636c746573744dULL, 0);
      std::vector<double> te(estimateThese.size());
      tbb::parallel_for(size_t(0), estimateThese.size(), [&](size_t k) {
        const auto [a, b] = estimateThese[k];
        t[k] = m_tree->transfer(m_mesh, *caster, a, b, m_options.rays, testSeed, &r[k]);
        te[k] = m_tree->transfer(m_mesh, *caster, a, b, m_options.rays, testSeed, &r[k], true);
      });
      m_stats.rays += std::accumulate(r.begin(), r.end(), 0L);
      for (size_t k = 0; k < estimateThese.size(); ++k) {
        const auto [a, b] = estimateThese[k];
        if (clusterLinkPower(a, b, t[k], te[k]) < m_options.bfEps) {
          kept.emplace_back(a, b);
          keptTest.emplace_back(t[k], te[k]);
        } else {
          open(a, b);
        }
      }
    }
    pending.swap(next);
  }
  // Transfers of the new cluster links, in parallel (deterministic per pair).
  const size_t first = m_clusterLinks.size();
  m_clusterLinks.resize(first + kept.size());
  rays.assign(kept.size(), 0);
  // In fixed blocks, each with its own pool of source samples, joined in block order (deterministic).
  constexpr size_t kBlock = 1024;
  const size_t blocks = (kept.size() + kBlock - 1) / kBlock;
  std::vector<std::vector<ClusterSample>> pools(blocks);
  tbb::parallel_for(size_t(0), blocks, [&](size_t blk) {
    std::vector<ClusterSample> sources;
    for (size_t k = blk * kBlock; k < std::min(kept.size(), (blk + 1) * kBlock); ++k) {
      ClusterLink& l = m_clusterLinks[first + k];
      l.receiver = kept[k].first;
      l.source = kept[k].second;
      l.testTransfer = static_cast<float>(keptTest[k].first);
      l.testTransferEmitted = static_cast<float>(keptTest[k].second);
      l.transfer = m_tree->transfer(m_mesh, *caster, l.receiver, l.source, m_options.rays, m_options.seed, &rays[k],
                                    false, &sources);
      l.transferEmitted =
          m_tree->transfer(m_mesh, *caster, l.receiver, l.source, m_options.rays, m_options.seed, &rays[k], true);
      l.sampleFirst = static_cast<uint32_t>(pools[blk].size());  // within the block, made absolute below
      l.sampleCount = static_cast<uint32_t>(sources.size());
      pools[blk].insert(pools[blk].end(), sources.begin(), sources.end());
      const Vec3 d = m_tree->node(l.source).centre - m_tree->node(l.receiver).centre;
      l.direction = lengthSquared(d) > 0 ? normalize(d) : Vec3{};
    }
  });
  for (size_t blk = 0; blk < blocks; ++blk) {
    const size_t base = m_clusterSamples.size();
    PENUMBRA_CHECK(base + pools[blk].size() < std::numeric_limits<uint32_t>::max(), "too many cluster samples");
    for (size_t k = blk * kBlock; k < std::min(kept.size(), (blk + 1) * kBlock); ++k)
      m_clusterLinks[first + k].sampleFirst += static_cast<uint32_t>(base);
    m_clusterSamples.insert(m_clusterSamples.end(), pools[blk].begin(), pools[blk].end());
    std::vector<ClusterSample>().swap(pools[blk]);
  }
  m_stats.rays += std::accumulate(rays.begin(), rays.end(), 0L);
  return static_cast<long>(kept.size());
}

double Solver::clusterLinkPower(int receiver, int source, double transfer, double transferEmitted) const {
  return (m_nodeReflected[source] * transfer + m_nodeEmitted[source] * transferEmitted).maxComponent() *
         m_tree->node(receiver).area;
}

bool Solver::clusterLinkStays(const ClusterLink& l) const {
  if (clusterPowerBound(l.receiver, l.source) < m_options.bfEps) return true;
  // By the estimate, with hysteresis: a link reopens once it carries kClusterReopen × ε_BF. At ε_BF itself
  // the noise of the estimates and the slow growth of the reflected light reopened a few links in every
  // iteration (the 1 074-polygon office with a light per desk refined until iteration 10 instead of 5).
  constexpr double kClusterReopen = 2;
  return m_options.clusterRefinement == SolverOptions::ClusterRefinement::kEstimate &&
         m_tree->transferBound(l.receiver, l.source) < 1 && !std::isnan(l.testTransfer) &&
         clusterLinkPower(l.receiver, l.source, l.testTransfer, l.testTransferEmitted) < kClusterReopen * m_options.bfEps;
}

double Solver::clusterPowerBound(int receiver, int source) const {
  const double phi = (m_nodeReflected[source] + m_nodeEmitted[source]).maxComponent();
  if (m_options.clusterBound == SolverOptions::ClusterBound::kSphere) return phi * m_tree->transferBound(receiver, source);
  return m_tree->orientedPowerBound(receiver, source, phi, m_nodeAxisPower[source]);
}

Rgb Solver::clusterIrradiance(int polygon, bool reflectedOnly) const {
  if (m_clusterH.empty()) return Rgb();
  return reflectedOnly ? m_clusterH[polygon] : m_clusterH[polygon] + m_clusterHd[polygon];
}

void Solver::initialLinks() {
  const Scene& scene = m_mesh.scene();
  const int n = m_mesh.rootCount();
  std::vector<std::pair<int, int>> pairs;
  if (m_options.clustering) {
    // One self-link of the root cluster, opened where the sources' power demands.
    if (!m_tree) m_tree = std::make_unique<ClusterTree>(scene);
    m_clusterLinks.clear();
    m_clusterSamples.clear();
    m_clusterH.assign(n, Rgb());
    m_clusterHd.assign(n, Rgb());
    updateNodePower();
    openClusterPairs({{m_tree->root(), m_tree->root()}}, pairs);
  } else {
    // Candidate pairs of roots that face each other; receivers that reflect nothing gather nothing.
    for (int i = 0; i < n; ++i) {
      if (m_reflectance[i].maxComponent() == 0) continue;
      for (int j = 0; j < n; ++j) {
        if (i == j) continue;
        if (facesTowards(scene.polygons[i], scene.polygons[j]) && facesTowards(scene.polygons[j], scene.polygons[i]))
          pairs.emplace_back(m_mesh.root(i), m_mesh.root(j));
      }
    }
  }
  // The initial links cannot be left out (each pair carries its light), so a memory limit cannot stop
  // them: say so before, when they alone would pass it.
  if (m_budget.enabled()) {
    const double need = static_cast<double>(pairs.size()) * static_cast<double>(sizeof(Link) + 2 * sizeof(long));
    if (static_cast<double>(residentBytes()) + need > static_cast<double>(m_budget.limit()))
      logWarning("the initial linking of " + std::to_string(pairs.size()) + " pairs of polygons needs about " +
                 std::to_string(static_cast<long>(need / (1024 * 1024))) +
                 " MiB, which passes the memory limit; it cannot stop part way (every pair carries light). " +
                 (m_options.clustering ? std::string() : std::string("--clustering on links far fewer pairs")));
  }
  std::vector<Link> links(pairs.size());
  std::vector<long> rays(pairs.size(), 0), evaluations(pairs.size(), 0);
  {
    Progress progress("linking: pairs of polygons", static_cast<long>(pairs.size()), m_options.progress);
    tbb::parallel_for(tbb::blocked_range<size_t>(0, pairs.size()), [&](const tbb::blocked_range<size_t>& r) {
      for (size_t k = r.begin(); k != r.end(); ++k)
        links[k] = estimate(pairs[k].first, pairs[k].second, &rays[k], &evaluations[k]);
      if (m_options.progress) progress.advance(static_cast<long>(r.size()));
    });
  }
  // Kept in place (no second array of them at the peak): the pairs that see each other, in order.
  std::vector<std::pair<int, int>>().swap(pairs);
  links.erase(std::remove_if(links.begin(), links.end(), [](const Link& l) { return !(l.unoccluded > 0); }), links.end());
  m_links = std::move(links);
  m_stats.rays += std::accumulate(rays.begin(), rays.end(), 0L);
  m_stats.sourceEvaluations += std::accumulate(evaluations.begin(), evaluations.end(), 0L);
}

long Solver::refine() {
  // The links that stay are compacted in place in m_links (a second array of them would double the
  // peak memory); the new ones are appended after the first pass.
  std::vector<Link> added;
  std::vector<std::pair<int, int>> work;
  long newLinks = 0;

  // Splits link l by subdividing the larger of its two elements that may be split; children inherit the
  // parent's radiosity so the criterion can be evaluated on the new links in this same pass.
  auto split = [&](const Link& l, std::vector<std::pair<int, int>>& out) {
    const bool canR = canSplit(l.receiver), canS = canSplit(l.source);
    const bool straddleR = straddles(l.receiver), straddleS = splitsStraddlingSource(l);
    const bool splitReceiver =
        straddleR || (!straddleS && canR && (!canS || m_mesh.element(l.receiver).area >= m_mesh.element(l.source).area));
    const int e = splitReceiver ? l.receiver : l.source;
    const bool fresh = m_mesh.element(e).isLeaf();
    const int first = m_mesh.subdivide(e);
    const int count = m_mesh.element(e).childCount;
    if (fresh) {
      m_radiosity.resize(m_mesh.elementCount());
      m_gathered.resize(m_mesh.elementCount());
      for (int c = first; c < first + count; ++c) m_radiosity[c] = m_radiosity[e];
    }
    for (int c = first; c < first + count; ++c) out.emplace_back(splitReceiver ? c : l.receiver, splitReceiver ? l.source : c);
  };

  // At the memory limit (checked now and every 1024 splits) links stay as they are: no new elements.
  m_budget.check();
  // The refinement test of each link in parallel: a pure function of the link, the radiosities and the
  // elements' areas, which splitting (children inherit their parent's B) does not change; the splits in order
  const auto tests = [this](const std::vector<Link>& links) {
    std::vector<uint8_t> wants(links.size(), 0);
    tbb::parallel_for(tbb::blocked_range<size_t>(0, links.size(), 1024), [&](const tbb::blocked_range<size_t>& r) {
      for (size_t k = r.begin(); k != r.end(); ++k) wants[k] = wantsRefinement(links[k]) ? 1 : 0;
    });
    return wants;
  };
  std::vector<uint8_t> wants = tests(m_links);
  size_t keep = 0;
  for (size_t k = 0; k < m_links.size(); ++k) {
    const Link& l = m_links[k];
    if (wants[k] && !m_budget.exceeded()) split(l, work);
    else m_links[keep++] = l;
  }
  std::vector<uint8_t>().swap(wants);
  m_links.resize(keep);
  // Cluster links whose bound now reaches ε_BF (the receivers' reflected light has grown) are opened;
  // the element pairs they reach are estimated and decided with the rest of this generation.
  if (m_tree) {
    updateNodePower();
    std::vector<std::pair<int, int>> reopen, retest;
    // Each link's test in parallel (a pure function of the link and the node powers), the lists in order
    std::vector<uint8_t> stays(m_clusterLinks.size(), 0);
    tbb::parallel_for(tbb::blocked_range<size_t>(0, m_clusterLinks.size(), 1024), [&](const tbb::blocked_range<size_t>& r) {
      for (size_t k = r.begin(); k != r.end(); ++k) stays[k] = clusterLinkStays(m_clusterLinks[k]) ? 1 : 0;
    });
    // The links that stay compacted in place, in order (a second array of them was the peak of the
    // 2 656-polygon office's run: docs/results.md, "Session 16")
    size_t kept = 0;
    for (size_t k = 0; k < m_clusterLinks.size(); ++k) {
      const ClusterLink l = m_clusterLinks[k];
      if (m_budget.hasExceeded() || stays[k]) m_clusterLinks[kept++] = l;
      // A link the bound kept that the estimate test has not judged yet: tested now (it may stay)
      else if (std::isnan(l.testTransfer) && m_options.clusterRefinement == SolverOptions::ClusterRefinement::kEstimate)
        retest.emplace_back(l.receiver, l.source);
      else reopen.emplace_back(l.receiver, l.source);
    }
    m_clusterLinks.resize(kept);
    std::vector<uint8_t>().swap(stays);
    {  // the pool keeps the samples of the links that stayed only
      std::vector<ClusterSample> pool;
      pool.reserve(m_clusterSamples.size());
      for (ClusterLink& l : m_clusterLinks) {
        const auto from = m_clusterSamples.begin() + l.sampleFirst;
        l.sampleFirst = static_cast<uint32_t>(pool.size());
        pool.insert(pool.end(), from, from + l.sampleCount);
      }
      m_clusterSamples.swap(pool);
    }
    const auto middle = static_cast<std::ptrdiff_t>(m_clusterLinks.size());
    if (!reopen.empty()) newLinks += openClusterPairs(std::move(reopen), work, true);
    if (!retest.empty()) newLinks += openClusterPairs(std::move(retest), work, false);
    // The links that stayed keep the order of the last sort; the new ones (appended) are sorted and
    // merged in, as the element links below (the pairs are unique: the full sort's order).
    const auto byReceiver = [](const ClusterLink& a, const ClusterLink& b) {
      return a.receiver != b.receiver ? a.receiver < b.receiver : a.source < b.source;
    };
    std::sort(m_clusterLinks.begin() + middle, m_clusterLinks.end(), byReceiver);
    if (std::is_sorted(m_clusterLinks.begin(), m_clusterLinks.begin() + middle, byReceiver))
      std::inplace_merge(m_clusterLinks.begin(), m_clusterLinks.begin() + middle, m_clusterLinks.end(), byReceiver);
    else
      std::sort(m_clusterLinks.begin(), m_clusterLinks.end(), byReceiver);
  }
  // Breadth-first: estimate a whole generation in parallel, then decide serially in a fixed order, so the
  // result does not depend on the number of threads.
  // At the memory limit the generation under way is still estimated (its parents' links are gone, so
  // its links carry their transfer) and kept whole: no link of it is split.
  for (int generation = 1; !work.empty(); ++generation) {
    m_budget.check();
    std::vector<Link> estimates(work.size());
    // The cost per thread, summed after (integers: the same sums in any order; no array per link)
    tbb::enumerable_thread_specific<LinkCost> costs;
    {
      Progress progress(m_progressLabel + "refine, generation " + std::to_string(generation),
                        static_cast<long>(work.size()));
      // Links that will surely be split may stop at a provisional estimate (estimateOrSplit)
      const std::function<bool(const Link&)> surely = [this](const Link& l) { return surelySplits(l); };
      tbb::parallel_for(tbb::blocked_range<size_t>(0, work.size()), [&](const tbb::blocked_range<size_t>& r) {
        LinkCost& cost = costs.local();
        for (size_t k = r.begin(); k != r.end(); ++k)
          estimates[k] = m_estimator->estimateOrSplit(work[k].first, work[k].second, surely, cost);
        if (m_options.progress) progress.advance(static_cast<long>(r.size()));
      });
    }
    for (const LinkCost& c : costs) {
      m_stats.rays += c.rays;
      m_stats.sourceEvaluations += c.sourceEvaluations;
    }
    std::vector<std::pair<int, int>> next;
    wants = tests(estimates);
    for (size_t k = 0; k < estimates.size(); ++k) {
      Link& l = estimates[k];
      if (l.unoccluded <= 0) continue;  // the two elements do not see each other at all
      if (wants[k] && !m_budget.exceeded()) {
        split(l, next);
      } else {
        // A provisional estimate that stays after all (the memory limit): the full one
        if (l.provisional) l = estimate(l.receiver, l.source, &m_stats.rays, &m_stats.sourceEvaluations);
        added.push_back(l);
        ++newLinks;
      }
    }
    work.swap(next);
  }
  // Group links by receiver (gather order), deterministically. The links that stayed are still in
  // the order of the last sort (compacted in place), so only the new ones are sorted and then merged:
  // O(n) instead of O(n log n) over all links (the keys are unique, so the order is the full sort's).
  const auto byReceiver = [](const Link& a, const Link& b) {
    return a.receiver != b.receiver ? a.receiver < b.receiver : a.source < b.source;
  };
  std::sort(added.begin(), added.end(), byReceiver);
  const bool sorted = std::is_sorted(m_links.begin(), m_links.end(), byReceiver);
  if (sorted && m_links.capacity() < m_links.size() + added.size()) {
    // The array must grow, so old and new are resident at once anyway: merge straight into the new one
    // (std::merge keeps the first range's element first, as inplace_merge; the keys are unique) instead
    // of appending and merging in place, whose temporary buffer (the smaller range) stacked on both
    std::vector<Link> merged;
    // Half as much again reserved: pages not yet written are not resident, so the room costs nothing
    // until used, and a later refinement that adds fewer links merges in place instead of growing again
    // (the 2 656-polygon office's iteration 3 added 10 % to its links: a second array at its peak)
    const size_t need = m_links.size() + added.size();
    merged.reserve(need + need / 2);
    std::merge(m_links.begin(), m_links.end(), added.begin(), added.end(), std::back_inserter(merged), byReceiver);
    std::vector<Link>().swap(m_links);
    std::vector<Link>().swap(added);
    m_links.swap(merged);
  } else {
    const auto middle = static_cast<std::ptrdiff_t>(m_links.size());
    m_links.insert(m_links.end(), added.begin(), added.end());
    std::vector<Link>().swap(added);
    if (sorted) std::inplace_merge(m_links.begin(), m_links.begin() + middle, m_links.end(), byReceiver);
    else std::sort(m_links.begin(), m_links.end(), byReceiver);
  }
  releaseFreeMemory();
  return newLinks;
}

void Solver::updateVertexDirect() {
  // Exact direct irradiance at the vertices of the leaves of reflecting polygons that have none yet.
  Timer timer;
  const Scene& scene = m_mesh.scene();
  m_vertexDirect.resize(m_mesh.vertexCount());
  m_vertexDone.resize(m_mesh.vertexCount(), 0);
  m_leafDirect.assign(m_mesh.elementCount(), Rgb());
  std::vector<std::pair<int, int>> pending;  // (vertex, polygon)
  const bool all = m_options.directVertices == SolverOptions::DirectVertices::kAll;
  const std::vector<uint8_t>& marked = m_options.markedVertices;
  std::vector<uint8_t> linked;  // per element: receives a link from a light source
  if (!all) {
    linked.assign(m_mesh.elementCount(), 0);
    for (const Link& l : m_links)
      if (isLightElement(l.source)) linked[l.receiver] = 1;
  }
  for (int e = 0; e < m_mesh.elementCount(); ++e) {
    const Element& el = m_mesh.element(e);
    if (!el.isLeaf() || m_isLight[el.polygon] || m_reflectance[el.polygon].maxComponent() == 0) continue;
    for (int k = 0; k < el.cornerCount; ++k)
      if (!m_vertexDone[el.corners[k]] &&
          (all || linked[e] || (el.corners[k] < static_cast<int>(marked.size()) && marked[el.corners[k]]))) {
        m_vertexDone[el.corners[k]] = 1;
        pending.emplace_back(el.corners[k], el.polygon);
      }
  }
  Progress progress(m_progressLabel + "exact direct light at vertices", static_cast<long>(pending.size()));
  tbb::parallel_for(size_t(0), pending.size(), [&](size_t i) {
    const auto [v, poly] = pending[i];
    Rgb e;
    for (int light : scene.lights)
      e += m_emission[light] *
           m_estimator->pointVisibility()->evaluate(m_mesh.directProbe(v, poly), scene.polygons[poly].normal, poly, light,
                                                    mixSeed(m_options.seed, static_cast<uint64_t>(v), 0x7665727465ULL))
               .formFactor;
    m_vertexDirect[v] = e;
    if (m_options.progress) progress.advance();
  });
  progress.finish();
  m_stats.sourceEvaluations += static_cast<long>(pending.size() * scene.lights.size());
  // Leaves take the mean of their corners (the paper: "these values are then averaged").
  if (!m_options.vertexMeanLeaves) {
    m_stats.directSeconds += timer.seconds();
    return;
  }
  for (int e = 0; e < m_mesh.elementCount(); ++e) {
    const Element& el = m_mesh.element(e);
    if (!el.isLeaf() || el.cornerCount == 0 || m_isLight[el.polygon]) continue;
    Rgb sum;
    for (int k = 0; k < el.cornerCount; ++k) sum += m_vertexDirect[el.corners[k]];
    m_leafDirect[e] = sum / el.cornerCount;
  }
  m_stats.directSeconds += timer.seconds();
}

void Solver::updateSourceWeights() {
  // Per link whose source q has children of differing radiosity: a frontier of q's subtree (breadth
  // first, as deep as sourceFrontier nodes allow; its leaves when they are few enough) and weights
  // A_n F(x → p), the unoccluded point form factor at a grid of points x of each node to the receiver.
  // Normalised, so a uniform B over q gathers exactly B_q: the weights only redistribute q's power among
  // its parts. Links whose error bound A_p F_pq max_c |B_c − B_q| is below sourceFrontierEps · ε_BF keep
  // the plain mean; weights are kept with the link while its frontier is unchanged.
  if (m_options.sourceFrontier <= 0) return;
  const size_t nl = m_links.size();
  const Scene& scene = m_mesh.scene();
  // In fixed blocks of links, each with a pool of its own (no allocation per link), joined in block
  // order: the same pool whatever the threads.
  constexpr size_t kBlock = 4096;
  const size_t blocks = (nl + kBlock - 1) / kBlock;
  struct Pool {
    std::vector<size_t> start{0};  ///< per frontier of the block
    std::vector<int> nodes;
    std::vector<float> weights;
  };
  std::vector<Pool> pools(blocks);
  std::vector<int> local(nl, -1);  // per link: its frontier within its block's pool, or -1 (the plain mean)
  tbb::parallel_for(size_t(0), blocks, [&](size_t blk) {
    Pool& pool = pools[blk];
    std::vector<int> front, next;
    std::vector<double> w;
    for (size_t k = blk * kBlock; k < std::min(nl, (blk + 1) * kBlock); ++k) {
      const Link& l = m_links[k];
      const Element& q = m_mesh.element(l.source);
      if (q.isLeaf()) continue;
      double variation = 0;
      for (int c = q.firstChild; c < q.firstChild + q.childCount; ++c)
        for (double d : {m_radiosity[c].r - m_radiosity[l.source].r, m_radiosity[c].g - m_radiosity[l.source].g,
                         m_radiosity[c].b - m_radiosity[l.source].b})
          variation = std::max(variation, std::fabs(d));
      if (variation * l.formFactor * m_mesh.element(l.receiver).area < m_options.sourceFrontierEps * m_options.bfEps)
        continue;
      front.assign(1, l.source);
      for (;;) {
        next.clear();
        bool deeper = false;
        for (int e : front) {
          const Element& el = m_mesh.element(e);
          if (el.isLeaf()) next.push_back(e);
          else {
            deeper = true;
            for (int c = el.firstChild; c < el.firstChild + el.childCount; ++c) next.push_back(c);
          }
        }
        if (!deeper || static_cast<int>(next.size()) > m_options.sourceFrontier) break;
        front.swap(next);
      }
      if (front.size() <= 1) continue;
      const size_t at = pool.nodes.size();
      // Unchanged: keep its weights
      if (l.frontier >= 0) {
        const size_t f0 = m_frontierStart[l.frontier], f1 = m_frontierStart[l.frontier + 1];
        if (f1 - f0 == front.size() && std::equal(front.begin(), front.end(), m_frontierNodes.begin() + f0)) {
          pool.nodes.insert(pool.nodes.end(), front.begin(), front.end());
          pool.weights.insert(pool.weights.end(), m_frontierWeights.begin() + f0, m_frontierWeights.begin() + f1);
          local[k] = static_cast<int>(pool.start.size()) - 1;
          pool.start.push_back(pool.nodes.size());
          continue;
        }
      }
      // A side × side grid of midpoints per node, about sourceFrontier points per link in all.
      const int side = std::max(1, static_cast<int>(std::sqrt(static_cast<double>(m_options.sourceFrontier) / front.size())));
      const Vec3& nq = scene.polygons[q.polygon].normal;
      w.resize(front.size());
      double sum = 0;
      for (size_t i = 0; i < front.size(); ++i) {
        double f = 0;
        for (int a = 0; a < side; ++a)
          for (int b = 0; b < side; ++b)
            f += m_mesh.pointFormFactor(m_mesh.samplePoint(front[i], (a + 0.5) / side, (b + 0.5) / side), nq, l.receiver);
        w[i] = m_mesh.element(front[i]).area * f;
        sum += w[i];
      }
      if (!(sum > 0)) continue;  // no point sees the receiver: the plain mean
      for (double& x : w) x /= sum;
      pool.nodes.insert(pool.nodes.end(), front.begin(), front.end());
      for (double x : w) pool.weights.push_back(static_cast<float>(x));
      local[k] = static_cast<int>(pool.start.size()) - 1;
      pool.start.push_back(at + front.size());
    }
  });
  // The old pool (frontiers no longer used included) goes first, then the new one is joined block by
  // block, each block freed once copied: about one pool's memory at a time beside the blocks'
  std::vector<size_t>().swap(m_frontierStart);
  std::vector<int>().swap(m_frontierNodes);
  std::vector<float>().swap(m_frontierWeights);
  std::vector<size_t> start{0};
  std::vector<int> nodes;
  std::vector<float> weights;
  size_t frontiers = 0, entries = 0;
  for (const Pool& pool : pools) {
    frontiers += pool.start.size() - 1;
    entries += pool.nodes.size();
  }
  start.reserve(frontiers + 1);
  nodes.reserve(entries);
  weights.reserve(entries);
  for (size_t blk = 0; blk < blocks; ++blk) {
    const int base = static_cast<int>(start.size()) - 1;
    const size_t offset = nodes.size();
    for (size_t k = blk * kBlock; k < std::min(nl, (blk + 1) * kBlock); ++k)
      m_links[k].frontier = local[k] >= 0 ? base + local[k] : -1;
    Pool& pool = pools[blk];
    for (size_t i = 1; i < pool.start.size(); ++i) start.push_back(offset + pool.start[i]);
    nodes.insert(nodes.end(), pool.nodes.begin(), pool.nodes.end());
    weights.insert(weights.end(), pool.weights.begin(), pool.weights.end());
    pool = Pool();
  }
  m_frontierStart.swap(start);
  m_frontierNodes.swap(nodes);
  m_frontierWeights.swap(weights);
  releaseFreeMemory();
}

Rgb Solver::gatheredRadiosity(size_t k) const {
  const Link& l = m_links[k];
  if (l.frontier < 0) return m_radiosity[l.source];
  Rgb b;
  for (size_t i = m_frontierStart[l.frontier]; i < m_frontierStart[l.frontier + 1]; ++i)
    b += m_radiosity[m_frontierNodes[i]] * m_frontierWeights[i];
  return b;
}

IterationRecord Solver::solve() {
  IterationRecord rec;
  const int count = m_mesh.elementCount();
  m_radiosity.resize(count);
  m_gathered.resize(count);
  m_leafDirect.resize(count);
  if (directMode()) updateVertexDirect();
  updateSourceWeights();
  // Receiver ranges of the (sorted) link list.
  std::vector<size_t> begin(count + 1, 0);
  for (const Link& l : m_links) ++begin[l.receiver + 1];
  for (int e = 0; e < count; ++e) begin[e + 1] += begin[e];

  // With direct irradiance at the vertices the sources' emission is kept apart from the reflected light:
  // either skipped (leaves take the mean of their corners) or pushed separately, so that the display can
  // replace it by the exact vertex values.
  const bool separateDirect = directMode();
  const bool pushDirect = !(separateDirect && m_options.vertexMeanLeaves);
  m_gatheredDirect.assign(count, Rgb());
  std::vector<Rgb> previous;
  Progress progress(m_progressLabel + "gather and push/pull, sweeps", 0);
  for (int sweep = 0; sweep < m_options.maxSweeps; ++sweep) {
    if (m_options.progress) progress.update(sweep);
    // Gather: H_p = Σ_links F_pq B_q with the radiosities of the previous sweep (Jacobi).
    tbb::parallel_for(0, count, [&](int e) {
      Rgb h, hd;
      for (size_t k = begin[e]; k < begin[e + 1]; ++k) {
        const int src = m_links[k].source;
        Rgb b = gatheredRadiosity(k);
        if (separateDirect && isLightElement(src)) {
          const Rgb& emitted = m_emission[m_mesh.element(src).polygon];
          b -= emitted;
          hd += emitted * m_links[k].formFactor;
        }
        h += b * m_links[k].formFactor;
      }
      m_gathered[e] = h;
      m_gatheredDirect[e] = hd;
    });
    // Cluster links: each receiver node gathers transfer × Φ_source (reflected and emitted apart), and
    // the irradiance is pushed down the tree: every polygon's root receives the sum over its ancestors.
    if (m_tree) {
      updateNodePower();
      const int nodes = m_tree->nodeCount();
      std::vector<Rgb> h(nodes), hd(nodes);
      std::vector<Vec3> dir(nodes);
      std::vector<double> weight(nodes, 0);
      auto gatherLink = [&](const ClusterLink& l) {
        // The reflected light by the source polygons' own radiosities (ClusterSample), the emitted by
        // the emitters' power (transferEmitted)
        Rgb reflected;
        for (uint32_t s = l.sampleFirst; s < l.sampleFirst + l.sampleCount; ++s) {
          const ClusterSample& cs = m_clusterSamples[s];
          reflected += (m_radiosity[m_mesh.root(cs.polygon)] - m_emission[cs.polygon]) * static_cast<double>(cs.weight);
        }
        h[l.receiver] += reflected;
        hd[l.receiver] += m_nodeEmitted[l.source] * l.transferEmitted;
        const Rgb phi = reflected + m_nodeEmitted[l.source] * l.transferEmitted;
        const double w = phi.r + phi.g + phi.b;
        dir[l.receiver] += l.direction * w;
        weight[l.receiver] += w;
      };
      // In parallel over the receivers (the links are sorted by receiver after every refinement): each
      // receiver's sums in the links' order, as serially
      const auto byReceiver = [](const ClusterLink& a, const ClusterLink& b) { return a.receiver < b.receiver; };
      if (std::is_sorted(m_clusterLinks.begin(), m_clusterLinks.end(), byReceiver)) {
        std::vector<size_t> groups;  // first link of each receiver, then the end
        for (size_t k = 0; k < m_clusterLinks.size(); ++k)
          if (k == 0 || m_clusterLinks[k].receiver != m_clusterLinks[k - 1].receiver) groups.push_back(k);
        groups.push_back(m_clusterLinks.size());
        tbb::parallel_for(size_t(0), groups.size() - 1, [&](size_t g) {
          for (size_t k = groups[g]; k < groups[g + 1]; ++k) gatherLink(m_clusterLinks[k]);
        });
      } else {
        for (const ClusterLink& l : m_clusterLinks) gatherLink(l);
      }
      // Per receiving node: its anisotropy a, mean direction ω and the normaliser Σ_j A_j c_j of the
      // shares c_j = (1 − a)/4 + a cos⁺(n_j · ω), so that Σ_j A_j E_j is the power the node received.
      const Scene& sc = m_mesh.scene();
      const std::vector<int>& order = m_tree->polygons();
      std::vector<double> aniso(nodes, 0), norm(nodes, 0);
      auto share = [&](int nd, int poly) {
        const double c = std::max(0.0, dot(sc.polygons[poly].normal, dir[nd]));
        return (1 - aniso[nd]) * 0.25 + aniso[nd] * c;
      };
      tbb::parallel_for(0, nodes, [&](int nd) {
        if (!(weight[nd] > 0)) return;
        const ClusterNode& node = m_tree->node(nd);
        const double len = length(dir[nd]);
        if (m_options.clusterOrientation && len > 0) {
          aniso[nd] = std::min(1.0, len / weight[nd]);
          dir[nd] = dir[nd] / len;
        }
        double sum = 0;
        for (int k = node.first; k < node.first + node.count; ++k) sum += sc.polygons[order[k]].area * share(nd, order[k]);
        if (!(sum > 0)) {  // every polygon faces away from the mean direction: spread it evenly
          aniso[nd] = 0;
          sum = 0.25 * node.area;
        }
        norm[nd] = node.area / sum;
      });
      // Each polygon: the sum over the nodes above it of their irradiance times its share.
      tbb::parallel_for(0, m_mesh.rootCount(), [&](int poly) {
        Rgb e, ed;
        for (int nd = m_tree->leafOf(poly); nd >= 0; nd = m_tree->node(nd).parent) {
          if (!(weight[nd] > 0) && h[nd].maxComponent() == 0 && hd[nd].maxComponent() == 0) continue;
          const double g = norm[nd] > 0 ? share(nd, poly) * norm[nd] : 1.0;
          e += h[nd] * g;
          ed += hd[nd] * g;
        }
        m_clusterH[poly] = e;
        m_clusterHd[poly] = ed;
      });
    }
    // Push/pull: irradiance down to the leaves, B = E + ρ H there, area-weighted means back up.
    previous = m_radiosity;
    auto pushPull = [&](auto&& self, int e, const Rgb& down, const Rgb& downDirect) -> Rgb {
      const Element& el = m_mesh.element(e);
      const Rgb h = down + m_gathered[e];
      const Rgb hd = downDirect + m_gatheredDirect[e];
      Rgb b;
      if (el.isLeaf()) {
        if (separateDirect && pushDirect) m_leafDirect[e] = hd;
        b = m_emission[el.polygon] + m_reflectance[el.polygon] * (h + m_leafDirect[e]);
      } else {
        for (int c = el.firstChild; c < el.firstChild + el.childCount; ++c)
          b += self(self, c, h, hd) * (m_mesh.element(c).area / el.area);
      }
      m_radiosity[e] = b;
      return b;
    };
    tbb::parallel_for(0, m_mesh.rootCount(), [&](int r) {
      // What the polygon receives over cluster links comes down from above its root.
      const Rgb reflected = clusterIrradiance(r, true), emitted = clusterIrradiance(r, false) - reflected;
      pushPull(pushPull, m_mesh.root(r), separateDirect ? reflected : reflected + emitted, separateDirect ? emitted : Rgb());
    });
    // Convergence of the solve: max |ΔB| over the leaves against τ · max B, with B the reflected
    // radiosity B − E (the emitters' own Ke would otherwise make τ meaningless for the light that matters).
    double maxDelta = 0, maxB = 0;
    for (int e = 0; e < count; ++e) {
      if (!m_mesh.element(e).isLeaf()) continue;
      const Rgb d = m_radiosity[e] - previous[e];
      maxDelta = std::max({maxDelta, std::fabs(d.r), std::fabs(d.g), std::fabs(d.b)});
      maxB = std::max(maxB, (m_radiosity[e] - m_emission[m_mesh.element(e).polygon]).maxComponent());
    }
    rec.sweeps = sweep + 1;
    rec.maxDeltaB = maxDelta;
    if (maxDelta <= m_options.tolerance * maxB) break;
  }
  return rec;
}

void Solver::run(const std::function<void(const IterationRecord&)>& onIteration) {
  Timer total;
  double callbackSeconds = 0;  // time spent in onIteration, excluded from the solver's figures
  m_stats = {};
  m_vertexRadiosityValid = false;
  m_frontierStart.assign(1, 0);
  m_frontierNodes.clear();
  m_frontierWeights.clear();
  m_stats.memoryLimitBytes = m_options.memoryLimitBytes > 0 ? m_options.memoryLimitBytes : memoryLimitBytes();
  m_budget = MemoryBudget(m_stats.memoryLimitBytes);
  // Before the first refinement only the emitters have radiosity.
  m_radiosity.assign(m_mesh.elementCount(), Rgb());
  m_gathered.assign(m_mesh.elementCount(), Rgb());
  for (int r = 0; r < m_mesh.rootCount(); ++r) m_radiosity[m_mesh.root(r)] = m_emission[m_mesh.element(m_mesh.root(r)).polygon];
  // No light source: the solution is zero everywhere; linking every pair would only cost time.
  if (std::none_of(m_isLight.begin(), m_isLight.end(), [](auto l) { return bool(l); })) {
    m_stats.converged = true;
    m_stats.totalSeconds = total.seconds();
    m_invariants = checkInvariants();
    return;
  }

  Timer phase;
  initialLinks();
  m_stats.linkSeconds = phase.seconds();
  long initial = static_cast<long>(m_links.size() + m_clusterLinks.size());

  for (int it = 1; it <= m_options.maxIterations; ++it) {
    const long raysBefore = m_stats.rays;
    m_progressLabel = "iteration " + std::to_string(it) + ": ";
    phase.reset();
    long created = refine() + (it == 1 ? initial : 0);
    const double refineSeconds = phase.seconds();
    phase.reset();
    IterationRecord rec = solve();
    rec.solveSeconds = phase.seconds();
    rec.refineSeconds = refineSeconds;
    rec.iteration = it;
    rec.links = static_cast<long>(m_links.size());
    rec.leaves = m_mesh.leafCount();
    rec.newLinks = created;
    rec.clusterLinks = static_cast<long>(m_clusterLinks.size());
    rec.rays = m_stats.rays - raysBefore;
    rec.seconds = total.seconds() - callbackSeconds;
    m_stats.refineSeconds += rec.refineSeconds;
    m_stats.solveSeconds += rec.solveSeconds;
    m_stats.iterations.push_back(rec);
    if (m_options.progress)
      logInfo("iteration " + std::to_string(it) + ": " + std::to_string(rec.leaves) + " leaves, " +
              std::to_string(rec.links) + " links (" + std::to_string(rec.newLinks) + " new" +
              (m_tree ? ", " + std::to_string(rec.clusterLinks) + " between clusters" : std::string()) + "), " +
              std::to_string(rec.sweeps) + " sweeps, " + std::to_string(rec.seconds).substr(0, 6) + " s");
    if (onIteration) {
      Timer callback;
      onIteration(rec);
      callbackSeconds += callback.seconds();
    }
    // Over the memory limit: this iteration's solve has run on the links made; refine no further.
    if (m_budget.hasExceeded()) {
      m_stats.memoryLimited = true;
      m_stats.memoryLimitedIteration = it;
      m_stats.residentAtLimitMiB = static_cast<double>(m_budget.residentAtStop()) / (1024.0 * 1024.0);
      auto size = [](uint64_t bytes) {
        char t[64];
        if (bytes >= (uint64_t(1) << 30)) std::snprintf(t, sizeof t, "%.2f GiB", static_cast<double>(bytes) / (1 << 30));
        else if (bytes >= (uint64_t(1) << 20)) std::snprintf(t, sizeof t, "%.0f MiB", static_cast<double>(bytes) / (1 << 20));
        else std::snprintf(t, sizeof t, "%llu bytes", static_cast<unsigned long long>(bytes));
        return std::string(t);
      };
      char text[400];
      std::snprintf(text, sizeof text,
                    "memory limit %s reached (resident %s) in iteration %d: refinement stopped, the solution is "
                    "that of the %ld links and %ld leaves made so far (coarser than --bf-eps asks)",
                    size(m_budget.limit()).c_str(), size(m_budget.residentAtStop()).c_str(), it, rec.links, rec.leaves);
      logWarning(text);
      break;
    }
    if (created == 0) {
      m_stats.converged = true;
      break;
    }
  }
  m_stats.totalSeconds = total.seconds() - callbackSeconds;
  // The physical invariants are code: say so when a solution breaks them (stats.json has the details)
  Timer invariants;
  m_invariants = checkInvariants();
  m_stats.invariantSeconds = invariants.seconds();
  for (const std::string& v : m_invariants.violations) logWarning("solution invariant violated: " + v);
}

std::vector<Rgb> Solver::vertexGather(bool reflectorsOnly) const {
  // Per leaf e and each vertex x on its boundary: ρ Σ_links F_k(x) b_k over the links of e and its
  // ancestors (F_k(x) the point form factor F(x → q) for unoccluded links, the link's own F for partial
  // ones; b_k what the link gathers, without the sources' emission when reflectorsOnly); per vertex the
  // area-weighted mean over its leaves. x is
  // taken a quarter of the way from the vertex to the leaf's centroid: a vertex on a concave corner then
  // sees the polygon across the corner rather than lying in its plane, and a narrow face across the
  // corner (the chair's posts beside its backrest: F(vertex → post) 20× the link's mean) no longer puts
  // a spike that bilinear interpolation spreads over the leaf; around an interior vertex the offsets
  // of its leaves cancel to first order.
  const int nv = m_mesh.vertexCount();
  const int count = m_mesh.elementCount();
  std::vector<size_t> begin(count + 1, 0);
  for (const Link& l : m_links) ++begin[l.receiver + 1];
  for (int e = 0; e < count; ++e) begin[e + 1] += begin[e];
  const LeafBoundaries& lb = m_mesh.leafBoundaries();
  const std::vector<int> leaves = m_mesh.leaves();
  const Scene& scene = m_mesh.scene();
  std::vector<std::vector<Rgb>> perLeaf(leaves.size());
  // An unoccluded link above a leaf, evaluated at each point of the leaf's ring
  struct PointLink {
    int source = -1;
    int cornerCount = 0;
    Rgb b;
    Vec3 normal, origin;
    std::array<Vec3, 4> corners;
  };
  tbb::enumerable_thread_specific<std::vector<PointLink>> tlsPointLinks;
  tbb::parallel_for(size_t(0), leaves.size(), [&](size_t i) {
    const int e = leaves[i];
    const Element& el = m_mesh.element(e);
    const std::span<const int> ring = lb.of(e);
    std::vector<Rgb>& out = perLeaf[i];
    out.assign(ring.size(), Rgb());
    const Rgb& rho = m_reflectance[el.polygon];
    if (rho.maxComponent() == 0) return;
    const Vec3& n = scene.polygons[el.polygon].normal;
    // What each link above the leaf gathers, once per leaf (not per ring vertex): the unoccluded links
    // are evaluated at each vertex's point, the partial ones contribute their mean F b to every vertex
    // (their visibility varies over the receiver; one mean visibility at a point would misplace light).
    Rgb constant = clusterIrradiance(el.polygon, reflectorsOnly || directMode());  // uniform over the polygon
    std::vector<PointLink>& pointLinks = tlsPointLinks.local();
    pointLinks.clear();
    for (int a = e; a >= 0; a = m_mesh.element(a).parent)
      for (size_t k = begin[a]; k < begin[a + 1]; ++k) {
        const Link& l = m_links[k];
        if (l.formFactor <= 0 || l.unoccluded <= 0) continue;
        Rgb b = gatheredRadiosity(k);
        if (isLightElement(l.source) && (reflectorsOnly || directMode()))
          b -= m_emission[m_mesh.element(l.source).polygon];
        if (l.cls != LinkClass::Unoccluded) {
          constant += b * l.formFactor;
          continue;
        }
        // The source's corners, loaded once for all the ring's points (Mesh::pointFormFactor's work)
        PointLink& p = pointLinks.emplace_back();
        p.source = l.source;
        p.b = b;
        const Element& src = m_mesh.element(l.source);
        const Polygon& poly = scene.polygons[src.polygon];
        p.normal = poly.normal;
        p.origin = poly.vertices[0];
        p.cornerCount = src.cornerCount;
        for (int c = 0; c < src.cornerCount; ++c) p.corners[c] = m_mesh.vertex(src.corners[c]);
      }
    for (size_t j = 0; j < ring.size(); ++j) {
      const Vec3& v = m_mesh.vertex(ring[j]);
      const Vec3 x = v + (el.centroid - v) * 0.25;
      Rgb h;
      for (const PointLink& p : pointLinks) {
        double f;
        if (p.cornerCount == 0) f = m_mesh.pointFormFactor(x, n, p.source);
        else if (dot(p.normal, x - p.origin) <= 0) f = 0;  // behind the source: it does not face x
        else f = std::max(0.0, pointPolygonFormFactorClipped(x, n, std::span<const Vec3>(p.corners.data(), p.cornerCount)));
        h += p.b * f;
      }
      out[j] = rho * (h + constant);
    }
  });
  std::vector<Rgb> sum(nv);
  std::vector<double> weight(nv, 0);
  for (size_t i = 0; i < leaves.size(); ++i) {
    const Element& el = m_mesh.element(leaves[i]);
    const std::span<const int> ring = lb.of(leaves[i]);
    for (size_t j = 0; j < ring.size(); ++j) {
      sum[ring[j]] += perLeaf[i][j] * el.area;
      weight[ring[j]] += el.area;
    }
  }
  for (int v = 0; v < nv; ++v)
    if (weight[v] > 0) sum[v] = sum[v] / weight[v];
  return sum;
}

std::vector<Rgb> Solver::vertexRadiosity() const {
  // The solution does not change after run(): its vertex values, computed once for the invariants, serve
  // every later call (the outputs ask two or three times; each is a vertex gather over all links)
  if (m_vertexRadiosityValid) return m_vertexRadiosity;
  // Emission, plus the reflected light gathered at the vertex itself (vertexGather: the links of the
  // leaves around it evaluated at the vertex, not the leaves' constants, which at a polygon's boundary
  // would extrapolate half a leaf: bright strips along concave corners), plus with exact direct at
  // vertices ρ × the vertex's exact direct irradiance. Vertices without an exact value
  // (DirectVertices::kMarkedAndLinked) take the area-weighted mean of their leaves' direct part.
  const int nv = m_mesh.vertexCount();
  const bool direct = directMode() && !m_vertexDirect.empty();
  const bool gather = m_options.vertexGather;
  std::vector<Rgb> sum(nv), sumDirect(nv);
  std::vector<double> weight(nv, 0);
  std::vector<int> vertexPolygon(nv, -1);
  const LeafBoundaries& lb = m_mesh.leafBoundaries();
  for (int e : m_mesh.leaves()) {
    const Element& el = m_mesh.element(e);
    const Rgb reflectedDirect = direct ? m_reflectance[el.polygon] * m_leafDirect[e] : Rgb();
    const Rgb constant = m_radiosity[e] - m_emission[el.polygon] - reflectedDirect;
    for (int v : lb.of(e)) {
      sum[v] += constant * el.area;
      sumDirect[v] += reflectedDirect * el.area;
      weight[v] += el.area;
      vertexPolygon[v] = el.polygon;
    }
  }
  const std::vector<Rgb> gathered = gather ? vertexGather(false) : std::vector<Rgb>();
  std::vector<Rgb> out(nv);
  for (int v = 0; v < nv; ++v) {
    const int poly = vertexPolygon[v];
    if (poly < 0) continue;
    out[v] = (gather ? gathered[v] : sum[v] / weight[v]) + m_emission[poly];
    if (!direct || m_isLight[poly]) continue;
    const bool exactHere = v < static_cast<int>(m_vertexDone.size()) && m_vertexDone[v];
    out[v] += exactHere ? m_reflectance[poly] * m_vertexDirect[v] : sumDirect[v] / weight[v];
  }
  return out;
}

Rgb Solver::radiosityAt(int polygon, const Vec3& p, const std::vector<Rgb>& vertexValues) const {
  const int leaf = m_mesh.locateLeaf(polygon, p);
  thread_local std::vector<double> w;
  const std::span<const int> ring = m_mesh.boundaryWeights(leaf, p, w);
  if (w.empty()) return m_radiosity[leaf];
  Rgb b;
  for (size_t k = 0; k < w.size(); ++k) b += vertexValues[ring[k]] * w[k];
  return b;
}

std::vector<Rgb> Solver::gatheredFromReflectors() const {
  std::vector<Rgb> g(m_mesh.elementCount());
  for (size_t k = 0; k < m_links.size(); ++k) {
    const Link& l = m_links[k];
    Rgb b = gatheredRadiosity(k);
    if (isLightElement(l.source)) b -= m_emission[m_mesh.element(l.source).polygon];  // what it reflects
    g[l.receiver] += b * l.formFactor;
  }
  if (!m_clusterH.empty())
    for (int r = 0; r < m_mesh.rootCount(); ++r) g[m_mesh.root(r)] += m_clusterH[r];
  return g;
}

Rgb Solver::indirectIrradianceAt(int polygon, const Vec3& p, const std::vector<Rgb>& gathered) const {
  Rgb h;
  for (int e = m_mesh.locateLeaf(polygon, p); e >= 0; e = m_mesh.element(e).parent) h += gathered[e];
  return h;
}

Rgb Solver::totalPower() const {
  Rgb p;
  for (int e = 0; e < m_mesh.elementCount(); ++e)
    if (m_mesh.element(e).isLeaf()) p += m_radiosity[e] * m_mesh.element(e).area;
  return p;
}

Rgb Solver::emittedPower() const {
  Rgb p;
  const Scene& scene = m_mesh.scene();
  for (size_t i = 0; i < scene.polygons.size(); ++i) p += m_emission[i] * scene.polygons[i].area;
  return p;
}

SolutionInvariants Solver::checkInvariants() const {
  SolutionInvariants inv;
  inv.power = totalPower();
  inv.emitted = emittedPower();
  double lo = 0;
  auto visit = [&](const Rgb& b) {
    for (double c : {b.r, b.g, b.b}) {
      if (!std::isfinite(c)) ++inv.nonFinite;
      else lo = std::min(lo, c);
    }
  };
  for (int e = 0; e < m_mesh.elementCount(); ++e)
    if (m_mesh.element(e).isLeaf()) visit(m_radiosity[e]);
  m_vertexRadiosity = vertexRadiosity();
  m_vertexRadiosityValid = true;
  const std::vector<Rgb>& vertices = m_vertexRadiosity;
  for (const Rgb& b : vertices) visit(b);
  inv.minRadiosity = lo;
  for (const Rgb& r : m_reflectance) inv.rhoMax = std::max(inv.rhoMax, r.maxComponent());
  char buf[160];
  if (inv.nonFinite > 0) inv.violations.push_back(std::to_string(inv.nonFinite) + " non-finite radiosity values");
  if (lo < 0) {
    std::snprintf(buf, sizeof buf, "negative radiosity %.6g W/m^2", lo);
    inv.violations.push_back(buf);
  }
  const double pe[3] = {inv.emitted.r, inv.emitted.g, inv.emitted.b}, pt[3] = {inv.power.r, inv.power.g, inv.power.b};
  for (int c = 0; c < 3; ++c) {
    const double upper = inv.rhoMax < 1 ? pe[c] / (1 - inv.rhoMax) : INFINITY;
    if (!(pt[c] >= pe[c] * (1 - SolutionInvariants::kPowerSlack) &&
          pt[c] <= upper * (1 + SolutionInvariants::kPowerSlack))) {
      std::snprintf(buf, sizeof buf, "power %.9g W outside [%.9g, %.9g] (channel %d)", pt[c], pe[c], upper, c);
      inv.violations.push_back(buf);
    }
  }
  return inv;
}

long Solver::linkCount(LinkClass c) const {
  return std::count_if(m_links.begin(), m_links.end(), [c](const Link& l) { return l.cls == c; });
}

}  // namespace penumbra
