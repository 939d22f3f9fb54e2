#include "dm/events.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numbers>

#include "dm/eee.h"
#include "dm/events_internal.h"
#include "dm/tolerances.h"
#include "geometry/form_factor.h"
#include "geometry/polygon.h"

namespace penumbra {

const char* toString(DmEventType t) {
  switch (t) {
    case DmEventType::kBoundary: return "boundary";
    case DmEventType::kVE: return "VE";
    case DmEventType::kEV: return "EV";
    case DmEventType::kEVNonSource: return "EV_non_source";
    case DmEventType::kEEE: return "EEE";
    case DmEventType::kDegenerate: return "degenerate";
  }
  return "?";
}

namespace dm {

constexpr double kHalfPi = std::numbers::pi / 2;

Intervals intersect(const Intervals& a, const Intervals& b) {
  Intervals out;
  for (const auto& [alo, ahi] : a)
    for (const auto& [blo, bhi] : b) {
      const double lo = std::max(alo, blo), hi = std::min(ahi, bhi);
      if (lo < hi) out.push_back({lo, hi});
    }
  std::sort(out.begin(), out.end());
  return out;
}

void subtractOpen(Intervals& a, double lo, double hi) {
  if (!(lo < hi)) return;
  Intervals out;
  for (const auto& [alo, ahi] : a) {
    if (ahi <= lo || alo >= hi) {
      out.push_back({alo, ahi});
      continue;
    }
    if (alo < lo) out.push_back({alo, lo});
    if (ahi > hi) out.push_back({hi, ahi});
  }
  a.swap(out);
}

Intervals Pencil::seen(const Vec3& A, const Vec3& B) const {
  const Vec3 a = A - c, b = B - c;
  const double ax = dot(a, e0), ay = dot(a, e1), bx = dot(b, e0), by = dot(b, e1);
  const double len = std::hypot(bx - ax, by - ay);
  if (len <= touch) return {};
  // Lines through c on the segment's own line meet it in more than a point only along that line
  if (std::fabs(ax * by - ay * bx) / len <= touch) return {};
  const double ta = std::atan2(ay, ax), tb = std::atan2(by, bx);
  const double arc = std::fabs(std::remainder(tb - ta, 2 * std::numbers::pi));
  auto undirected = [](double t) {
    if (t > kHalfPi) return t - std::numbers::pi;
    if (t <= -kHalfPi) return t + std::numbers::pi;
    return t;
  };
  const double pa = undirected(ta), pb = undirected(tb);
  const double lo = std::min(pa, pb), hi = std::max(pa, pb);
  if (std::fabs((hi - lo) - arc) <= std::fabs((std::numbers::pi - (hi - lo)) - arc)) return {{lo, hi}};
  return {{-kHalfPi, lo}, {hi, kHalfPi}};
}

double Pencil::angle(const Vec3& q) const {
  const Vec3 a = q - c;
  double x = dot(a, e0), y = dot(a, e1);
  if (x < 0) x = -x, y = -y;
  return std::atan2(y, x);
}

bool cutPolygon(const std::vector<Vec3>& v, const Plane& plane, double tol, Vec3& A, Vec3& B, bool* crosses) {
  const size_t n = v.size();
  std::array<double, 64> fs{};
  std::vector<double> fbig;
  double* f = fs.data();
  if (n > fs.size()) {
    fbig.resize(n);
    f = fbig.data();
  }
  bool pos = false, neg = false, off = false;
  for (size_t i = 0; i < n; ++i) {
    f[i] = plane.value(v[i]);
    pos |= f[i] > tol;
    neg |= f[i] < -tol;
    off |= std::fabs(f[i]) > tol;
  }
  if (!off) return false;  // coplanar: the caller decides
  if (crosses) *crosses = pos && neg;
  if (!(pos && neg)) {
    // Touching at vertices only (or not at all)
    int count = 0;
    for (size_t i = 0; i < n; ++i)
      if (std::fabs(f[i]) <= tol) (count++ == 0 ? A : B) = v[i];
    if (count == 0) return false;
    if (count == 1) B = A;
    return true;
  }
  std::array<Vec3, 8> pts;
  int count = 0;
  for (size_t i = 0; i < n && count < 8; ++i) {
    const size_t j = (i + 1) % n;
    if (std::fabs(f[i]) <= tol) pts[count++] = v[i];
    if ((f[i] < -tol && f[j] > tol) || (f[i] > tol && f[j] < -tol)) {
      const double t = f[i] / (f[i] - f[j]);
      if (count < 8) pts[count++] = lerp(v[i], v[j], t);
    }
  }
  if (count == 0) return false;
  // The two points farthest apart
  int ia = 0, ib = 0;
  double best = -1;
  for (int i = 0; i < count; ++i)
    if (double d = lengthSquared(pts[i] - pts[0]); d > best) best = d, ib = i;
  best = -1;
  for (int i = 0; i < count; ++i)
    if (double d = lengthSquared(pts[i] - pts[ib]); d > best) best = d, ia = i;
  A = pts[ia];
  B = pts[ib];
  return true;
}

bool clipSegment(Vec3& A, Vec3& B, const Plane& plane, double tol) {
  const double fa = plane.value(A), fb = plane.value(B);
  if (fa < -tol && fb < -tol) return false;
  if (fa >= -tol && fb >= -tol) return true;
  const double t = fa / (fa - fb);
  const Vec3 x = lerp(A, B, t);
  if (fa < -tol) A = x;
  else B = x;
  return true;
}

double distanceToLine(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 d = b - a;
  const double l = length(d);
  if (l == 0) return length(p - a);
  return length(cross(p - a, d)) / l;
}

LightContext::LightContext(const Scene& scene_, int light_) : scene(scene_), light(light_) {
  const Polygon& L = scene.polygons[light];
  lightVertices = L.vertices;
  lightPlane = {L.normal, dot(L.normal, L.vertices[0])};
  const Bounds3 box = scene.bounds();
  scale = length(box.diagonal());
  touch = tol::kTouch * scale;

  // Occluders: every polygon but the light, except those lying in the light's plane or behind it
  for (int p = 0; p < static_cast<int>(scene.polygons.size()); ++p) {
    if (p == light) continue;
    const Polygon& P = scene.polygons[p];
    bool front = false, off = false;
    for (const Vec3& v : P.vertices) {
      const double f = lightPlane.value(v);
      front |= f > touch;
      off |= std::fabs(f) > touch;
    }
    if (!off || !front) continue;
    Occluder o;
    o.polygon = p;
    o.vertices = P.vertices;
    o.plane = {P.normal, dot(P.normal, P.vertices[0])};
    for (const Vec3& v : P.vertices) o.box.extend(v);
    occluders.push_back(std::move(o));
  }

  // Receivers: non-emitters with part of them in front of the light and part of the light in front
  for (int p = 0; p < static_cast<int>(scene.polygons.size()); ++p) {
    if (p == light || scene.isLight(p)) continue;
    const Polygon& P = scene.polygons[p];
    Receiver r;
    r.polygon = p;
    r.plane = {P.normal, dot(P.normal, P.vertices[0])};
    r.front = clipToHalfSpace(P.vertices, L.vertices[0], L.normal);
    r.sPrime = clipToHalfSpace(L.vertices, P.vertices[0], P.normal);
    if (r.front.size() < 3 || r.sPrime.size() < 3) continue;
    const double diam = polygonDiameter(P.vertices);
    if (polygonArea(r.front) <= 1e-10 * diam * diam) continue;
    if (polygonArea(r.sPrime) <= 1e-12 * scale * scale) continue;
    for (const Vec3& v : L.vertices) r.straddles |= r.plane.value(v) < -touch;
    receivers.push_back(std::move(r));
  }

  // Canonical vertices and edges of the occluders
  std::map<std::array<double, 3>, int> vertexId;
  std::map<std::pair<int, int>, int> edgeId;
  auto vid = [&](const Vec3& v) {
    auto [it, inserted] = vertexId.try_emplace({v.x, v.y, v.z}, static_cast<int>(vertices.size()));
    if (inserted) vertices.push_back(v);
    return it->second;
  };
  for (int o = 0; o < static_cast<int>(occluders.size()); ++o) {
    const auto& v = occluders[o].vertices;
    for (size_t i = 0; i < v.size(); ++i) {
      int a = vid(v[i]), b = vid(v[(i + 1) % v.size()]);
      if (a == b) continue;
      if (a > b) std::swap(a, b);
      auto [it, inserted] = edgeId.try_emplace({a, b}, static_cast<int>(edges.size()));
      if (inserted) edges.push_back({a, b, {}});
      edges[it->second].occluders.push_back(o);
    }
  }
  vertexEdges.assign(vertices.size(), {});
  for (int e = 0; e < static_cast<int>(edges.size()); ++e) {
    vertexEdges[edges[e].a].push_back(e);
    vertexEdges[edges[e].b].push_back(e);
  }

  // Silhouette culling: an edge between exactly two faces of a convex dihedral generates nothing if the
  // whole light is in front of both faces or behind both (every line from the light through it enters
  // the solid there)
  for (Edge& e : edges) {
    e.potential = true;
    if (e.occluders.size() != 2) continue;
    const Occluder& p1 = occluders[e.occluders[0]];
    const Occluder& p2 = occluders[e.occluders[1]];
    auto farthest = [&](const Occluder& from, const Occluder& of) {
      double best = 0;
      for (const Vec3& v : of.vertices) {
        const double f = from.plane.value(v);
        if (std::fabs(f) > std::fabs(best)) best = f;
      }
      return best;
    };
    const bool convex = farthest(p1, p2) < -touch && farthest(p2, p1) < -touch;
    if (!convex) continue;
    bool allFront = true, allBack = true;
    for (const Vec3& s : lightVertices) {
      const double f1 = p1.plane.value(s), f2 = p2.plane.value(s);
      allFront &= f1 > touch && f2 > touch;
      allBack &= f1 < -touch && f2 < -touch;
    }
    if (allFront || allBack) e.potential = false;
  }
  vertexPotential.assign(vertices.size(), false);
  for (size_t v = 0; v < vertices.size(); ++v)
    for (int e : vertexEdges[v]) vertexPotential[v] = vertexPotential[v] || edges[e].potential;
}

void LightContext::blockersInPlane(const Plane& pi, std::vector<Blocker>& out) const {
  out.clear();
  for (int o = 0; o < static_cast<int>(occluders.size()); ++o) {
    // Missing the plane, lying in it or touching it along the boundary only: no line crosses it
    Vec3 A, B;
    bool crosses = false;
    if (!cutPolygon(occluders[o].vertices, pi, touch, A, B, &crosses) || !crosses) continue;
    if (!clipSegment(A, B, lightPlane, touch)) continue;
    out.push_back({o, A, B});
  }
}

/// Traces one pencil of critical lines (centre c, in the plane of c and the generator segment g) on
/// every receiver. `sigma`: the chord of the light in the pencil's plane (unused when c is on the
/// light). Returns the number of trace pieces.
int LightContext::tracePencil(const Vec3& c, bool centreOnLight, const Vec3& g0, const Vec3& g1,
                              const Vec3* sigma, DmGenerator gen, EventSet& out,
                              std::vector<Blocker>& blockers) const {
  Vec3 normal = cross(g0 - c, g1 - c);
  const double nl = length(normal);
  if (nl <= touch * std::max(length(g0 - c), length(g1 - c))) return 0;
  normal = normal / nl;
  Pencil pencil;
  pencil.c = c;
  pencil.touch = touch;
  const Vec3 mid = sigma ? (sigma[0] + sigma[1]) * 0.5 : (g0 + g1) * 0.5;
  pencil.e0 = normalize(mid - c);
  pencil.e1 = cross(normal, pencil.e0);
  Intervals base = pencil.seen(g0, g1);
  if (sigma) base = intersect(base, pencil.seen(sigma[0], sigma[1]));
  if (base.empty()) return 0;

  const Plane pi{normal, dot(normal, c)};
  bool haveBlockers = false;
  int pieces = 0;
  int genId = -1;
  for (int ri = 0; ri < static_cast<int>(receivers.size()); ++ri) {
    const Receiver& r = receivers[ri];
    const double fc = r.plane.value(c);
    if (fc <= touch) continue;  // centre in or behind the receiver's plane: no line reaches it beyond c
    Vec3 rho0, rho1;
    if (!cutPolygon(r.front, pi, touch, rho0, rho1)) continue;
    Vec3 h0 = g0, h1 = g1;
    if (!clipSegment(h0, h1, r.plane, touch)) continue;
    Intervals d = intersect(base, pencil.seen(h0, h1));
    if (sigma) {
      Vec3 s0 = sigma[0], s1 = sigma[1];
      if (!clipSegment(s0, s1, r.plane, touch)) continue;
      d = intersect(d, pencil.seen(s0, s1));
    }
    if (d.empty()) continue;
    d = intersect(d, pencil.seen(rho0, rho1));
    if (d.empty()) continue;

    // 1D visibility in the wedge plane: remove the lines crossing an occluder between light and receiver
    if (!haveBlockers) {
      blockersInPlane(pi, blockers);
      haveBlockers = true;
    }
    for (const Blocker& b : blockers) {
      const Occluder& o = occluders[b.occluder];
      if (o.polygon == r.polygon) continue;
      Vec3 A = b.a, B = b.b;
      if (!clipSegment(A, B, r.plane, touch)) continue;
      // Touching the critical lines only at a generator: along the generator edge, or through the centre
      if (distanceToLine(A, g0, g1) <= touch && distanceToLine(B, g0, g1) <= touch) continue;
      if (distanceToLine(c, A, B) <= touch) continue;
      // Lying in the receiver's plane: meets the lines at their receiver end only
      if (std::fabs(r.plane.value(A)) <= touch && std::fabs(r.plane.value(B)) <= touch) continue;
      for (const auto& [lo, hi] : pencil.seen(A, B)) subtractOpen(d, lo + tol::kAngleMargin, hi - tol::kAngleMargin);
      if (d.empty()) break;
    }
    if (d.empty()) continue;

    // Trace: the lines' crossings with the receiver's plane
    DmGenerator g = gen;
    if (g.type == DmEventType::kVE && std::fabs(r.plane.value(g0)) <= touch && std::fabs(r.plane.value(g1)) <= touch)
      g.type = DmEventType::kDegenerate;
    for (const auto& [lo, hi] : d) {
      if (!(hi - lo > 1e-15)) continue;
      auto at = [&](double phi) {
        const Vec3 dir = pencil.e0 * std::cos(phi) + pencil.e1 * std::sin(phi);
        const double t = (r.plane.d - dot(r.plane.n, c)) / dot(r.plane.n, dir);
        return c + dir * t;
      };
      const Vec3 pa = at(lo), pb = at(hi);
      if (lengthSquared(pa - pb) == 0) continue;
      if (genId < 0 || out.generators[genId].type != g.type) {
        genId = static_cast<int>(out.generators.size());
        out.generators.push_back(g);
        out.counts.surfaces[static_cast<int>(g.type)]++;
      }
      out.traces[ri].push_back({pa, pb, genId});
      out.counts.traces[static_cast<int>(g.type)]++;
      ++pieces;
    }
  }
  return pieces;
}

}  // namespace dm

EventSet computeEvents(const Scene& scene, int light, const DmEventOptions& options) {
  using namespace dm;
  LightContext ctx(scene, light);
  EventSet out;
  out.light = light;
  for (const Receiver& r : ctx.receivers) out.receivers.push_back(r.polygon);
  out.traces.resize(ctx.receivers.size());
  out.vertices = ctx.vertices;
  for (const Edge& e : ctx.edges) out.edges.push_back({e.a, e.b});

  const auto& L = ctx.lightVertices;
  const int nl = static_cast<int>(L.size());
  std::vector<Blocker> blockers;

  // Clipped occluder edges (the part in front of the light)
  std::vector<std::array<Vec3, 2>> clipped(ctx.edges.size());
  std::vector<bool> usable(ctx.edges.size(), false);
  for (size_t e = 0; e < ctx.edges.size(); ++e) {
    if (!ctx.edges[e].potential) continue;
    Vec3 a = ctx.vertices[ctx.edges[e].a], b = ctx.vertices[ctx.edges[e].b];
    if (!clipSegment(a, b, ctx.lightPlane, -ctx.touch)) continue;  // strictly in front somewhere
    if (!clipSegment(a, b, ctx.lightPlane, ctx.touch)) continue;
    clipped[e] = {a, b};
    usable[e] = true;
  }
  std::vector<bool> vertexUsable(ctx.vertices.size());
  for (size_t v = 0; v < ctx.vertices.size(); ++v)
    vertexUsable[v] = ctx.vertexPotential[v] && ctx.lightPlane.value(ctx.vertices[v]) > ctx.touch;

  // VE: light vertex + occluder edge
  for (int i = 0; i < nl; ++i)
    for (size_t e = 0; e < ctx.edges.size(); ++e) {
      if (!usable[e]) continue;
      ++out.counts.candidates;
      ctx.tracePencil(L[i], true, clipped[e][0], clipped[e][1], nullptr,
                      {DmEventType::kVE, i, static_cast<int>(e), -1}, out, blockers);
    }
  // EV: light edge + occluder vertex
  for (int i = 0; i < nl; ++i) {
    const Vec3 sigma[2] = {L[i], L[(i + 1) % nl]};
    for (size_t v = 0; v < ctx.vertices.size(); ++v) {
      if (!vertexUsable[v]) continue;
      ++out.counts.candidates;
      ctx.tracePencil(ctx.vertices[v], false, sigma[0], sigma[1], sigma,
                      {DmEventType::kEV, i, static_cast<int>(v), -1}, out, blockers);
    }
  }
  // Non-source EV: occluder edge + occluder vertex, lines through the vertex and the edge stabbing the light
  for (size_t e = 0; e < ctx.edges.size(); ++e) {
    if (!usable[e]) continue;
    const Vec3 g0 = clipped[e][0], g1 = clipped[e][1];
    for (size_t v = 0; v < ctx.vertices.size(); ++v) {
      if (!vertexUsable[v] || static_cast<int>(v) == ctx.edges[e].a || static_cast<int>(v) == ctx.edges[e].b) continue;
      const Vec3& c = ctx.vertices[v];
      Vec3 normal = cross(g0 - c, g1 - c);
      const double len = length(normal);
      if (len == 0) continue;
      const Plane pi{normal / len, dot(normal / len, c)};
      Vec3 sigma[2];
      if (!cutPolygon(L, pi, ctx.touch, sigma[0], sigma[1])) continue;
      if (lengthSquared(sigma[1] - sigma[0]) == 0) continue;
      ++out.counts.candidates;
      ctx.tracePencil(c, false, g0, g1, sigma, {DmEventType::kEVNonSource, static_cast<int>(e), static_cast<int>(v), -1},
                      out, blockers);
    }
  }
  // Two edges at a vertex projecting onto one line (the point crosses the plane of a face, which turns
  // edge-on): the lines through the vertex in the plane of the two edges that stab the light
  for (size_t v = 0; v < ctx.vertices.size(); ++v) {
    if (!vertexUsable[v]) continue;
    const auto& inc = ctx.vertexEdges[v];
    const Vec3& c = ctx.vertices[v];
    for (size_t i = 0; i < inc.size(); ++i)
      for (size_t j = i + 1; j < inc.size(); ++j) {
        const Edge& e1 = ctx.edges[inc[i]];
        const Edge& e2 = ctx.edges[inc[j]];
        if (!e1.potential && !e2.potential) continue;
        const Vec3 o1 = ctx.vertices[e1.a == static_cast<int>(v) ? e1.b : e1.a];
        const Vec3 o2 = ctx.vertices[e2.a == static_cast<int>(v) ? e2.b : e2.a];
        Vec3 normal = cross(o1 - c, o2 - c);
        const double len = length(normal);
        if (len <= ctx.touch * std::max(length(o1 - c), length(o2 - c))) continue;  // collinear edges
        const Plane pi{normal / len, dot(normal / len, c)};
        Vec3 sigma[2];
        if (!cutPolygon(L, pi, ctx.touch, sigma[0], sigma[1])) continue;
        if (lengthSquared(sigma[1] - sigma[0]) == 0) continue;
        ++out.counts.candidates;
        ctx.tracePencil(c, false, sigma[0], sigma[1], sigma,
                        {DmEventType::kEVNonSource, inc[i], static_cast<int>(v), inc[j]}, out, blockers);
      }
  }
  out.eeeChord = tol::kEeeChord * ctx.scale;
  if (options.eee) traceEeeEvents(ctx, out);
  return out;
}

}  // namespace penumbra
