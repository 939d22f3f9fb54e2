#include "dm/discontinuity_mesh.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <functional>
#include <map>

#include "core/log.h"
#include "core/timer.h"
#include "dm/events_internal.h"
#include "geometry/form_factor.h"
#include "geometry/polygon.h"
#include "geometry/tolerances.h"

namespace penumbra {

int DmReceiver::locate(const Vec2& q) const {
  if (gridW == 0) return -1;
  const int cx = static_cast<int>(std::floor((q[0] - gridLo[0]) / gridCell[0]));
  const int cy = static_cast<int>(std::floor((q[1] - gridLo[1]) / gridCell[1]));
  if (cx < -1 || cy < -1 || cx > gridW || cy > gridH) return -1;
  const auto& cell = grid[static_cast<size_t>(std::clamp(cx, 0, gridW - 1)) * gridH + std::clamp(cy, 0, gridH - 1)];
  // A point on an edge or a vertex lies in several triangles: the first one containing it wins, except
  // that sliver faces (thinner than the weld tolerance, DmFace::sliver) only get the points no other
  // face has: their structure is that of a gap below the arrangement's resolution, wrong beside it
  int best = -1, bestSliver = -1;
  double bestMin = -tol::kBarycentricSlack, bestSliverMin = -tol::kBarycentricSlack;  // relative barycentric slack for points on an edge (rounding)
  for (const auto& [f, t] : cell) {
    const auto& tri = faces[f].triangles[t];
    const double ax = tri[0][0], ay = tri[0][1];
    const double e1x = tri[1][0] - ax, e1y = tri[1][1] - ay, e2x = tri[2][0] - ax, e2y = tri[2][1] - ay;
    const double det = e1x * e2y - e1y * e2x;
    if (det == 0) continue;
    const double px = q[0] - ax, py = q[1] - ay;
    const double b1 = (px * e2y - py * e2x) / det, b2 = (e1x * py - e1y * px) / det;
    const double m = std::min({b1, b2, 1 - b1 - b2});
    if (faces[f].sliver) {
      if (m > bestSliverMin) bestSliverMin = m, bestSliver = f;
      continue;
    }
    if (m >= 0) return f;
    if (m > bestMin) bestMin = m, best = f;
  }
  return best >= 0 ? best : bestSliver;
}

bool DmReceiver::nearBoundary(const Vec2& q) const { return nearLoopBoundary(boundary, q, boundaryTolerance); }

namespace {

/// Clips segment [a, b] to the convex polygon `poly` (2D, either orientation; Cyrus–Beck) unless both
/// ends are inside it or within `tolerance` of it. False when nothing of positive length is left.
bool clipToConvex(Vec2& a, Vec2& b, const std::vector<Vec2>& poly,
                  double tolerance) {
  double area = 0;
  for (size_t i = 0; i < poly.size(); ++i) {
    const auto& p = poly[i];
    const auto& q = poly[(i + 1) % poly.size()];
    area += p[0] * q[1] - p[1] * q[0];
  }
  const double orient = area >= 0 ? 1 : -1;
  // Ends outside by no more than `tolerance` are left alone (the arrangement's weld takes them)
  bool inside = true;
  for (size_t i = 0; i < poly.size() && inside; ++i) {
    const auto& p = poly[i];
    const auto& q = poly[(i + 1) % poly.size()];
    const double ex = q[0] - p[0], ey = q[1] - p[1], len = std::hypot(ex, ey);
    for (const auto& x : {a, b})
      inside = inside && orient * (ex * (x[1] - p[1]) - ey * (x[0] - p[0])) >= -tolerance * len;
  }
  if (inside) return true;
  double t0 = 0, t1 = 1;
  const double dx = b[0] - a[0], dy = b[1] - a[1];
  for (size_t i = 0; i < poly.size(); ++i) {
    const auto& p = poly[i];
    const auto& q = poly[(i + 1) % poly.size()];
    // Inside: orient × cross(q − p, x − p) ≥ 0
    const double ex = q[0] - p[0], ey = q[1] - p[1];
    const double f0 = orient * (ex * (a[1] - p[1]) - ey * (a[0] - p[0]));
    const double fd = orient * (ex * dy - ey * dx);
    if (fd == 0) {
      if (f0 < 0) return false;
      continue;
    }
    const double t = -f0 / fd;
    if (fd > 0) t0 = std::max(t0, t);
    else t1 = std::min(t1, t);
    if (!(t0 < t1)) return false;
  }
  if (t0 == 0 && t1 == 1) return true;
  const Vec2 a0 = a;
  if (t0 > 0) a = {a0[0] + t0 * dx, a0[1] + t0 * dy};
  if (t1 < 1) b = {a0[0] + t1 * dx, a0[1] + t1 * dy};
  return true;
}

void buildGrid(DmReceiver& r) {
  double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
  size_t count = 0;
  for (const DmFace& f : r.faces)
    for (const auto& t : f.triangles) {
      ++count;
      for (const auto& p : t)
        for (int k = 0; k < 2; ++k) lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
    }
  if (count == 0) return;
  const int n = std::clamp(static_cast<int>(std::sqrt(static_cast<double>(count))), 1, 512);
  r.gridW = r.gridH = n;
  r.gridLo = {lo[0], lo[1]};
  r.gridCell = {std::max((hi[0] - lo[0]) / n, tol::kDivisionFloor), std::max((hi[1] - lo[1]) / n, tol::kDivisionFloor)};
  r.grid.assign(static_cast<size_t>(n) * n, {});
  auto cell = [&](double v, int k) { return std::clamp(static_cast<int>(std::floor((v - r.gridLo[k]) / r.gridCell[k])), 0, n - 1); };
  for (int f = 0; f < static_cast<int>(r.faces.size()); ++f)
    for (int t = 0; t < static_cast<int>(r.faces[f].triangles.size()); ++t) {
      const auto& tri = r.faces[f].triangles[t];
      double tl[2] = {INFINITY, INFINITY}, th[2] = {-INFINITY, -INFINITY};
      for (const auto& p : tri)
        for (int k = 0; k < 2; ++k) tl[k] = std::min(tl[k], p[k]), th[k] = std::max(th[k], p[k]);
      for (int x = cell(tl[0], 0); x <= cell(th[0], 0); ++x)
        for (int y = cell(tl[1], 1); y <= cell(th[1], 1); ++y) r.grid[static_cast<size_t>(x) * n + y].push_back({f, t});
    }
}

}  // namespace

DmTriangleEdge dmTriangleEdge(Vec2 a, Vec2 b) {
  if (b < a) std::swap(a, b);
  return {a, b};
}

std::map<DmTriangleEdge, std::vector<int>> facesAlongTriangleEdges(const std::vector<DmFace>& faces) {
  std::map<DmTriangleEdge, std::vector<int>> sides;
  for (int f = 0; f < static_cast<int>(faces.size()); ++f)
    for (const auto& t : faces[f].triangles)
      for (int k = 0; k < 3; ++k) sides[dmTriangleEdge(t[k], t[(k + 1) % 3])].push_back(f);
  return sides;
}

bool sameLabelledStructure(const DmFace& a, const DmFace& b) {
  return a.backprojection.valid() && b.backprojection.valid() &&
         sameStructure(a.backprojection.structure(), b.backprojection.structure());
}

namespace {

/// Merges the faces of `rec` that share an arrangement edge and carry the same labelled structure
/// (sameStructure: the same visible polygons with the same vertex labels, so the same backprojection and
/// the same analytic form factor on both sides: the edge is no discontinuity). Such edges come from
/// critical surfaces the event tests could not prove hidden (an EEE surface occluded beyond its traced
/// run, a VE plane whose wedge is covered), and from pieces of several surfaces meeting; dropping them
/// leaves one face per structural region (a receiver's outline bounds one face only, so it stays; an
/// inner edge of generator −1, where the light's plane cuts the receiver, goes when both sides are the
/// same, e.g. umbra). Faces that could not be labelled are never merged. Deterministic: groups are ordered by their smallest face, each takes the
/// interior point, backprojection and shade of its largest face.
void mergeEqualStructures(DmReceiver& rec) {
  const int n = static_cast<int>(rec.faces.size());
  if (n < 2) return;
  const std::map<DmTriangleEdge, std::vector<int>> sides = facesAlongTriangleEdges(rec.faces);
  std::vector<int> parent(n);
  for (int i = 0; i < n; ++i) parent[i] = i;
  auto find = [&](int i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  for (const auto& [edge, fs] : sides)  // every pair: a tiny edge may be shared by more than two faces
    for (size_t i = 0; i < fs.size(); ++i)
      for (size_t j = i + 1; j < fs.size(); ++j) {
        const int f = fs[i], g = fs[j];
        if (f == g || !sameLabelledStructure(rec.faces[f], rec.faces[g])) continue;
        const int a = find(f), b = find(g);
        if (a != b) parent[std::max(a, b)] = std::min(a, b);
      }
  std::vector<std::vector<int>> groups(n);
  for (int f = 0; f < n; ++f) groups[find(f)].push_back(f);
  std::vector<DmFace> merged;
  std::vector<int> groupOf(n, -1);
  for (int root = 0; root < n; ++root) {
    const std::vector<int>& g = groups[root];
    if (g.empty()) continue;
    for (int f : g) groupOf[f] = static_cast<int>(merged.size());
    if (g.size() == 1) {
      merged.push_back(std::move(rec.faces[root]));
      continue;
    }
    int largest = g[0];
    for (int f : g)
      if (rec.faces[f].area > rec.faces[largest].area) largest = f;
    std::vector<std::array<Vec2, 3>> tris;
    double area = 0;
    bool sliver = true;
    std::vector<int> parts;
    for (int f : g) {
      const DmFace& part = rec.faces[f];
      tris.insert(tris.end(), part.triangles.begin(), part.triangles.end());
      area += part.area;
      sliver = sliver && part.sliver;
      parts.push_back(static_cast<int>(tris.size()));
    }
    DmFace m = std::move(rec.faces[largest]);
    m.triangles = std::move(tris);
    m.area = area;
    m.sliver = sliver;
    m.parts = std::move(parts);
    merged.push_back(std::move(m));
    rec.mergedFaces += static_cast<int>(g.size()) - 1;
  }
  // Edges inside a merged face go
  std::vector<DmEdge2> kept;
  kept.reserve(rec.edges.size());
  for (DmEdge2& e : rec.edges) {
    // Inside a merged face: every face along it in one group (and more than one face: not the outline)
    auto it = sides.find(dmTriangleEdge(e.a, e.b));
    bool inside = it != sides.end();
    bool twoFaces = false;
    if (inside)
      for (int f : it->second) {
        inside = inside && groupOf[f] == groupOf[it->second[0]];
        twoFaces = twoFaces || f != it->second[0];
      }
    inside = inside && twoFaces;
    if (inside) ++rec.droppedEdges;
    else kept.push_back(std::move(e));
  }
  rec.edges = std::move(kept);
  rec.faces = std::move(merged);
}

}  // namespace

DiscontinuityMesh::DiscontinuityMesh(const Scene& scene, const ExactVisibility& oracle, const DmOptions& options)
    : m_scene(scene), m_oracle(oracle), m_options(options) {
  Timer total;
  const int np = static_cast<int>(scene.polygons.size());
  m_lightIndex.assign(np, -1);
  const double scale = length(scene.bounds().diagonal());
  auto forEach = [&](size_t n, const std::function<void(size_t)>& f) {
    if (m_options.parallel) tbb::parallel_for(size_t(0), n, f);
    else
      for (size_t i = 0; i < n; ++i) f(i);
  };
  // Progress (issue 15, item 5): kUnitsPerLight per light, spread over its phases as their parts finish,
  // in proportion to their measured shares (a 280-polygon office with 2 lights: events 41 %, the
  // receivers' arrangements 8 %, the faces' backprojections 51 % of the time)
  constexpr long kUnitsPerLight = 1000;
  Progress progress("discontinuity mesh: " + std::to_string(scene.lights.size()) + " light source" +
                        (scene.lights.size() == 1 ? "" : "s"),
                    kUnitsPerLight * static_cast<long>(scene.lights.size()));
  // Advances `units` over `count` parts: the k-th part to finish (any thread) adds its share
  auto spread = [&progress](std::atomic<size_t>& finished, size_t count, long units) {
    const size_t k = finished.fetch_add(1, std::memory_order_relaxed);
    const long c = static_cast<long>(count), i = static_cast<long>(k);
    progress.advance(units * (i + 1) / c - units * i / c);
  };
  // The lights in parallel (issue 15, item 3), each with its phases in parallel inside: a light's mesh
  // depends on nothing but the scene and the light, so the result does not depend on the order the
  // lights finish in; the phases' times are summed over the lights (seconds of a light's own clock,
  // more than the wall time when lights overlap)
  const size_t nlights = scene.lights.size();
  m_lights.resize(nlights);
  for (size_t li = 0; li < nlights; ++li) m_lightIndex[scene.lights[li]] = static_cast<int>(li);
  std::vector<DmTimings> lightTimings(nlights);
  forEach(nlights, [&](size_t li) {
    const int light = scene.lights[li];
    DmLight& dl = m_lights[li];
    DmTimings& timings = lightTimings[li];
    dl.light = light;
    const Polygon& L = scene.polygons[light];

    // Events and their traces
    Timer t;
    DmEventOptions eo;
    eo.eee = options.eee;
    dl.events = computeEvents(scene, light, eo);
    timings.events += t.seconds();
    progress.advance(kUnitsPerLight * 4 / 10);

    // One arrangement per receiver
    t.reset();
    const size_t nr = dl.events.receivers.size();
    dl.receivers.resize(nr);
    dl.receiverOf.assign(np, -1);
    for (size_t i = 0; i < nr; ++i) dl.receiverOf[dl.events.receivers[i]] = static_cast<int>(i);
    std::atomic<size_t> arranged{0};
    forEach(nr, [&](size_t i) {
      DmReceiver& rec = dl.receivers[i];
      const Polygon& R = scene.polygons[dl.events.receivers[i]];
      rec.polygon = dl.events.receivers[i];
      rec.normal = R.normal;
      rec.offset = dot(R.normal, R.vertices[0]);
      rec.frame = AxisFrame::unoriented(R.normal);
      for (const Vec3& v : L.vertices) rec.straddles = rec.straddles || dot(R.normal, v) - rec.offset < -tol::kTouch * scale;
      std::vector<Vec2> boundary;
      for (const Vec3& v : R.vertices) boundary.push_back(rec.to2D(v));
      rec.boundary = boundary;
      rec.boundaryTolerance = tol::kWeld * scale;
      std::vector<DmSegment2> segs;
      segs.reserve(dl.events.traces[i].size() + 1);
      // Every trace is clipped to the receiver (convex): a critical line nearly parallel to the
      // receiver's plane meets it far away, and the angle intervals bound the traces only to rounding
      // (stress seed 587: a piece reaching 3e18 made a mesh vertex there and an invalid Embree ray)
      for (const DmTrace& tr : dl.events.traces[i]) {
        DmSegment2 s{rec.to2D(tr.a), rec.to2D(tr.b), tr.generator};
        if (clipToConvex(s.a, s.b, boundary, rec.boundaryTolerance)) segs.push_back(s);
        else ++rec.droppedOutside;
      }
      // Where the light's plane cuts the receiver: beyond it the light is behind the point
      Vec3 a, b;
      const Plane lp{L.normal, dot(L.normal, L.vertices[0])};
      if (dm::cutPolygon(R.vertices, lp, tol::kTouch * scale, a, b) && lengthSquared(a - b) > 0)
        segs.push_back({rec.to2D(a), rec.to2D(b), -1});
      ReceiverArrangement ra = buildReceiverArrangement(boundary, std::move(segs), tol::kWeld * scale, tol::kTraceGap * scale);
      rec.edges = std::move(ra.edges);
      rec.segments = ra.inputSegments;
      rec.droppedNonFinite = ra.droppedNonFinite;
      rec.closedGaps = ra.closedGaps;
      rec.vertices = ra.vertices;
      const double areaScale = 1 / std::fabs(R.normal[rec.frame.drop]);
      for (DmFace2& f2 : ra.faces) {
        DmFace f;
        f.triangles = std::move(f2.triangles);
        // Sliver: every triangle's height (2D) below the weld tolerance (as the completeness check's)
        double width = 0;
        for (const auto& tri : f.triangles) {
          double longest = 0;
          for (int k = 0; k < 3; ++k)
            longest = std::max(longest, std::hypot(tri[(k + 1) % 3][0] - tri[k][0], tri[(k + 1) % 3][1] - tri[k][1]));
          const double twiceArea = std::fabs((tri[1][0] - tri[0][0]) * (tri[2][1] - tri[0][1]) -
                                             (tri[1][1] - tri[0][1]) * (tri[2][0] - tri[0][0]));
          if (longest > 0) width = std::max(width, twiceArea / longest);
        }
        f.sliver = width < tol::kWeld * scale;
        f.area = f2.area * areaScale;
        f.interior = rec.to3D(f2.interior);
        rec.faces.push_back(std::move(f));
      }
      buildGrid(rec);
      spread(arranged, nr, kUnitsPerLight / 10);
    });
    if (nr == 0) progress.advance(kUnitsPerLight / 10);
    timings.arrangements += t.seconds();

    // A backprojection per face: the oracle's labelled structure at its interior point
    t.reset();
    std::vector<std::pair<int, int>> jobs;
    for (size_t i = 0; i < nr; ++i)
      for (size_t f = 0; f < dl.receivers[i].faces.size(); ++f) jobs.push_back({static_cast<int>(i), static_cast<int>(f)});
    std::atomic<size_t> projected{0};
    forEach(jobs.size(), [&](size_t j) {
      DmReceiver& rec = dl.receivers[jobs[j].first];
      DmFace& f = rec.faces[jobs[j].second];
      const VisibleSource vs = oracle.visibleSource(f.interior, rec.normal, rec.polygon, light, VisibleSourceDetail::kLabels);
      f.backprojection = Backprojection(scene, light, vs, BackprojectionReceiver{rec.normal, rec.offset, tol::kTouch * scale});
      f.visibleFraction = vs.visibleFraction;
      f.shade = vs.polygons.empty() ? DmShade::kUmbra : (vs.visibleFraction >= 1 - tol::kLitFraction ? DmShade::kLit : DmShade::kPenumbra);
      spread(projected, jobs.size(), kUnitsPerLight * 5 / 10);
    });
    if (jobs.empty()) progress.advance(kUnitsPerLight * 5 / 10);
    timings.backprojections += t.seconds();
    if (options.mergeEqualStructures) {
      t.reset();
      forEach(nr, [&](size_t i) {
        DmReceiver& rec = dl.receivers[i];
        mergeEqualStructures(rec);
        if (rec.mergedFaces > 0) buildGrid(rec);
      });
      timings.merge += t.seconds();
    }
  });
  for (const DmTimings& lt : lightTimings) {
    m_timings.events += lt.events;
    m_timings.arrangements += lt.arrangements;
    m_timings.backprojections += lt.backprojections;
    m_timings.merge += lt.merge;
  }
  m_timings.total = total.seconds();
}

DiscontinuityMesh::~DiscontinuityMesh() = default;

size_t DiscontinuityMesh::faceCount() const {
  size_t n = 0;
  for (const DmLight& l : m_lights)
    for (const DmReceiver& r : l.receivers) n += r.faces.size();
  return n;
}

const DmFace* DiscontinuityMesh::locate(const Vec3& x, int receiver, int light) const {
  if (light < 0 || light >= static_cast<int>(m_lightIndex.size()) || receiver < 0) return nullptr;
  const int li = m_lightIndex[light];
  if (li < 0) return nullptr;
  const DmLight& dl = m_lights[li];
  if (receiver >= static_cast<int>(dl.receiverOf.size())) return nullptr;
  const int ri = dl.receiverOf[receiver];
  if (ri < 0) return nullptr;
  const DmReceiver& rec = dl.receivers[ri];
  const int f = rec.locate(rec.to2D(x));
  return f < 0 ? nullptr : &rec.faces[f];
}

SourceSample DiscontinuityMesh::evaluate(const Vec3& x, const Vec3& n, int receiver, int light, uint64_t seed) const {
  const DmFace* face = locate(x, receiver, light);
  // No face, or one whose structure the oracle could not label (no backprojection): the oracle answers
  if (!face || !face->backprojection.valid()) {
    m_fallbacks.fetch_add(1, std::memory_order_relaxed);
    return m_oracle.evaluate(x, n, receiver, light, seed);
  }
  // On the receiver's boundary (see the header): the oracle
  const DmReceiver& rec = m_lights[m_lightIndex[light]].receivers[m_lights[m_lightIndex[light]].receiverOf[receiver]];
  if (rec.nearBoundary(rec.to2D(x))) {
    m_boundaryQueries.fetch_add(1, std::memory_order_relaxed);
    return m_oracle.evaluate(x, n, receiver, light, seed);
  }
  SourceSample s;
  const Polygon& L = m_scene.polygons[light];
  if (dot(L.normal, x - L.vertices[0]) <= 0) return s;  // behind the light
  const std::vector<Vec3> front = clipToHalfSpace(L.vertices, x, n);
  if (front.size() < 3) return s;
  s.unoccludedFormFactor = pointPolygonFormFactor(x, n, front);
  s.formFactor = face->backprojection.formFactor(x, n);
  // The invariant 0 ≤ F ≤ F_unoccluded, checked on every answer: a face whose structure does not hold at
  // x (a missing event the check would report) cannot hand out a negative or excessive form factor; the
  // oracle answers instead, and the query is counted (inconsistentQueries(), dm_stats.json)
  const double slack = tol::kFormFactorSlack * s.unoccludedFormFactor;
  if (!(s.formFactor >= -slack && s.formFactor <= s.unoccludedFormFactor + slack)) {
    m_inconsistent.fetch_add(1, std::memory_order_relaxed);
    return m_oracle.evaluate(x, n, receiver, light, seed);
  }
  s.formFactor = std::clamp(s.formFactor, 0.0, s.unoccludedFormFactor);
  const double frontArea = polygonArea(front);
  if (frontArea > 0) s.visibleFraction = std::clamp(face->backprojection.visibleArea(x, n) / frontArea, 0.0, 1.0);
  return s;
}

std::vector<DmEdge3> DiscontinuityMesh::edges3D(bool withBoundary) const {
  std::vector<DmEdge3> out;
  for (const DmLight& l : m_lights)
    for (const DmReceiver& r : l.receivers)
      for (const DmEdge2& e : r.edges) {
        const DmEventType type = l.edgeType(e);
        if (type == DmEventType::kBoundary && !withBoundary) continue;
        out.push_back({r.to3D(e.a), r.to3D(e.b), type, l.light, r.polygon});
      }
  return out;
}

}  // namespace penumbra
